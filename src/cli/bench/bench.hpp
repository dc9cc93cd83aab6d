#pragma once
// `conisim bench TARGET`: the benchmarks users quote. Each target measures and returns a typed
// BenchResult; print_bench is the one place that turns results into text or JSON lines, and
// bench_targets() the one table of targets (the order `--help` and the error message list them).
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace conisim::cli {

/// What `conisim bench` was given; each target reads the options it documents.
struct BenchOptions {
  int repeats = 5;                                                       // repetitions; medians are reported
  double seconds = 10.0;                                                 // simulated seconds per repetition (physics)
  std::string method = "coni_oa";                                        // planner
  std::vector<std::string> overrides;                                    // mpc, trial: key.path=value
  std::string campaign_file = "scenarios/table1.yaml", shard = "1/100";  // campaign
  std::vector<int> jobs_list{1, 2};                                      // campaign
};

/// One measured figure, with the unit it is in and, where one is stated, the limit it is held to.
struct BenchFigure {
  BenchFigure(std::string name, double value, std::string unit, std::optional<double> limit = std::nullopt)
      : name(std::move(name)), value(value), unit(std::move(unit)), limit(limit) {}

  std::string name;  // the JSON key
  double value = 0.0;
  std::string unit;             // "ms", "us", "ns", "MB", "x" (a ratio), ...
  std::optional<double> limit;  // JSON "<name>_limit"; text "name: value unit (limit L)", "  OVER" past it

  bool within_limit() const { return !limit || value <= *limit; }
};

struct BenchField;
using BenchObject = std::vector<BenchField>;  // JSON members, in order
/// A fact of a record: a count, a number that is not a measured figure, a label, a flag, a
/// figure, a nested object or an array of objects.
using BenchValue =
    std::variant<std::int64_t, double, std::string, bool, BenchFigure, BenchObject, std::vector<BenchObject>>;
struct BenchField {
  std::string key;
  BenchValue value;
};

/// One line of JSON output (an object) and its text form.
struct BenchRecord {
  BenchObject fields;
  std::string text;  // the text output's lines for this record, after the lines of its limited figures

  BenchRecord& add(std::string key, BenchValue v) {
    fields.push_back({std::move(key), std::move(v)});
    return *this;
  }
  BenchRecord& add(BenchFigure f) {
    std::string key = f.name;
    return add(std::move(key), std::move(f));
  }
};

/// Whether a target's figures kept to what it checks (a stated limit, identical records).
enum class BenchOutcome {
  measured,        // exit 0
  limit_broken,    // exit 1: a figure past its limit, or a size check failed
  results_differ,  // exit 1: runs that must agree did not
};

struct BenchResult {
  std::vector<BenchRecord> records;
  BenchOutcome outcome = BenchOutcome::measured;
};

enum class BenchFormat { text, json };

/// Writes every record (JSON: one object per line; text: the limited figures' lines, then the
/// record's text) and returns the exit status of the outcome.
int print_bench(const BenchResult& result, BenchFormat format, std::ostream& out);

using BenchFunction = BenchResult (*)(const BenchOptions& options, std::ostream& log);
struct BenchTarget {
  std::string_view name;
  std::string_view description;
  BenchFunction run;
};

/// Every target, in the order they are listed.
std::span<const BenchTarget> bench_targets();
/// The target called `name`, or nullptr.
const BenchTarget* find_bench_target(std::string_view name);
/// "physics, lidar, ...": the names joined with ", ".
std::string bench_target_names();

// The targets (one file each under src/cli/bench/).
BenchResult bench_physics(const BenchOptions& o, std::ostream& log);
BenchResult bench_lidar(const BenchOptions& o, std::ostream& log);
BenchResult bench_planner(const BenchOptions& o, std::ostream& log);
BenchResult bench_gridmap(const BenchOptions& o, std::ostream& log);
BenchResult bench_mpc(const BenchOptions& o, std::ostream& log);
BenchResult bench_trial(const BenchOptions& o, std::ostream& log);
BenchResult bench_campaign(const BenchOptions& o, std::ostream& log);
BenchResult bench_scale(const BenchOptions& o, std::ostream& log);
BenchResult bench_export(const BenchOptions& o, std::ostream& log);
BenchResult bench_simd(const BenchOptions& o, std::ostream& log);

}  // namespace conisim::cli
