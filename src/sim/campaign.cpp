#include "conisim/sim/campaign.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <thread>
#include <type_traits>

#include "conisim/config/fields.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/sim/run.hpp"

namespace conisim {

namespace {
volatile std::sig_atomic_t g_stop = 0;  // set by SIGINT/SIGTERM in the parent
void on_stop(int) { g_stop = 1; }

std::string clean(std::string s) {
  for (char& ch : s)
    if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

constexpr const char* kJournalMagic = "conisim-campaign-journal/1";
}  // namespace

void parse_shard(const std::string& text, CampaignRunOptions& options) {
  int k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
    throw InputError("--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
  options.shard = k, options.shards = n;
}

std::string campaign_fingerprint(const CampaignSpec& spec, const CampaignRunOptions& options) {
  // The expansion (keys and seeds) and every override decide the records; hash them.
  std::string all = spec.name + "|" + std::to_string(spec.seed) + "|" + std::to_string(spec.trials) + "|" +
                    spec.base.filename().string();
  for (const auto& o : spec.overrides) all += "|" + o;
  for (const auto& a : spec.axes) {
    all += "|axis:" + a.name + (a.paired ? ":paired" : "");
    for (const auto& l : a.levels) {
      all += "|" + l.name;
      for (const auto& o : l.overrides) all += "," + o;
    }
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(derive_seed(0, all)));
  return std::string(kJournalMagic) + "\t" + clean(spec.name) + "\t" + buf + "\tshard " + std::to_string(options.shard) +
         "/" + std::to_string(options.shards);
}

std::string journal_line(const TrialRecord& r) {
  std::ostringstream o;
  o << "R\t" << r.index << '\t' << clean(r.key) << '\t' << r.seed << '\t' << (r.ran ? 1 : 0) << '\t' << to_string(r.outcome)
    << '\t' << num(r.outcome_time_s) << '\t' << num(r.min_clearance_m) << '\t' << num(r.tracking_rmse_m) << '\t'
    << num(r.uav_path_m) << '\t' << num(r.ugv_path_m) << '\t' << num(r.planner_median_ms) << '\t' << num(r.planner_p99_ms)
    << '\t' << num(r.control_median_ms) << '\t' << num(r.control_p99_ms) << '\t' << r.controller_failures << '\t'
    << num(r.wall_time_s) << '\t' << clean(r.message) << '\t' << r.faults_injected << '\t' << r.inputs_rejected << "\tEND\n";
  return o.str();
}

namespace {
/// The whole field as a number (journal fields are written by journal_line; strtod's forms,
/// including inf and nan, for doubles).
template <class T> bool parse_number(const std::string& s, T* out) {
  if (s.empty()) return false;
  if constexpr (std::is_floating_point_v<T>) {
    char* end = nullptr;
    *out = static_cast<T>(std::strtod(s.c_str(), &end));
    return end == s.c_str() + s.size();
  } else {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && end == s.data() + s.size();
  }
}
}  // namespace

std::vector<TrialRecord> read_journal(const std::filesystem::path& journal, const std::string& fingerprint) {
  std::vector<TrialRecord> out;
  std::ifstream in(journal);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;
  if (line != fingerprint)
    throw InputError(journal.string() + ": journal of another campaign or shard (\"" + line + "\"); expected \"" + fingerprint +
                     "\". Use a new --out directory.");
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: torn by a kill mid-write, the trial did not finish
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, '\t')) f.push_back(item);
    // 21 fields; the 19 of journals written before the fault counters are read with zeros.
    const bool v21 = f.size() == 21 && f[20] == "END", v19 = f.size() == 19 && f[18] == "END";
    if (f.empty() || f[0] != "R" || !(v21 || v19)) continue;  // torn or foreign line
    // A line that ends in END but does not parse (a damaged disk, a hand edit) is treated like
    // a torn one: its trial runs again, and records are deterministic, so nothing is lost.
    TrialRecord r;
    bool ok = parse_number(f[1], &r.index) && r.index >= 0 && parse_number(f[3], &r.seed) && (f[4] == "0" || f[4] == "1");
    r.key = f[2];
    r.ran = f[4] == "1";
    bool known = false;
    for (const auto& e : enum_labels(TrialOutcome{}))
      if (f[5] == e.label) r.outcome = e.value, known = true;
    double* d[] = {&r.outcome_time_s, &r.min_clearance_m, &r.tracking_rmse_m, &r.uav_path_m, &r.ugv_path_m,
                   &r.planner_median_ms, &r.planner_p99_ms, &r.control_median_ms, &r.control_p99_ms};
    for (int k = 0; k < 9; ++k) ok = ok && parse_number(f[static_cast<std::size_t>(6 + k)], d[k]);
    ok = ok && known && parse_number(f[15], &r.controller_failures) && parse_number(f[16], &r.wall_time_s);
    r.message = f[17];
    if (v21) ok = ok && parse_number(f[18], &r.faults_injected) && parse_number(f[19], &r.inputs_rejected);
    if (!ok) continue;
    out.push_back(std::move(r));
  }
  return out;
}

