#include "conisim/campaign/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "conisim/core/fields.hpp"
#include "conisim/math/rng.hpp"

namespace conisim {

namespace {
std::string clean(std::string s) {
  for (char& ch : s)
    if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

// %.17g reads back exactly; an integer-valued count prints as the integer ("3"), as the first
// journals wrote their int64 counters.
std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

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

/// A record metric's field: a count must be an integer, as the first journals' counters were.
bool parse_metric(const std::string& s, const MetricInfo& info, double* out) {
  if (info.type == MetricType::real) return parse_number(s, out);
  std::int64_t v = 0;
  if (!parse_number(s, &v)) return false;
  *out = static_cast<double>(v);
  return true;
}

// R, index, key, seed, ran, outcome, outcome_time_s | metrics | wall_time_s, message | metrics | END
constexpr std::size_t kHead = 7;
constexpr std::size_t kOriginalFields = kHead + kOriginalRecordMetrics + 3;  // wall_time_s, message, END
}  // namespace

std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> f;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, '\t')) f.push_back(item);
  return f;
}

std::string campaign_fingerprint(const CampaignSpec& spec, int shard, int shards) {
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
  return std::string(kJournalMagic) + "\t" + clean(spec.name) + "\t" + buf + "\tshard " + std::to_string(shard) + "/" +
         std::to_string(shards);
}

std::string journal_line(const TrialRecord& r) {
  std::ostringstream o;
  o << "R\t" << r.index << '\t' << clean(r.key) << '\t' << r.seed << '\t' << (r.ran ? 1 : 0) << '\t'
    << to_string(r.outcome) << '\t' << num(r.outcome_time_s);
  for (std::size_t i = 0; i < kOriginalRecordMetrics; ++i) o << '\t' << num(r.metrics[i]);
  o << '\t' << num(r.wall_time_s) << '\t' << clean(r.message);
  for (std::size_t i = kOriginalRecordMetrics; i < r.metrics.size(); ++i) o << '\t' << num(r.metrics[i]);
  o << "\tEND\n";
  return o.str();
}

std::vector<TrialRecord> read_journal(const std::filesystem::path& journal, const std::string& fingerprint) {
  std::vector<TrialRecord> out;
  std::ifstream in(journal);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;
  if (line != fingerprint)
    throw InputError(journal.string() + ": journal of another campaign or shard (\"" + line + "\"); expected \"" +
                     fingerprint + "\". Use a new --out directory.");
  const auto& infos = record_metric_infos();
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: torn by a kill mid-write, the trial did not finish
    const std::vector<std::string> f = split_tabs(line);
    // Every metric, or (an older journal) the original ones and a prefix of the newer: the rest are 0.
    if (f.size() < kOriginalFields || f.size() > kOriginalFields + infos.size() - kOriginalRecordMetrics) continue;
    if (f[0] != "R" || f.back() != "END") continue;  // torn or foreign line
    // A line that ends in END but does not parse (a damaged disk, a hand edit) is treated like
    // a torn one: its trial runs again, and records are deterministic, so nothing is lost.
    TrialRecord r;
    bool ok =
        parse_number(f[1], &r.index) && r.index >= 0 && parse_number(f[3], &r.seed) && (f[4] == "0" || f[4] == "1");
    r.key = f[2];
    r.ran = f[4] == "1";
    bool known = false;
    for (const auto& e : enum_labels(TrialOutcome{}))
      if (f[5] == e.label) r.outcome = e.value, known = true;
    ok = ok && known && parse_number(f[6], &r.outcome_time_s);
    for (std::size_t k = 0; k < kOriginalRecordMetrics; ++k)
      ok = ok && parse_metric(f[kHead + k], infos[k], &r.metrics[k]);
    std::size_t at = kHead + kOriginalRecordMetrics;
    ok = ok && parse_number(f[at], &r.wall_time_s);
    r.message = f[at + 1];
    for (std::size_t k = kOriginalRecordMetrics; at + 2 + k - kOriginalRecordMetrics < f.size() - 1; ++k)
      ok = ok && parse_metric(f[at + 2 + k - kOriginalRecordMetrics], infos[k], &r.metrics[k]);
    if (!ok) continue;
    out.push_back(std::move(r));
  }
  return out;
}

void open_journal(const std::filesystem::path& journal, const std::string& fingerprint) {
  if (!std::filesystem::exists(journal) || std::filesystem::file_size(journal) == 0) {
    std::ofstream(journal) << fingerprint << "\n";
    return;
  }
  std::ifstream in(journal, std::ios::binary);
  in.seekg(-1, std::ios::end);
  char last = 0;
  in.get(last);
  if (last != '\n') std::ofstream(journal, std::ios::app) << "\n";
}

bool append_journal_line(const std::filesystem::path& journal, const std::string& line) {
  const int fd = ::open(journal.c_str(), O_WRONLY | O_APPEND);
  if (fd < 0) return false;
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::fsync(fd);
  ::close(fd);
  return written;
}

}  // namespace conisim
