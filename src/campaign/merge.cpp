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

namespace conisim {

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
  std::vector<std::string> numeric(std::begin(kExpansionColumns), std::end(kExpansionColumns));
  for (const RecordColumn& c : record_columns()) numeric.push_back(c.name);
  for (const auto& a : axes) numeric.push_back("level_" + a);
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
  std::vector<std::size_t> order(index.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return index[a] < index[b]; });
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
    std::vector<double> walls;
    for (const auto& sh : shards) walls.push_back(sh.h5->number_attribute("/", "wall_time_s"));
    w.matrix("/header/shards/wall_time_s", walls.data(), walls.size(), 1,
             {"s", "", "per merged shard: wall time of its run", ""});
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
  } catch (const io::WriteError&) {  // the output, not an input: exit 1
    throw;
  } catch (const std::exception& e) {
    // A shard's header lacking an attribute, or a dataset of the wrong type (H5Reader names it).
    throw InputError(std::string("merge: ") + e.what());
  }
}

}  // namespace conisim