TrialRecord run_campaign_trial(const CampaignSpec& spec, const CampaignTrial& trial, const std::filesystem::path& series_h5,
                               TimeSeriesMode mode) {
  TrialRecord r;
  r.index = trial.index;
  r.key = trial.key;
  r.seed = trial.seed;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    LoadOptions o;
    o.overrides = trial_overrides(spec, trial);
    const LoadedScenario loaded = load_scenario(spec.base, o);
    TrialMetrics m;
    if (mode == TimeSeriesMode::none || series_h5.empty()) {
      Simulation sim(loaded.scenario);
      while (sim.advance()) {
      }
      m = sim.metrics();
      r.outcome = sim.outcome();
      r.message = sim.outcome_message();
      r.outcome_time_s = sim.outcome_time();
    } else {
      // The recorded run (conisim run's loop) gives the same trajectory as the bare loop above
      // (CampaignRun.AReplayedTrialReproducesItsCampaignRecord).
      const RunSummary s = run_scenario(loaded.scenario, loaded.resolved_yaml, series_h5, [&](const RunSummary& done) {
        return mode == TimeSeriesMode::all || done.outcome != TrialOutcome::success;
      });
      m = s.metrics;
      r.outcome = s.outcome;
      r.message = s.message;
      r.outcome_time_s = s.outcome_time_s;
    }
    r.min_clearance_m = m.min_clearance_m;
    r.tracking_rmse_m = m.tracking_rmse_m;
    r.uav_path_m = m.uav_path_m;
    r.ugv_path_m = m.ugv_path_m;
    r.planner_median_ms = m.planner_median_ms;
    r.planner_p99_ms = m.planner_p99_ms;
    r.control_median_ms = m.control_median_ms;
    r.control_p99_ms = m.control_p99_ms;
    r.controller_failures = m.controller_failures;
    r.faults_injected = m.faults.total();
    r.inputs_rejected = m.rejected_points + m.rejected_imu;
  } catch (const std::exception& e) {
    // Trouble inside one trial is that trial's record, never the campaign's end.
    r.ran = false;
    r.message = e.what();
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
/// The per-trial record columns of campaign.h5: written from a TrialRecord, merged by name, and
/// read back into one for a replay, all from this list.
struct RecordColumn {
  const char* name;
  const char* units;
  const char* what;
  double (*get)(const TrialRecord&);
  void (*set)(TrialRecord&, double);
};
constexpr RecordColumn kRecordColumns[] = {
    {"index", "-", "position in the expansion", [](const TrialRecord& r) { return static_cast<double>(r.index); },
     [](TrialRecord& r, double v) { r.index = static_cast<std::int64_t>(v); }},
    {"ran", "-", "0: the trial could not run (see message)", [](const TrialRecord& r) { return r.ran ? 1.0 : 0.0; },
     [](TrialRecord& r, double v) { r.ran = v != 0.0; }},
    {"outcome", "-", "TrialOutcome (/enums/trial_outcome)", [](const TrialRecord& r) { return static_cast<double>(static_cast<int>(r.outcome)); },
     [](TrialRecord& r, double v) { r.outcome = static_cast<TrialOutcome>(static_cast<int>(v)); }},
    {"outcome_time_s", "s", "when the trial ended (simulated)", [](const TrialRecord& r) { return r.outcome_time_s; },
     [](TrialRecord& r, double v) { r.outcome_time_s = v; }},
    {"min_clearance_m", "m", "minimum clearance of the UAV sphere", [](const TrialRecord& r) { return r.min_clearance_m; },
     [](TrialRecord& r, double v) { r.min_clearance_m = v; }},
    {"tracking_rmse_m", "m", "RMSE to the task goal", [](const TrialRecord& r) { return r.tracking_rmse_m; },
     [](TrialRecord& r, double v) { r.tracking_rmse_m = v; }},
    {"uav_path_m", "m", "UAV path length in W", [](const TrialRecord& r) { return r.uav_path_m; },
     [](TrialRecord& r, double v) { r.uav_path_m = v; }},
    {"ugv_path_m", "m", "UGV path length in W", [](const TrialRecord& r) { return r.ugv_path_m; },
     [](TrialRecord& r, double v) { r.ugv_path_m = v; }},
    {"planner_median_ms", "ms", "planner wall time per tick, median", [](const TrialRecord& r) { return r.planner_median_ms; },
     [](TrialRecord& r, double v) { r.planner_median_ms = v; }},
    {"planner_p99_ms", "ms", "planner wall time per tick, p99", [](const TrialRecord& r) { return r.planner_p99_ms; },
     [](TrialRecord& r, double v) { r.planner_p99_ms = v; }},
    {"control_median_ms", "ms", "NMPC wall time per tick, median", [](const TrialRecord& r) { return r.control_median_ms; },
     [](TrialRecord& r, double v) { r.control_median_ms = v; }},
    {"control_p99_ms", "ms", "NMPC wall time per tick, p99", [](const TrialRecord& r) { return r.control_p99_ms; },
     [](TrialRecord& r, double v) { r.control_p99_ms = v; }},
    {"controller_failures", "-", "ticks answered by a fallback", [](const TrialRecord& r) { return static_cast<double>(r.controller_failures); },
     [](TrialRecord& r, double v) { r.controller_failures = static_cast<std::int64_t>(v); }},
    {"faults_injected", "-", "faults injected by the scenario's `faults` section", [](const TrialRecord& r) { return static_cast<double>(r.faults_injected); },
     [](TrialRecord& r, double v) { r.faults_injected = static_cast<std::int64_t>(v); }},
    {"inputs_rejected", "-", "non-finite LiDAR points and IMU samples the stack's guards caught", [](const TrialRecord& r) { return static_cast<double>(r.inputs_rejected); },
     [](TrialRecord& r, double v) { r.inputs_rejected = static_cast<std::int64_t>(v); }},
    {"wall_time_s", "s", "wall time of the trial", [](const TrialRecord& r) { return r.wall_time_s; },
     [](TrialRecord& r, double v) { r.wall_time_s = v; }},
};
/// Columns taken from the expansion rather than the record (besides one level_AXIS per axis).
constexpr const char* kExpansionColumns[] = {"cell", "trial"};
constexpr const char* kStringColumns[] = {"key", "seed", "message"};
}  // namespace

