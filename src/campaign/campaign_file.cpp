#include "conisim/campaign/campaign_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "conisim/core/fields.hpp"
#include "conisim/config/loader.hpp"
#include "conisim/io/build_info.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {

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
    if (h5.exists("/header/base_resolved_yaml")) d.base_resolved_yaml = h5.text("/header/base_resolved_yaml");
    const double per_cell = h5.number_attribute("/", "trials_per_cell");
    if (!(per_cell >= 1 && per_cell <= static_cast<double>(kMaxCampaignTrials) && per_cell == std::floor(per_cell)))
      throw InputError(p + ": attribute trials_per_cell is not an integer in [1, " +
                       std::to_string(kMaxCampaignTrials) + "]");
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
        throw InputError(p + ": /trials/" + c + " has " + std::to_string(d.strings[c].size()) + " rows, /trials/key " +
                         std::to_string(d.rows));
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
          throw InputError(p + ": " + ds + " is " + std::to_string(rows) + " x " + std::to_string(cols) +
                           ", expected " + std::to_string(d.rows) + " x 1");
      } else if (required) {
        throw InputError(p + ": not a campaign file (no " + ds + ")");
      }
      if (end > 0)
        for (std::size_t i = 0; i < v.size(); ++i)
          if (!(v[i] >= 0 && v[i] < end && v[i] == std::floor(v[i])))
            throw InputError(p + ": " + ds + "[" + std::to_string(i) + "] = " + shortest(v[i]) +
                             " is not an integer in [0, " + std::to_string(static_cast<std::int64_t>(end)) + ")");
      d.numeric[name] = std::move(v);
    };
    const double trials = cells * static_cast<double>(d.trials_per_cell);
    if (trials > static_cast<double>(kMaxCampaignTrials))
      throw InputError(p + ": the header's axes and trials_per_cell make more than " +
                       std::to_string(kMaxCampaignTrials) + " trials (the campaign loader's limit)");
    for (const RecordColumn& c : record_columns()) {
      const std::string& n = c.name;
      read(n, c.required,
           n == "index"     ? trials
           : n == "outcome" ? static_cast<double>(d.outcome_labels.size())
           : n == "ran"     ? 2.0
                            : 0.0);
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
  for (const RecordColumn& c : record_columns()) out.push_back(c.name);
  out.insert(out.end(), std::begin(kExpansionColumns), std::end(kExpansionColumns));
  return out;
}

TrialRecord CampaignFileData::record(std::size_t row) const {
  TrialRecord r;
  const auto& columns = record_columns();
  for (std::size_t c = 0; c < columns.size(); ++c) set_record_column(r, c, numeric.at(columns[c].name)[row]);
  r.key = strings.at("key")[row];
  r.message = strings.at("message")[row];
  const std::string& seed = strings.at("seed")[row];
  const auto [end, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), r.seed);
  if (ec != std::errc() || end != seed.data() + seed.size() || seed.empty())
    throw InputError(path.string() + ": /trials/seed[" + std::to_string(row) + "] = '" + seed +
                     "' is not a decimal uint64");
  return r;
}

std::string series_group_name(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/series/trial_%06lld", static_cast<long long>(index));
  return buf;
}

namespace {

std::string read_text_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

}  // namespace

std::int64_t write_campaign_file(const std::filesystem::path& path, const CampaignSpec& spec,
                                 const std::vector<CampaignTrial>& trials, std::vector<TrialRecord> records,
                                 const std::string& fingerprint, bool complete, const CampaignRunFacts& facts) {
  std::sort(records.begin(), records.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
  io::H5Writer w(path);
  const BuildInfo& b = build_info();
  w.attribute("/", "format", std::string("conisim-campaign"));
  w.attribute("/", "host", host_name());
  w.attribute("/", "cpu", cpu_model());
  w.attribute("/", "build", std::string(b.compiler) + ", " + build_target_description());
  w.attribute("/", "start_time_utc", facts.start_utc);
  w.attribute("/", "end_time_utc", facts.end_utc);
  w.attribute("/", "wall_time_s", facts.wall_time_s);
  w.attribute("/", "jobs", static_cast<std::int64_t>(facts.jobs));
  w.attribute("/", "time_series", std::string(to_string(facts.time_series)));
  w.text("/header/campaign_yaml", read_text_file(spec.file), "the campaign file as it was read");
  w.text("/header/base_resolved_yaml", facts.base_resolved_yaml,
         "the base scenario resolved (every key) when the campaign started: each trial loaded this and added its "
         "overrides (conisim run --replay)");
  w.text("/header/fingerprint", fingerprint, "campaign identity (journal's first line)");
  // Relative to the working directory when the file lies below it (a campaign run from its
  // checkout), so that committed results name no machine's paths; absolute otherwise.
  const std::filesystem::path absolute = std::filesystem::absolute(spec.file).lexically_normal();
  const std::filesystem::path relative = absolute.lexically_relative(std::filesystem::current_path());
  const bool below = !relative.empty() && *relative.begin() != "..";
  w.text("/header/campaign_file", (below ? relative : absolute).string(),
         "replays (conisim run --replay) load it, relative to the working directory unless absolute");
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
  auto column = [&](const std::string& name, auto get, const char* units, const char* what) {
    for (std::size_t i = 0; i < n; ++i) col[i] = static_cast<double>(get(records[i]));
    w.matrix("/trials/" + name, col.data(), n, 1, {units, "", what, ""});
  };
  const auto& columns = record_columns();
  for (std::size_t c = 0; c < columns.size(); ++c)
    column(
        columns[c].name, [&](const TrialRecord& r) { return record_column_value(r, c); }, columns[c].unit,
        columns[c].description);
  column(
      "cell", [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].cell; }, "-",
      "cell, row-major over /header/axis_order");
  column(
      "trial", [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].trial; }, "-",
      "trial within its cell");
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    column(
        "level_" + spec.axes[a].name,
        [&](const TrialRecord& r) { return trials[static_cast<std::size_t>(r.index)].levels[a]; }, "-",
        "level index on this axis (/header/axes/NAME)");
  for (std::size_t i = 0; i < n; ++i)
    keys[i] = records[i].key, seeds[i] = std::to_string(records[i].seed), messages[i] = records[i].message;
  w.strings("/trials/key", keys, "trial key: axis=level/.../trial=k");
  w.strings("/trials/seed", seeds,
            "sim.seed of the trial (decimal uint64): conisim run BASE --set sim.seed=... replays it");
  w.strings("/trials/message", messages, "outcome message");
  std::int64_t series = 0;
  if (facts.time_series != TimeSeriesMode::none && !facts.series_dir.empty()) {
    for (const auto& r : records) {
      const auto file = facts.series_dir / (std::to_string(r.index) + ".h5");
      std::error_code ec;
      if (!std::filesystem::exists(file, ec)) continue;
      w.copy_from(file, "/", series_group_name(r.index));
      w.attribute(series_group_name(r.index), "key", r.key);
      ++series;
    }
  }
  w.commit();
  return series;
}

}  // namespace conisim
