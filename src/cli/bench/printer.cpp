// The one printer of benchmark results: text lines or one JSON object per record.
#include <ostream>

#include "../common.hpp"
#include "bench.hpp"

namespace conisim::cli {
namespace {

void write_object(io::JsonWriter& w, const BenchObject& fields);

void write_value(io::JsonWriter& w, const std::string& key, const BenchValue& v) {
  w.key(key);
  if (const auto* f = std::get_if<BenchFigure>(&v)) {
    w.value(f->value);
    if (f->limit) w.field(key + "_limit", *f->limit);
  } else if (const auto* o = std::get_if<BenchObject>(&v)) {
    write_object(w, *o);
  } else if (const auto* a = std::get_if<std::vector<BenchObject>>(&v)) {
    w.begin_array();
    for (const BenchObject& e : *a) write_object(w, e);
    w.end_array();
  } else {
    std::visit(
        [&w](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, double> || std::is_same_v<T, bool> ||
                        std::is_same_v<T, std::string>)
            w.value(x);
        },
        v);
  }
}

void write_object(io::JsonWriter& w, const BenchObject& fields) {
  w.begin_object();
  for (const BenchField& f : fields) write_value(w, f.key, f.value);
  w.end_object();
}

}  // namespace

int print_bench(const BenchResult& result, BenchFormat format, std::ostream& out) {
  for (const BenchRecord& r : result.records) {
    if (format == BenchFormat::json) {
      io::JsonWriter w(out, kStreamNumbers);
      write_object(w, r.fields);
      out << "\n";
      continue;
    }
    for (const BenchField& f : r.fields)
      if (const auto* fig = std::get_if<BenchFigure>(&f.value); fig && fig->limit)
        out << fig->name << ": " << fig->value << " " << fig->unit << " (limit " << *fig->limit << ")"
            << (fig->within_limit() ? "" : "  OVER") << "\n";
    out << r.text;
  }
  return result.outcome == BenchOutcome::measured ? kExitOk : kExitFailed;
}

}  // namespace conisim::cli