namespace {
std::string shortest(double x) {  // 2, 0.5, nan: as a user would write the value
  std::ostringstream o;
  o << x;
  return o.str();
}
}  // namespace

CampaignFileData read_campaign_file(const std::filesystem::path& path) {
  CampaignFileData d;
  d.path = path;
  const std::string p = path.string();
  try {
    const io::H5Reader h5(path);
    for (const char* need : {"/header/fingerprint", "/header/axis_order", "/enums/trial_outcome", "/trials/key"})
      if (!h5.exists(need)) throw InputError(p + ": not a campaign file (no " + need + ")");
    d.fingerprint = h5.text("/header/fingerprint");
    if (h5.exists("/header/campaign_file")) d.campaign_file = h5.text("/header/campaign_file");
    const double per_cell = h5.number_attribute("/", "trials_per_cell");
    if (!(per_cell >= 1 && per_cell <= static_cast<double>(kMaxCampaignTrials) && per_cell == std::floor(per_cell)))
      throw InputError(p + ": attribute trials_per_cell is not an integer in [1, " + std::to_string(kMaxCampaignTrials) + "]");
    d.trials_per_cell = static_cast<std::int64_t>(per_cell);
    d.complete = h5.number_attribute("/", "complete") == 1.0;
    d.axes = h5.strings("/header/axis_order");
    double cells = 1;
    for (const auto& a : d.axes) {
      if (d.levels.count(a)) throw InputError(p + ": /header/axis_order names axis '" + a + "' twice");
      d.levels[a] = h5.strings("/header/axes/" + a);
      if (d.levels[a].empty()) throw InputError(p + ": /header/axes/" + a + " has no levels");
      cells *= static_cast<double>(d.levels[a].size());
    }
    d.outcome_labels = h5.strings("/enums/trial_outcome");
    d.rows = h5.strings("/trials/key").size();
    for (const char* c : kStringColumns) {
      d.strings[c] = h5.strings(std::string("/trials/") + c);
      if (d.strings[c].size() != d.rows)
        throw InputError(p + ": /trials/" + c + " has " + std::to_string(d.strings[c].size()) + " rows, /trials/key " + std::to_string(d.rows));
    }
    // Integer columns must index what they name: a bad value is an error here, not an
    // out-of-range read in the table or a replay.
    auto read = [&](const std::string& name, bool required, double end) {
      const std::string ds = "/trials/" + name;
      std::vector<double> v(d.rows, 0.0);
      if (h5.exists(ds)) {
        std::size_t rows = 0, cols = 0;
        v = h5.matrix(ds, &rows, &cols);
        if (rows != d.rows || cols != 1)
          throw InputError(p + ": " + ds + " is " + std::to_string(rows) + " x " + std::to_string(cols) + ", expected " +
                           std::to_string(d.rows) + " x 1");
      } else if (required) {
        throw InputError(p + ": not a campaign file (no " + ds + ")");
      }
      if (end > 0)
        for (std::size_t i = 0; i < v.size(); ++i)
          if (!(v[i] >= 0 && v[i] < end && v[i] == std::floor(v[i])))
            throw InputError(p + ": " + ds + "[" + std::to_string(i) + "] = " + shortest(v[i]) + " is not an integer in [0, " +
                             std::to_string(static_cast<std::int64_t>(end)) + ")");
      d.numeric[name] = std::move(v);
    };
    const double trials = cells * static_cast<double>(d.trials_per_cell);
    if (trials > static_cast<double>(kMaxCampaignTrials))
      throw InputError(p + ": the header's axes and trials_per_cell make more than " + std::to_string(kMaxCampaignTrials) +
                       " trials (the campaign loader's limit)");
    for (const RecordColumn& c : kRecordColumns) {
      const std::string n = c.name;
      const bool newer = n == "faults_injected" || n == "inputs_rejected";
      read(n, !newer, n == "index" ? trials : n == "outcome" ? static_cast<double>(d.outcome_labels.size()) : n == "ran" ? 2.0 : 0.0);
    }
    read("cell", true, cells);
    read("trial", true, static_cast<double>(d.trials_per_cell));
    for (const auto& a : d.axes) read("level_" + a, true, static_cast<double>(d.levels[a].size()));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(e.what());  // H5Reader names the file and the dataset
  }
  return d;
}

