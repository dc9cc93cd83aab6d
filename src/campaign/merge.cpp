#include "conisim/campaign/merge.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "conisim/campaign/campaign_file.hpp"
#include "conisim/campaign/journal.hpp"
#include "conisim/core/error.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/io/h5.hpp"
#include "conisim/io/output_file.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {

namespace {
/// The numeric /trials columns of an output file with these axes.
std::vector<std::string> output_numeric_columns(const std::vector<std::string>& axes) {
  std::vector<std::string> numeric(std::begin(kExpansionColumns), std::end(kExpansionColumns));
  for (const RecordColumn& c : record_columns()) numeric.push_back(c.name);
  for (const auto& a : axes) numeric.push_back("level_" + a);
  return numeric;
}

/// Row positions sorted by trial index.
std::vector<std::size_t> order_by_index(const std::vector<double>& index) {
  std::vector<std::size_t> order(index.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return index[a] < index[b]; });
  return order;
}

/// Every /trials column, its rows in `order`.
void write_trial_columns(io::H5Writer& w, const std::vector<std::string>& numeric,
                         std::map<std::string, std::vector<double>>& num_cols,
                         std::map<std::string, std::vector<std::string>>& str_cols,
                         const std::vector<std::size_t>& order) {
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
}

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
    if (!sh.h5->exists("/header/fingerprint"))
      throw InputError("merge: " + sh.path.string() + " is not a campaign file");
    const auto f = split_tabs(sh.h5->text("/header/fingerprint"));
    if (f.size() != 4 || (f[0] != kJournalMagic && f[0] != kJournalMagicFormat1) ||
        std::sscanf(f[3].c_str(), "shard %d/%d", &sh.k, &sh.n) != 2)
      throw InputError("merge: " + sh.path.string() + ": unreadable campaign fingerprint");
    const std::string id = f[0] + "\t" + f[1] + "\t" + f[2];
    if (identity.empty()) identity = id, n_shards = sh.n;
    if (id != identity)
      throw InputError("merge: " + sh.path.string() + " belongs to another campaign (" + f[1] + ", " + f[2] + ")");
    if (sh.n != n_shards)
      throw InputError("merge: " + sh.path.string() + " was cut into " + std::to_string(sh.n) + " shards, not " +
                       std::to_string(n_shards));
    for (const auto& o : shards)
      if (o.k == sh.k)
        throw InputError("merge: shard " + std::to_string(sh.k) + "/" + std::to_string(sh.n) + " given twice (" +
                         o.path.string() + ", " + sh.path.string() + ")");
    shards.push_back(std::move(sh));
  }
  // Columns, concatenated, then every column permuted by index.
  const io::H5Reader& first = *shards.front().h5;
  const auto axes = first.strings("/header/axis_order");
  const std::vector<std::string> numeric = output_numeric_columns(axes);
  std::map<std::string, std::vector<double>> num_cols;
  std::map<std::string, std::vector<std::string>> str_cols;
  bool complete = static_cast<int>(shards.size()) == n_shards;
  for (const auto& sh : shards) {
    // Read whole and checked (a short or out-of-range column is an InputError naming the file);
    // a column newer than the shard's file (a metric declared after it was written) merges as zeros.
    const CampaignFileData d = read_campaign_file(sh.path);
    if (d.axes != axes)
      throw InputError("merge: " + sh.path.string() + " has other axes than " + shards.front().path.string());
    for (const auto& c : numeric) num_cols[c].insert(num_cols[c].end(), d.column(c).begin(), d.column(c).end());
    for (const char* c : kStringColumns)
      str_cols[c].insert(str_cols[c].end(), d.strings.at(c).begin(), d.strings.at(c).end());
    complete = complete && d.complete;
  }
  const auto& index = num_cols["index"];
  const std::vector<std::size_t> order = order_by_index(index);
  for (std::size_t i = 1; i < order.size(); ++i)
    if (index[order[i]] == index[order[i - 1]])
      throw InputError("merge: trial " + std::to_string(static_cast<std::int64_t>(index[order[i]])) +
                       " is in two shards (overlapping slices)");
  io::H5Writer w(out);
  w.text("/header/fingerprint", identity + "\tshard merged of " + std::to_string(n_shards),
         "campaign identity; the shards merged");
  for (const char* t :
       {"/header/campaign_file", "/header/base_scenario", "/header/campaign_yaml", "/header/base_resolved_yaml"})
    w.text(t, first.text(t));
  w.strings("/header/axis_order", axes, "axes, the first slowest");
  for (const auto& a : axes) w.strings("/header/axes/" + a, first.strings("/header/axes/" + a), "levels");
  w.strings("/enums/trial_outcome", first.strings("/enums/trial_outcome"),
            "TrialOutcome labels; /trials/outcome holds the index");
  for (const char* k : {"format", "conisim_version", "git_commit", "campaign_seed", "time_series"})
    w.attribute("/", k, first.string_attribute("/", k));
  // Each shard ran on its own host and clock: their facts, one entry per shard in shard order.
  for (const char* k : {"host", "cpu", "start_time_utc", "end_time_utc"}) {
    std::vector<std::string> per_shard;
    for (const auto& sh : shards) per_shard.push_back(sh.h5->string_attribute("/", k));
    w.strings(std::string("/header/shards/") + k, per_shard, "per merged shard, in the order given");
  }
  {
    std::vector<std::string> per_shard;
    for (const auto& sh : shards) per_shard.push_back(sh.h5->string_attribute_or("/", "build", "unknown"));
    w.strings("/header/shards/build", per_shard, "per merged shard: compiler, -march level, kernels' SIMD level");
    const bool one =
        std::all_of(per_shard.begin(), per_shard.end(), [&](const std::string& x) { return x == per_shard.front(); });
    w.attribute("/", "build", one ? per_shard.front() : std::string("mixed: /header/shards/build"));
  }
  {
    std::vector<double> walls;
    for (const auto& sh : shards) walls.push_back(sh.h5->number_attribute("/", "wall_time_s"));
    w.matrix("/header/shards/wall_time_s", walls.data(), walls.size(), 1,
             {"s", "", "per merged shard: wall time of its run", ""});
  }
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(first.number_attribute("/", "trials_per_cell")));
  w.attribute("/", "complete", static_cast<std::int64_t>(complete ? 1 : 0));
  write_trial_columns(w, numeric, num_cols, str_cols, order);
  for (const auto& sh : shards)
    for (const auto& g : sh.h5->children("/series")) w.copy_from(sh.path, "/series/" + g, "/series/" + g);
  w.commit();
  return {static_cast<int>(shards.size()), n_shards, static_cast<std::int64_t>(order.size()), complete};
}

