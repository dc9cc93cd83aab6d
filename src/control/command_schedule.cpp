#include "conisim/control/command_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace conisim {

void CommandSchedule::validate(int width) const {
  if (commands.empty())
    throw ValidationError("commands", "needs at least one row [t, " + std::to_string(width) + " values]");
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto& row = commands[i];
    const std::string where = "commands[" + std::to_string(i) + "]";
    if (static_cast<int>(row.size()) != width + 1)
      throw ValidationError(where, "expected " + std::to_string(width + 1) + " numbers [t, " + std::to_string(width) +
                                       " values], got " + std::to_string(row.size()));
    for (double x : row)
      if (!std::isfinite(x)) throw ValidationError(where, "values must be finite");
    if (i == 0 && row[0] < 0.0) throw ValidationError(where, "time must be >= 0");
    if (i > 0 && !(row[0] > commands[i - 1][0]))
      throw ValidationError(where, "times must increase strictly (" + format_number(row[0]) + " after " +
                                       format_number(commands[i - 1][0]) + ")");
  }
}

void CommandSchedule::eval(double t, double* out, int width) const {
  // Last row with time <= t (or the first row).
  auto it = std::upper_bound(commands.begin(), commands.end(), t,
                             [](double tt, const std::vector<double>& row) { return tt < row[0]; });
  const std::size_t i = it == commands.begin() ? 0 : static_cast<std::size_t>(it - commands.begin()) - 1;
  const auto& a = commands[i];
  if (interpolation == Interpolation::linear && i + 1 < commands.size() && t > a[0]) {
    const auto& b = commands[i + 1];
    const double s = (t - a[0]) / (b[0] - a[0]);
    for (int k = 0; k < width; ++k) out[k] = a[k + 1] + s * (b[k + 1] - a[k + 1]);
  } else {
    for (int k = 0; k < width; ++k) out[k] = a[k + 1];
  }
}

}  // namespace conisim