std::vector<std::string> campaign_numeric_columns() {
  std::vector<std::string> out;
  for (const RecordColumn& c : kRecordColumns) out.push_back(c.name);
  out.insert(out.end(), std::begin(kExpansionColumns), std::end(kExpansionColumns));
  return out;
}

TrialRecord CampaignFileData::record(std::size_t row) const {
  TrialRecord r;
  for (const RecordColumn& c : kRecordColumns) c.set(r, numeric.at(c.name)[row]);
  r.key = strings.at("key")[row];
  r.message = strings.at("message")[row];
  const std::string& seed = strings.at("seed")[row];
  const auto [end, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), r.seed);
  if (ec != std::errc() || end != seed.data() + seed.size() || seed.empty())
    throw InputError(path.string() + ": /trials/seed[" + std::to_string(row) + "] = '" + seed + "' is not a decimal uint64");
  return r;
}

namespace {
/// What the header says about the invocation that wrote the file.
struct RunFacts {
  std::string start_utc, end_utc;
  double wall_time_s = 0.0;
  int jobs = 1;
  TimeSeriesMode time_series = TimeSeriesMode::none;
  std::filesystem::path series_dir;  // per-trial run files (index.h5) to copy into /series
};

std::string series_group(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/series/trial_%06lld", static_cast<long long>(index));
  return buf;
}

std::string read_text_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

std::int64_t write_campaign_h5(const std::filesystem::path& path, const CampaignSpec& spec, const std::vector<CampaignTrial>& trials,
                               std::vector<TrialRecord> records, const std::string& fingerprint, bool complete, const RunFacts& facts) {
  std::sort(records.begin(), records.end(), [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
  io::H5Writer w(path);
  const BuildInfo& b = build_info();
  w.attribute("/", "format", std::string("conisim-campaign"));
  w.attribute("/", "host", host_name());
  w.attribute("/", "cpu", cpu_model());
  w.attribute("/", "start_time_utc", facts.start_utc);
  w.attribute("/", "end_time_utc", facts.end_utc);
  w.attribute("/", "wall_time_s", facts.wall_time_s);
  w.attribute("/", "jobs", static_cast<std::int64_t>(facts.jobs));
  w.attribute("/", "time_series", std::string(to_string(facts.time_series)));
  w.text("/header/campaign_yaml", read_text_file(spec.file), "the campaign file as it was read");
  try {
    w.text("/header/base_resolved_yaml", load_scenario(spec.base).resolved_yaml,
           "the base scenario resolved (every key); each trial adds its overrides (conisim run --replay)");
  } catch (const std::exception& e) {
    w.text("/header/base_resolved_yaml", "", std::string("the base scenario no longer loads: ") + e.what());
  }
  w.text("/header/fingerprint", fingerprint, "campaign identity (journal's first line)");
  w.text("/header/campaign_file", std::filesystem::absolute(spec.file).string(), "replays (conisim run --replay) load it");
  w.text("/header/base_scenario", spec.base.string());
  w.attribute("/", "conisim_version", b.version);
  w.attribute("/", "git_commit", std::string(b.git_commit) + (b.git_dirty ? "-dirty" : ""));
  w.attribute("/", "campaign_seed", std::to_string(spec.seed));
  w.attribute("/", "complete", static_cast<std::int64_t>(complete ? 1 : 0));
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(spec.trials));
  std::vector<std::string> axes;
  for (const auto& a : spec.axes) {
    std::vector<std::string> levels;
    for (const auto& l : a.levels) levels.push_back(l.name);
    w.strings("/header/axes/" + a.name, levels, a.paired ? "levels (paired axis: shares seeds)" : "levels");
    axes.push_back(a.name);
  }
  w.strings("/header/axis_order", axes, "axes, the first slowest");
  std::vector<std::string> labels;
  for (const auto& e : enum_labels(TrialOutcome{})) labels.push_back(e.label);
  w.strings("/enums/trial_outcome", labels, "TrialOutcome labels; /trials/outcome holds the index");
  const std::size_t n = records.size();
  std::vector<std::string> keys(n), seeds(n), messages(n);
  std::vector<double> col(n);
  auto column = [&](const char* name, auto get, const char* units, const char* what) {
    for (std::size_t i = 0; i < n; ++i) col[i] = static_cast<double>(get(records[i]));
    w.matrix(std::string("/trials/") + name, col.data(), n, 1, {units, "", what, ""});
  };
  for (const RecordColumn& c : kRecordColumns) column(c.name, c.get, c.units, c.what);
  column("cell", [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].cell; }, "-", "cell, row-major over /header/axis_order");
  column("trial", [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].trial; }, "-", "trial within its cell");
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    column(("level_" + spec.axes[a].name).c_str(), [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].levels[a]; },
           "-", "level index on this axis (/header/axes/NAME)");
  for (std::size_t i = 0; i < n; ++i) keys[i] = records[i].key, seeds[i] = std::to_string(records[i].seed), messages[i] = records[i].message;
  w.strings("/trials/key", keys, "trial key: axis=level/.../trial=k");
  w.strings("/trials/seed", seeds, "sim.seed of the trial (decimal uint64): conisim run BASE --set sim.seed=... replays it");
  w.strings("/trials/message", messages, "outcome message");
  std::int64_t series = 0;
  if (facts.time_series != TimeSeriesMode::none && !facts.series_dir.empty()) {
    for (const auto& r : records) {
      const auto file = facts.series_dir / (std::to_string(r.index) + ".h5");
      if (!std::filesystem::exists(file)) continue;
      w.copy_from(file, "/", series_group(r.index));
      w.attribute(series_group(r.index), "key", r.key);
      ++series;
    }
  }
  w.commit();
  return series;
}

