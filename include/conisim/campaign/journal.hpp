#pragma once
// The journal (journal.tsv): its first line names the campaign and shard (the fingerprint), then
// one line per finished trial, appended with one write + fsync by the worker that ran it, so a
// killed run resumes without losing or repeating a trial. A torn last line (a kill mid-write) is
// ignored and its trial runs again. Line layout (tab-separated):
//   R index key seed ran outcome outcome_time_s M1..M9 wall_time_s message M10.. END
// where M are the record metrics in declaration order (records.hpp): the first
// kOriginalRecordMetrics before wall_time_s and message, as the first journals wrote them, and
// every newer one after the message. A line without the newest metrics (an older journal) reads
// them as 0.
#include <filesystem>
#include <string>
#include <vector>

#include "conisim/campaign/records.hpp"
#include "conisim/campaign/spec.hpp"

namespace conisim {

inline constexpr const char* kJournalMagic = "conisim-campaign-journal/1";

/// The journal's identity line for a campaign and shard: refuses to resume another campaign's
/// journal. "magic \t name \t hash of the expansion and overrides \t shard K/N".
std::string campaign_fingerprint(const CampaignSpec& spec, int shard, int shards);

std::string journal_line(const TrialRecord& r);
/// The journal's records; none when the file does not exist. Throws InputError when its first
/// line is not `fingerprint`.
std::vector<TrialRecord> read_journal(const std::filesystem::path& journal, const std::string& fingerprint);

/// Starts the journal (the fingerprint line) when it is absent or empty; otherwise ends a torn
/// last line, so the next record does not glue onto it.
void open_journal(const std::filesystem::path& journal, const std::string& fingerprint);
/// Appends one line durably (O_APPEND write + fsync); false when the journal cannot be written.
bool append_journal_line(const std::filesystem::path& journal, const std::string& line);

/// Tab-separated fields ("a\tb" -> {a, b}).
std::vector<std::string> split_tabs(const std::string& s);

}  // namespace conisim
