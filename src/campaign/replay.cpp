#include "conisim/campaign/replay.hpp"

#include <charconv>

#include "conisim/campaign/campaign_file.hpp"
#include "conisim/campaign/journal.hpp"
#include "conisim/campaign/merge.hpp"
#include "conisim/core/fields.hpp"

namespace conisim {

ReplaySpec replay_spec(const std::filesystem::path& campaign_h5, const std::string& id) {
  CampaignFileData d;
  try {
    d = read_campaign_file(campaign_h5);
  } catch (const InputError& e) {
    throw InputError(std::string("--replay: ") + e.what());
  }
  if (is_joined_fingerprint(d.fingerprint))
    throw InputError("--replay: " + campaign_h5.string() +
                     " joins several campaigns (conisim merge --join): replay the trial from its own campaign's file "
                     "(/header/joined/campaign_file)");
  const std::filesystem::path file = d.campaign_file;
  std::error_code ec;  // a name too long for the file system is "gone" too, not a throw
  if (file.empty() || !std::filesystem::exists(file, ec))
    throw InputError("--replay: the campaign file '" + file.string() + "' named in " + campaign_h5.string() +
                     " is gone");
  const CampaignSpec spec = load_campaign(file);
  if (!same_campaign(d.fingerprint, campaign_fingerprint(spec, 1, 1)))
    throw InputError("--replay: " + file.string() + " no longer expands to the trials of " + campaign_h5.string() +
                     " (fingerprint differs)");
  const auto& keys = d.strings.at("key");
  const auto& index = d.column("index");
  std::int64_t wanted = -1;
  const bool numeric = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos &&
                       std::from_chars(id.data(), id.data() + id.size(), wanted).ec == std::errc();
  std::size_t row = d.rows;
  for (std::size_t i = 0; i < d.rows; ++i)
    if (numeric ? static_cast<std::int64_t>(index[i]) == wanted : keys[i] == id) row = i;
  if (row == d.rows)
    throw InputError("--trial: no trial '" + id + "' in " + campaign_h5.string() + " (give its index or key)");
  const auto trials = expand_campaign(spec);
  const auto at =
      static_cast<std::size_t>(index[row]);  // < cells x trials of the file's header, which matches the spec
  if (at >= trials.size())
    throw InputError("--replay: trial index " + std::to_string(at) + " is outside the campaign's expansion");
  const CampaignTrial& t = trials[at];
  ReplaySpec r;
  r.base = spec.base;
  r.base_yaml = d.base_resolved_yaml;
  r.overrides = trial_overrides(spec, t);
  r.record = d.record(row);
  if (r.record.seed != t.seed)
    throw InputError("--replay: trial " + id + "'s seed in the file differs from the campaign's expansion");
  return r;
}

}  // namespace conisim