std::string clock_text(double seconds) {
  const auto t = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  return buf;
}

/// A bar redrawn in place on a terminal; a plain line otherwise (logs, CI).
void report_progress(std::ostream& log, bool bar, std::int64_t done, std::int64_t total, std::int64_t new_done, double elapsed_s,
                     std::int64_t to_run) {
  const double rate = static_cast<double>(new_done) / std::max(elapsed_s, 1e-9);
  const double eta = rate > 0.0 ? static_cast<double>(to_run - new_done) / rate : 0.0;
  char buf[160];
  if (bar) {
    constexpr int kWidth = 30;
    const double f = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    std::string b(kWidth, ' ');
    for (int i = 0; i < static_cast<int>(f * kWidth); ++i) b[static_cast<std::size_t>(i)] = '#';
    std::snprintf(buf, sizeof buf, "\r[%s] %lld/%lld %5.1f%%  %.2f trials/s  ETA %s   ", b.c_str(), static_cast<long long>(done),
                  static_cast<long long>(total), 100.0 * f, rate, rate > 0.0 ? clock_text(eta).c_str() : "-");
    log << buf;
  } else {
    std::snprintf(buf, sizeof buf, "campaign: %lld of %lld trials done, %.3f trials/s, ETA %s\n", static_cast<long long>(done),
                  static_cast<long long>(total), rate, rate > 0.0 ? clock_text(eta).c_str() : "-");
    log << buf;
  }
  log.flush();
}
}  // namespace