/// The joined file: every input's rows, the join axis' levels renumbered after the inputs before
/// it, and cell and index recomputed for the joined expansion (row-major, the first axis slowest).
MergeSummary join_files(const std::vector<std::filesystem::path>& inputs, const std::string& axis,
                        const std::filesystem::path& out) {
  if (inputs.size() < 2) throw InputError("merge --join: give two or more campaign.h5 files (or their directories)");
  std::vector<std::filesystem::path> paths;
  std::vector<CampaignFileData> data;
  std::vector<std::unique_ptr<io::H5Reader>> readers;
  for (const auto& in : inputs) {
    paths.push_back(std::filesystem::is_directory(in) ? in / "campaign.h5" : in);
    data.push_back(read_campaign_file(paths.back()));
    readers.push_back(std::make_unique<io::H5Reader>(paths.back()));
  }
  const CampaignFileData& first = data.front();
  const auto where = [&](std::size_t i) { return "merge --join: " + paths[i].string(); };
  const auto axis_at = std::find(first.axes.begin(), first.axes.end(), axis);
  if (axis_at == first.axes.end()) throw InputError(where(0) + " has no axis `" + axis + "`");
  const std::size_t join = static_cast<std::size_t>(axis_at - first.axes.begin());
  const std::string seed = readers.front()->string_attribute("/", "campaign_seed");
  std::vector<std::string> levels;
  std::vector<std::size_t> offset;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const CampaignFileData& d = data[i];
    if (d.axes != first.axes) throw InputError(where(i) + " has other axes than " + paths[0].string());
    if (d.trials_per_cell != first.trials_per_cell)
      throw InputError(where(i) + " has " + std::to_string(d.trials_per_cell) + " trials per cell, not " +
                       std::to_string(first.trials_per_cell));
    if (readers[i]->string_attribute("/", "campaign_seed") != seed)
      throw InputError(where(i) + " has campaign seed " + readers[i]->string_attribute("/", "campaign_seed") +
                       ", not " + seed + ": not the same trials");
    for (const auto& a : first.axes)
      if (a != axis && d.levels.at(a) != first.levels.at(a))
        throw InputError(where(i) + ": axis `" + a + "` has other levels than in " + paths[0].string());
    offset.push_back(levels.size());
    for (const auto& l : d.levels.at(axis)) {
      if (std::find(levels.begin(), levels.end(), l) != levels.end())
        throw InputError(where(i) + ": level `" + l + "` of `" + axis + "` is in two inputs");
      levels.push_back(l);
    }
  }
  // Rows of every input, renumbered; the trials of one (other levels, trial) group must share a
  // seed across the inputs, as they do within one paired campaign.
  const std::vector<std::string> numeric = output_numeric_columns(first.axes);
  std::map<std::string, std::vector<double>> num_cols;
  std::map<std::string, std::vector<std::string>> str_cols;
  std::vector<std::pair<std::size_t, std::int64_t>> series;               // (input, old index) per row, for /series
  std::map<std::string, std::pair<std::string, std::size_t>> group_seed;  // group -> (seed, input)
  const auto trials = first.trials_per_cell;
  bool complete = true;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const CampaignFileData& d = data[i];
    complete = complete && d.complete;
    for (std::size_t r = 0; r < d.rows; ++r) {
      std::int64_t cell = 0;
      std::string group;
      for (std::size_t k = 0; k < first.axes.size(); ++k) {
        const std::string& a = first.axes[k];
        auto level = static_cast<std::int64_t>(d.column("level_" + a)[r]);
        if (k == join) level += static_cast<std::int64_t>(offset[i]);
        const auto n = static_cast<std::int64_t>(k == join ? levels.size() : first.levels.at(a).size());
        cell = cell * n + level;
        if (k != join) group += std::to_string(level) + "/";
      }
      const auto trial = static_cast<std::int64_t>(d.column("trial")[r]);
      group += std::to_string(trial);
      const std::string& s = d.strings.at("seed")[r];
      const auto [it, fresh] = group_seed.emplace(group, std::pair{s, i});
      if (!fresh && it->second.first != s)
        throw InputError(where(i) + ": trial '" + d.strings.at("key")[r] + "' has seed " + s +
                         ", and the same trial of " + paths[it->second.second].string() + " has " + it->second.first +
                         ": not the same trials (the join needs `" + axis +
                         "` paired, the same campaign seed and the "
                         "same levels of every other axis)");
      for (const auto& c : numeric) {
        double v = d.column(c)[r];
        if (c == "level_" + axis) v += static_cast<double>(offset[i]);
        if (c == "cell") v = static_cast<double>(cell);
        if (c == "index") v = static_cast<double>(cell * trials + trial);
        num_cols[c].push_back(v);
      }
      for (const char* c : kStringColumns) str_cols[c].push_back(d.strings.at(c)[r]);
      series.emplace_back(i, static_cast<std::int64_t>(d.column("index")[r]));
    }
  }
  const auto& index = num_cols["index"];
  const std::vector<std::size_t> order = order_by_index(index);
  std::string fingerprints;
  for (const auto& d : data) fingerprints += d.fingerprint + "\n";
  char hash[40];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(derive_seed(0, fingerprints)));
  std::string names;
  for (const auto& d : data) {
    const auto f = split_tabs(d.fingerprint);
    names += (names.empty() ? "" : "+") + (f.size() > 1 ? f[1] : std::string("?"));
  }
  io::H5Writer w(out);
  w.text("/header/fingerprint", std::string(kJournalMagic) + "\t" + names + "\t" + hash + "\tjoined along " + axis,
         "campaign identity: the inputs' campaigns joined along one paired axis");
  for (const char* t :
       {"/header/campaign_file", "/header/base_scenario", "/header/campaign_yaml", "/header/base_resolved_yaml"})
    w.text(t, readers.front()->text(t), "the first input's (every input's: /header/joined)");
  w.strings("/header/axis_order", first.axes, "axes, the first slowest");
  for (const auto& a : first.axes) w.strings("/header/axes/" + a, a == axis ? levels : first.levels.at(a), "levels");
  w.strings("/enums/trial_outcome", readers.front()->strings("/enums/trial_outcome"),
            "TrialOutcome labels; /trials/outcome holds the index");
  for (const char* k : {"format", "conisim_version", "git_commit", "campaign_seed", "time_series"})
    w.attribute("/", k, readers.front()->string_attribute("/", k));
  // Each input's own facts, one entry per input in the order given; an input that is itself a
  // join contributes its own inputs' entries (its /header/joined lists), in their order.
  const auto facts_of = [](const io::H5Reader& r, const std::string& key, const std::string& fallback) {
    const std::string list = "/header/joined/" + key;
    if (r.exists(list)) return r.strings(list);
    return std::vector<std::string>{fallback.empty() ? r.string_attribute("/", key)
                                                     : r.string_attribute_or("/", key, fallback)};
  };
  for (const char* k : {"git_commit", "host", "cpu", "start_time_utc", "end_time_utc"}) {
    std::vector<std::string> per_input;
    for (const auto& r : readers)
      for (auto& v : facts_of(*r, k, "")) per_input.push_back(std::move(v));
    w.strings(std::string("/header/joined/") + k, per_input, "per joined input, in the order given");
  }
  {
    std::vector<std::string> per_input;
    for (const auto& r : readers)
      for (auto& v : facts_of(*r, "build", "unknown")) per_input.push_back(std::move(v));
    w.strings("/header/joined/build", per_input, "per joined input: compiler, -march level, kernels' SIMD level");
    const bool one =
        std::all_of(per_input.begin(), per_input.end(), [&](const std::string& x) { return x == per_input.front(); });
    w.attribute("/", "build", one ? per_input.front() : std::string("mixed: /header/joined/build"));
  }
  for (const char* t :
       {"/header/fingerprint", "/header/campaign_file", "/header/campaign_yaml", "/header/base_resolved_yaml"}) {
    std::vector<std::string> per_input;
    const std::string list = "/header/joined/" + std::string(t).substr(std::string("/header/").size());
    for (const auto& r : readers) {
      if (r->exists(list))
        for (auto& v : r->strings(list)) per_input.push_back(std::move(v));
      else
        per_input.push_back(r->text(t));
    }
    w.strings("/header/joined/" + std::string(t).substr(std::string("/header/").size()), per_input,
              "per joined input, in the order given");
  }
  {
    std::vector<double> walls;
    for (const auto& r : readers) {
      if (r->exists("/header/joined/wall_time_s")) {
        std::size_t rows = 0, cols = 0;
        for (double v : r->matrix("/header/joined/wall_time_s", &rows, &cols)) walls.push_back(v);
      } else {
        walls.push_back(r->number_attribute("/", "wall_time_s"));
      }
    }
    w.matrix("/header/joined/wall_time_s", walls.data(), walls.size(), 1,
             {"s", "", "per joined input: wall time of its run", ""});
  }
  w.attribute("/", "trials_per_cell", static_cast<std::int64_t>(trials));
  w.attribute("/", "complete", static_cast<std::int64_t>(complete ? 1 : 0));
  write_trial_columns(w, numeric, num_cols, str_cols, order);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto [input, old] = series[order[i]];
    const std::string from = series_group_name(old), to = series_group_name(static_cast<std::int64_t>(index[order[i]]));
    if (readers[input]->exists(from)) w.copy_from(paths[input], from, to);
  }
  w.commit();
  return {static_cast<int>(data.size()), static_cast<int>(data.size()), static_cast<std::int64_t>(order.size()),
          complete};
}

}  // namespace

MergeSummary merge_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out) {
  try {
    return merge_files(inputs, out);
  } catch (const InputError&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const io::WriteError&) {  // the output, not an input: exit 1
    throw;
  } catch (const std::exception& e) {
    // A shard's header lacking an attribute, or a dataset of the wrong type (H5Reader names it).
    throw InputError(std::string("merge: ") + e.what());
  }
}

MergeSummary join_campaign_files(const std::vector<std::filesystem::path>& inputs, const std::string& axis,
                                 const std::filesystem::path& out) {
  try {
    return join_files(inputs, axis, out);
  } catch (const InputError&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const io::WriteError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(std::string("merge --join: ") + e.what());
  }
}

bool is_joined_fingerprint(const std::string& fingerprint) {
  const auto f = split_tabs(fingerprint);
  return f.size() == 4 && f[3].rfind("joined along ", 0) == 0;
}

}  // namespace conisim
