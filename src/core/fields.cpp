#include "conisim/core/fields.hpp"

namespace conisim {

std::string Check::describe() const {
  const auto num = format_number;
  if (unbounded()) return "finite";
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (std::isinf(lo)) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

}  // namespace conisim