CampaignRunSummary run_campaign(const CampaignSpec& spec, const CampaignRunOptions& opt, std::ostream& log) {
  if (opt.jobs < 1) throw InputError("-j must be at least 1");
  if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards) throw InputError("--shard K/N needs 1 <= K <= N");
  RunFacts facts;
  facts.start_utc = utc_now_iso8601();
  facts.jobs = opt.jobs;
  facts.time_series = opt.time_series_override >= 0 ? static_cast<TimeSeriesMode>(opt.time_series_override) : spec.time_series;
  const auto wall0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(opt.out_dir);
  if (facts.time_series != TimeSeriesMode::none) {
    facts.series_dir = opt.out_dir / "series";
    std::filesystem::create_directories(facts.series_dir);
  }
  const std::filesystem::path journal = opt.out_dir / "journal.tsv";
  const std::string fp = campaign_fingerprint(spec, opt);
  const auto trials = expand_campaign(spec);
  std::vector<TrialRecord> done = read_journal(journal, fp);  // throws for another campaign's journal
  std::vector<bool> have(trials.size(), false);
  for (const auto& r : done)
    if (r.index >= 0 && static_cast<std::size_t>(r.index) < trials.size()) have[static_cast<std::size_t>(r.index)] = true;
  std::vector<std::int64_t> pending;
  CampaignRunSummary s;
  for (const auto& t : trials) {
    if (t.index % opt.shards != opt.shard - 1) continue;
    ++s.selected;
    if (have[static_cast<std::size_t>(t.index)]) ++s.already_done;
    else pending.push_back(t.index);
  }
  if (!std::filesystem::exists(journal) || std::filesystem::file_size(journal) == 0) {
    std::ofstream(journal) << fp << "\n";
  } else {
    // A torn last line (no newline) would glue onto the next record: end it first.
    std::ifstream in(journal, std::ios::binary);
    in.seekg(-1, std::ios::end);
    char last = 0;
    in.get(last);
    if (last != '\n') std::ofstream(journal, std::ios::app) << "\n";
  }
  log << "campaign " << spec.name << ": " << s.selected << " trials in this shard, " << s.already_done << " already done, "
      << pending.size() << " to run with " << opt.jobs << " worker process(es)\n";
  g_stop = 0;
  auto old_int = std::signal(SIGINT, on_stop);
  auto old_term = std::signal(SIGTERM, on_stop);
  std::vector<pid_t> workers;
  // The next pending trial, shared by the workers (anonymous shared memory made before the forks):
  // a free worker takes the next one, so long and short trials balance across workers. `finished`
  // counts the journal lines written in this invocation, for the progress report.
  struct Shared {
    std::atomic<std::int64_t> next{0}, finished{0};
  };
  static_assert(std::atomic<std::int64_t>::is_always_lock_free, "a process-shared counter must be lock-free");
  void* shared = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw InputError(std::string("mmap failed: ") + std::strerror(errno));
  auto* counters = new (shared) Shared();
  const int jobs = static_cast<int>(std::min<std::int64_t>(opt.jobs, std::max<std::int64_t>(1, static_cast<std::int64_t>(pending.size()))));
  log.flush();
  for (int w = 0; w < jobs && !pending.empty(); ++w) {
    const pid_t pid = fork();
    if (pid < 0) throw InputError(std::string("fork failed: ") + std::strerror(errno));
    if (pid == 0) {
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      const int fd = ::open(journal.c_str(), O_WRONLY | O_APPEND);
      if (fd < 0) _exit(3);
      // Each finished trial is one write + fsync.
      for (std::int64_t i = counters->next.fetch_add(1); i < static_cast<std::int64_t>(pending.size()); i = counters->next.fetch_add(1)) {
        const auto index = pending[static_cast<std::size_t>(i)];
        // A series file is complete before its journal line: a resumed trial is never without it.
        const auto series = facts.series_dir.empty() ? std::filesystem::path{} : facts.series_dir / (std::to_string(index) + ".h5");
        const TrialRecord r = run_campaign_trial(spec, trials[static_cast<std::size_t>(index)], series, facts.time_series);
        const std::string line = journal_line(r);
        if (::write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) _exit(4);
        ::fsync(fd);
        counters->finished.fetch_add(1);
      }
      ::close(fd);
      _exit(0);
    }
    workers.push_back(pid);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  std::size_t running = workers.size();
  bool stopping = false;
  while (running > 0) {
    int status = 0;
    const pid_t p = ::waitpid(-1, &status, WNOHANG);
    if (p > 0) {
      --running;
      continue;
    }
    if (g_stop && !stopping) {
      stopping = true;
      for (pid_t w : workers) ::kill(w, SIGTERM);
      log << "campaign: stopping; the trials finished so far are kept\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    const double period = opt.progress_bar ? 0.5 : opt.progress_period_s;
    if (std::chrono::duration<double>(now - last_report).count() >= period) {
      last_report = now;
      report_progress(log, opt.progress_bar, s.already_done + counters->finished.load(), s.selected,
                      counters->finished.load(), std::chrono::duration<double>(now - t0).count(), static_cast<std::int64_t>(pending.size()));
    }
  }
  if (opt.progress_bar) {
    report_progress(log, true, s.already_done + counters->finished.load(), s.selected, counters->finished.load(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), static_cast<std::int64_t>(pending.size()));
    log << "\n";
  }
  ::munmap(shared, sizeof(Shared));
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  std::vector<TrialRecord> records = read_journal(journal, fp);
  // Keep one record per trial (a resumed trial cannot repeat, but be strict) and only this shard's.
  std::map<std::int64_t, TrialRecord> unique;
  for (auto& r : records)
    if (r.index % opt.shards == opt.shard - 1) unique.emplace(r.index, std::move(r));
  records.clear();
  for (auto& [i, r] : unique) records.push_back(std::move(r));
  s.finished = static_cast<std::int64_t>(records.size());
  s.interrupted = stopping;
  s.h5 = opt.out_dir / "campaign.h5";
  facts.end_utc = utc_now_iso8601();
  facts.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.wall_time_s = facts.wall_time_s;
  s.series = write_campaign_h5(s.h5, spec, trials, records, fp, s.finished == s.selected, facts);
  log << "campaign " << spec.name << ": " << s.finished << " of " << s.selected << " trials recorded in " << s.h5.string() << "\n";
  return s;
}

namespace {

std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> f;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, '\t')) f.push_back(item);
  return f;
}
}  // namespace

