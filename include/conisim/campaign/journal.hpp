#pragma once
// The journal (journal.tsv): its first line names the campaign and shard (the fingerprint), then
// one line per finished trial, appended with one write + fsync by the worker that ran it, so a
// killed run resumes without losing or repeating a trial. Line layout (tab-separated):
//   R index key seed ran outcome outcome_time_s M1..M9 wall_time_s message M10.. END crc
// where M are the record metrics in declaration order (records.hpp): the first
// kOriginalRecordMetrics before wall_time_s and message, as the first journals wrote them, and
// every newer one after the message; crc is the CRC-32 (zlib's) of the line up to and including
// END, as 8 lower-case hex digits.
//
// A record is trusted only where it proves itself (docs/campaign.md, "Resuming"): a line is
// discarded -- its trial runs again, and it is counted -- when it is torn (no newline: a kill
// mid-write), longer than kMaxJournalLine, malformed, fails its checksum, names a trial outside
// the expansion or another shard's, disagrees with the expansion's key or seed, or repeats a
// trial already read. Records are deterministic, so a re-run loses nothing.
//
// Format 1 (conisim-campaign-journal/1, before line checksums): such a journal of the same
// campaign still resumes; its lines without a checksum are accepted when everything else above
// holds (counted as `legacy`), and the lines appended now carry checksums.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "conisim/campaign/records.hpp"
#include "conisim/campaign/spec.hpp"

namespace conisim {

inline constexpr const char* kJournalMagic = "conisim-campaign-journal/2";
inline constexpr const char* kJournalMagicFormat1 = "conisim-campaign-journal/1";
/// A journal line longer than this is damage (a real one is a few hundred bytes: messages are cut
/// at kMaxJournalMessage).
inline constexpr std::size_t kMaxJournalLine = 64 * 1024;
inline constexpr std::size_t kMaxJournalMessage = 2000;

/// The journal's identity line for a campaign and shard: refuses to resume another campaign's
/// journal. "magic \t name \t hash of the expansion and overrides \t shard K/N".
std::string campaign_fingerprint(const CampaignSpec& spec, int shard, int shards);
/// Two fingerprints name the same campaign (name and hash; any journal format; shards may differ).
bool same_campaign(const std::string& fingerprint_a, const std::string& fingerprint_b);

/// The line for a record, ending in its checksum and a newline.
std::string journal_line(const TrialRecord& r);

/// Why a journal line was not taken.
enum class JournalDiscard { torn, too_long, malformed, checksum, unknown_trial, other_shard, key_or_seed, duplicate };
inline constexpr EnumLabel<JournalDiscard> kJournalDiscardLabels[] = {{JournalDiscard::torn, "torn"},
                                                                      {JournalDiscard::too_long, "too_long"},
                                                                      {JournalDiscard::malformed, "malformed"},
                                                                      {JournalDiscard::checksum, "checksum"},
                                                                      {JournalDiscard::unknown_trial, "unknown_trial"},
                                                                      {JournalDiscard::other_shard, "other_shard"},
                                                                      {JournalDiscard::key_or_seed, "key_or_seed"},
                                                                      {JournalDiscard::duplicate, "duplicate"}};
inline std::span<const EnumLabel<JournalDiscard>> enum_labels(JournalDiscard) { return kJournalDiscardLabels; }

struct JournalRead {
  std::vector<TrialRecord> records;  // at most one per trial, in index order, each matching the expansion
  std::array<std::int64_t, std::size(kJournalDiscardLabels)> discarded{};  // lines, by JournalDiscard
  std::int64_t legacy = 0;                                                 // format-1 lines taken without a checksum
  bool format1 = false;  // the journal's first line is the format-1 fingerprint

  std::int64_t total_discarded() const;
  /// "2 journal lines discarded (1 checksum, 1 torn); their trials run again" ("" when none).
  std::string summary() const;
};

/// The journal's records for the trials of `expansion` in shard `shard` of `shards`; none when
/// the file does not exist. Throws InputError when its first line is not `fingerprint` (or, for
/// an older journal, its format-1 form). No content makes it crash or return a record that is
/// not the expansion's.
JournalRead read_journal(const std::filesystem::path& journal, const std::string& fingerprint,
                         std::span<const CampaignTrial> expansion, int shard = 1, int shards = 1);

/// Starts the journal (the fingerprint line) when it is absent or empty; otherwise ends a torn
/// last line, so the next record does not glue onto it. WriteError when the file cannot be written.
void open_journal(const std::filesystem::path& journal, const std::string& fingerprint);
/// Appends one line durably (O_APPEND write + fsync); false when the journal cannot be written.
bool append_journal_line(const std::filesystem::path& journal, const std::string& line);

/// Tab-separated fields ("a\tb" -> {a, b}).
std::vector<std::string> split_tabs(const std::string& s);

}  // namespace conisim