namespace {
MergeSummary merge_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out) {
  if (inputs.empty()) throw InputError("merge: give the shards' campaign.h5 files (or their directories)");
  struct Shard {
    std::filesystem::path path;
    std::unique_ptr<io::H5Reader> h5;
    int k = 0, n = 0;
  };
  std::vector<Shard> shards;
  std::string identity;  // magic, name and hash: equal for every shard of one campaign
  int n_shards = 0;
  for (const auto& in : inputs) {
    Shard sh;
    sh.path = std::filesystem::is_directory(in) ? in / "campaign.h5" : in;
    try {
      sh.h5 = std::make_unique<io::H5Reader>(sh.path);
    } catch (const std::exception& e) {
      throw InputError(std::string("merge: ") + e.what());
    }
    if (!sh.h5->exists("/header/fingerprint")) throw InputError("merge: " + sh.path.string() + " is not a campaign file");
    const auto f = split_tabs(sh.h5->text("/header/fingerprint"));
    if (f.size() != 4 || f[0] != kJournalMagic || std::sscanf(f[3].c_str(), "shard %d/%d", &sh.k, &sh.n) != 2)
      throw InputError("merge: " + sh.path.string() + ": unreadable campaign fingerprint");
    const std::string id = f[0] + "\t" + f[1] + "\t" + f[2];
    if (identity.empty()) identity = id, n_shards = sh.n;
    if (id != identity) throw InputError("merge: " + sh.path.string() + " belongs to another campaign (" + f[1] + ", " + f[2] + ")");
    if (sh.n != n_shards) throw InputError("merge: " + sh.path.string() + " was cut into " + std::to_string(sh.n) + " shards, not " + std::to_string(n_shards));
    for (const auto& o : shards)
      if (o.k == sh.k) throw InputError("merge: shard " + std::to_string(sh.k) + "/" + std::to_string(sh.n) + " given twice (" + o.path.string() + ", " + sh.path.string() + ")");
    shards.push_back(std::move(sh));
  }
  // Columns, concatenated, then every column permuted by index.
  const io::H5Reader& first = *shards.front().h5;
  const auto axes = first.strings("/header/axis_order");
  std::vector<std::string> numeric(std::begin(kExpansionColumns), std::end(kExpansionColumns));
  for (const RecordColumn& c : kRecordColumns) numeric.push_back(c.name);
  for (const auto& a : axes) numeric.push_back("level_" + a);
  std::map<std::string, std::vector<double>> num_cols;
  std::map<std::string, std::vector<std::string>> str_cols;
  bool complete = static_cast<int>(shards.size()) == n_shards;
  for (const auto& sh : shards) {
    // Read whole and checked (a short or out-of-range column is an InputError naming the file);
    // a column newer than the shard's file (the fault counters) merges as zeros.
    const CampaignFileData d = read_campaign_file(sh.path);
    if (d.axes != axes) throw InputError("merge: " + sh.path.string() + " has other axes than " + shards.front().path.string());
    for (const auto& c : numeric) num_cols[c].insert(num_cols[c].end(), d.column(c).begin(), d.column(c).end());
    for (const char* c : kStringColumns) str_cols[c].insert(str_cols[c].end(), d.strings.at(c).begin(), d.strings.at(c).end());
    complete = complete && d.complete;
  }
  const auto& index = num_cols["index"];
  std::vector<std::size_t> order(index.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return index[a] < index[b]; });
  for (std::size_t i = 1; i < order.size(); ++i)
    if (index[order[i]] == index[order[i - 1]])
      throw InputError("merge: trial " + std::to_string(static_cast<std::int64_t>(index[order[i]])) + " is in two shards (overlapping slices)");
  io::H5Writer w(out);
  w.text("/header/fingerprint", identity + "\tshard merged of " + std::to_string(n_shards), "campaign identity; the shards merged");
  for (const char* t : {"/header/campaign_file", "/header/base_scenario", "/header/campaign_yaml", "/header/base_resolved_yaml"})
    w.text(t, first.text(t));
  w.strings("/header/axis_order", axes, "axes, the first slowest");
  for (const auto& a : axes) w.strings("/header/axes/" + a, first.strings("/header/axes/" + a), "levels");
  w.strings("/enums/trial_outcome", first.strings("/enums/trial_outcome"), "TrialOutcome labels; /trials/outcome holds the index");
  for (const char* k : {"format", "conisim_version", "git_commit", "campaign_seed", "time_series"}) w.attribute("/", k, first.string_attribute("/", k));
  // Each shard ran on its own host and clock: their facts, one entry per shard in shard order.
  for (const char* k : {"host", "cpu", "start_time_utc", "end_time_utc"}) {
    std::vector<std::string> per_shard;
    for (const auto& sh : shards) per_shard.push_back(sh.h5->string_attribute("/", k));
    w.strings(std::string("/header/shards/") + k, per_shard, "per merged shard, in the order given");
  }
  {
    std::vector<double> walls;
    for (const auto& sh : shards) walls.push_back(sh.h5->number_attribute("/", "wall_time_s"));
    w.matrix("/header/shards/wall_time_s", walls.data(), walls.size(), 1, {"s", "", "per merged shard: wall time of its run", ""});
  }
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(first.number_attribute("/", "trials_per_cell")));
  w.attribute("/", "complete", static_cast<std::int64_t>(complete ? 1 : 0));
  std::vector<double> col(order.size());
  for (const auto& c : numeric) {
    for (std::size_t i = 0; i < order.size(); ++i) col[i] = num_cols[c][order[i]];
    w.matrix("/trials/" + c, col.data(), col.size(), 1, {});
  }
  std::vector<std::string> scol(order.size());
  for (const char* c : kStringColumns) {
    for (std::size_t i = 0; i < order.size(); ++i) scol[i] = str_cols[c][order[i]];
    w.strings(std::string("/trials/") + c, scol);
  }
  for (const auto& sh : shards)
    for (const auto& g : sh.h5->children("/series")) w.copy_from(sh.path, "/series/" + g, "/series/" + g);
  w.commit();
  return {static_cast<int>(shards.size()), n_shards, static_cast<std::int64_t>(order.size()), complete};
}

}  // namespace

MergeSummary merge_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out) {
  try {
    return merge_files(inputs, out);
  } catch (const InputError&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    // A shard's header lacking an attribute, or a dataset of the wrong type (H5Reader names it).
    throw InputError(std::string("merge: ") + e.what());
  }
}

ReplaySpec replay_spec(const std::filesystem::path& campaign_h5, const std::string& id) {
  CampaignFileData d;
  try {
    d = read_campaign_file(campaign_h5);
  } catch (const InputError& e) {
    throw InputError(std::string("--replay: ") + e.what());
  }
  const std::filesystem::path file = d.campaign_file;
  if (file.empty() || !std::filesystem::exists(file))
    throw InputError("--replay: the campaign file '" + file.string() + "' named in " + campaign_h5.string() + " is gone");
  const CampaignSpec spec = load_campaign(file);
  const auto stored = split_tabs(d.fingerprint);
  const auto now = split_tabs(campaign_fingerprint(spec, CampaignRunOptions{}));
  if (stored.size() < 3 || stored[0] != now[0] || stored[1] != now[1] || stored[2] != now[2])
    throw InputError("--replay: " + file.string() + " no longer expands to the trials of " + campaign_h5.string() + " (fingerprint differs)");
  const auto& keys = d.strings.at("key");
  const auto& index = d.column("index");
  std::int64_t wanted = -1;
  const bool numeric = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos &&
                       std::from_chars(id.data(), id.data() + id.size(), wanted).ec == std::errc();
  std::size_t row = d.rows;
  for (std::size_t i = 0; i < d.rows; ++i)
    if (numeric ? static_cast<std::int64_t>(index[i]) == wanted : keys[i] == id) row = i;
  if (row == d.rows) throw InputError("--trial: no trial '" + id + "' in " + campaign_h5.string() + " (give its index or key)");
  const auto trials = expand_campaign(spec);
  const auto at = static_cast<std::size_t>(index[row]);  // < cells x trials of the file's header, which matches the spec
  if (at >= trials.size()) throw InputError("--replay: trial index " + std::to_string(at) + " is outside the campaign's expansion");
  const CampaignTrial& t = trials[at];
  ReplaySpec r;
  r.base = spec.base;
  r.overrides = trial_overrides(spec, t);
  r.record = d.record(row);
  if (r.record.seed != t.seed) throw InputError("--replay: trial " + id + "'s seed in the file differs from the campaign's expansion");
  return r;
}

}  // namespace conisim
