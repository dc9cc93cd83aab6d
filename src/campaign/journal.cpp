#include "conisim/campaign/journal.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <type_traits>

#include "conisim/core/fields.hpp"
#include "conisim/io/output_file.hpp"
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

std::string crc_hex(const std::string& text) {
  const uLong crc =
      ::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08lx", static_cast<unsigned long>(crc & 0xffffffffUL));
  return buf;
}

bool is_crc_field(const std::string& f) {
  return f.size() == 8 && f.find_first_not_of("0123456789abcdef") == std::string::npos;
}

/// The message cut to kMaxJournalMessage bytes, on a UTF-8 character boundary.
std::string cut_message(std::string m) {
  if (m.size() <= kMaxJournalMessage) return m;
  std::size_t n = kMaxJournalMessage;
  while (n > 0 && (static_cast<unsigned char>(m[n]) & 0xC0) == 0x80) --n;
  m.resize(n);
  return m + "...";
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
  std::string line = std::string(kJournalMagic) + "\t" + clean(spec.name) + "\t" + buf + "\tshard " +
                     std::to_string(shard) + "/" + std::to_string(shards);
  // The plugin libraries the trials load, by content: a resume after their code changed is
  // refused with both lists named (a campaign without plugins keeps its old fingerprint).
  if (!spec.code_hashes.empty()) {
    line += "\tcode sha256";
    for (std::size_t i = 0; i < spec.code_hashes.size(); ++i) line += (i ? "," : " ") + spec.code_hashes[i];
  }
  return line;
}

bool same_campaign(const std::string& a, const std::string& b) {
  const auto fa = split_tabs(a), fb = split_tabs(b);
  const std::string magic = "conisim-campaign-journal/";
  return fa.size() >= 3 && fb.size() >= 3 && fa[0].rfind(magic, 0) == 0 && fb[0].rfind(magic, 0) == 0 &&
         fa[1] == fb[1] && fa[2] == fb[2];
}

std::string journal_line(const TrialRecord& r) {
  std::ostringstream o;
  o << "R\t" << r.index << '\t' << clean(r.key) << '\t' << r.seed << '\t' << (r.ran ? 1 : 0) << '\t'
    << to_string(r.outcome) << '\t' << num(r.outcome_time_s);
  for (std::size_t i = 0; i < kOriginalRecordMetrics; ++i) o << '\t' << num(r.metrics[i]);
  o << '\t' << num(r.wall_time_s) << '\t' << clean(cut_message(r.message));
  for (std::size_t i = kOriginalRecordMetrics; i < r.metrics.size(); ++i) o << '\t' << num(r.metrics[i]);
  o << "\tEND";
  const std::string body = o.str();
  return body + "\t" + crc_hex(body) + "\n";
}

namespace {

/// One record line (without its newline) into *r: nothing when it parses, else why not. A line
/// without a checksum is taken only from a format-1 journal (*legacy set).
std::optional<JournalDiscard> parse_line(const std::string& line, bool format1, TrialRecord* r, bool* legacy) {
  std::vector<std::string> f = split_tabs(line);
  *legacy = false;
  if (f.size() >= 2 && f[f.size() - 2] == "END" && is_crc_field(f.back())) {
    if (crc_hex(line.substr(0, line.size() - 9)) != f.back()) return JournalDiscard::checksum;
    f.pop_back();
  } else if (!f.empty() && f.back() == "END") {
    if (!format1) return JournalDiscard::checksum;  // every line of this format carries one
    *legacy = true;
  } else {
    return JournalDiscard::malformed;
  }
  const auto& infos = record_metric_infos();
  // Every metric, or (an older conisim's line) the original ones and a prefix of the newer: the rest are 0.
  if (f.size() < kOriginalFields || f.size() > kOriginalFields + infos.size() - kOriginalRecordMetrics || f[0] != "R")
    return JournalDiscard::malformed;
  bool ok =
      parse_number(f[1], &r->index) && r->index >= 0 && parse_number(f[3], &r->seed) && (f[4] == "0" || f[4] == "1");
  r->key = f[2];
  r->ran = f[4] == "1";
  bool known = false;
  for (const auto& e : enum_labels(TrialOutcome{}))
    if (f[5] == e.label) r->outcome = e.value, known = true;
  ok = ok && known && parse_number(f[6], &r->outcome_time_s);
  for (std::size_t k = 0; k < kOriginalRecordMetrics; ++k)
    ok = ok && parse_metric(f[kHead + k], infos[k], &r->metrics[k]);
  const std::size_t at = kHead + kOriginalRecordMetrics;
  ok = ok && parse_number(f[at], &r->wall_time_s);
  r->message = f[at + 1];
  for (std::size_t k = kOriginalRecordMetrics; at + 2 + k - kOriginalRecordMetrics < f.size() - 1; ++k)
    ok = ok && parse_metric(f[at + 2 + k - kOriginalRecordMetrics], infos[k], &r->metrics[k]);
  if (!ok) return JournalDiscard::malformed;
  return std::nullopt;
}

std::string format1_fingerprint(const std::string& fingerprint) {
  const std::string magic = kJournalMagic;
  return fingerprint.rfind(magic, 0) == 0 ? kJournalMagicFormat1 + fingerprint.substr(magic.size()) : fingerprint;
}

}  // namespace

std::int64_t JournalRead::total_discarded() const {
  std::int64_t n = 0;
  for (const auto d : discarded) n += d;
  return n;
}

std::string JournalRead::summary() const {
  const std::int64_t n = total_discarded();
  if (n == 0) return "";
  std::string s = std::to_string(n) + " journal line" + (n == 1 ? "" : "s") + " discarded (";
  bool first = true;
  for (const auto& e : enum_labels(JournalDiscard{})) {
    const auto k = discarded[static_cast<std::size_t>(e.value)];
    if (k == 0) continue;
    s += (first ? "" : ", ") + std::to_string(k) + " " + e.label;
    first = false;
  }
  return s + "); " + (n == 1 ? "its trial runs" : "their trials run") + " again";
}

JournalRead read_journal(const std::filesystem::path& journal, const std::string& fingerprint,
                         std::span<const CampaignTrial> expansion, int shard, int shards) {
  JournalRead out;
  std::ifstream in(journal, std::ios::binary);
  if (!in) return out;
  std::vector<bool> have(expansion.size(), false);
  std::vector<TrialRecord> taken;
  bool header = true;
  auto line_done = [&](const std::string& line, bool complete, bool too_long) {
    if (header) {
      header = false;
      if (!complete && !too_long && (fingerprint + "\n").rfind(line, 0) == 0) return;  // torn while being started
      out.format1 = line == format1_fingerprint(fingerprint);
      if (!too_long && line != fingerprint && !out.format1) {
        const auto a = split_tabs(line), b = split_tabs(fingerprint);
        const auto code = [](const std::vector<std::string>& f) {
          return f.size() > 4 ? f[4] : std::string("no plugins");
        };
        if (a.size() >= 4 && b.size() >= 4 && std::equal(a.begin(), a.begin() + 4, b.begin()) && code(a) != code(b))
          throw InputError(journal.string() + ": the plugin libraries this campaign loads changed since it started (" +
                           "journal: " + code(a) + "; now: " + code(b) +
                           "): its records were made with other code. Use a new --out directory, or the old library.");
      }
      if (too_long || (line != fingerprint && !out.format1))
        throw InputError(journal.string() + ": journal of another campaign or shard (\"" +
                         (too_long ? line.substr(0, 200) + "..." : line) + "\"); expected \"" + fingerprint +
                         "\". Use a new --out directory.");
      return;
    }
    auto discard = [&](JournalDiscard d) { ++out.discarded[static_cast<std::size_t>(d)]; };
    if (too_long) return discard(JournalDiscard::too_long);
    if (!complete) return discard(JournalDiscard::torn);  // a kill mid-write: that trial did not finish
    TrialRecord r;
    bool legacy = false;
    if (const auto why = parse_line(line, out.format1, &r, &legacy)) return discard(*why);
    if (static_cast<std::uint64_t>(r.index) >= expansion.size()) return discard(JournalDiscard::unknown_trial);
    const CampaignTrial& t = expansion[static_cast<std::size_t>(r.index)];
    if (r.index % shards != shard - 1) return discard(JournalDiscard::other_shard);
    if (t.index != r.index || t.key != r.key || t.seed != r.seed) return discard(JournalDiscard::key_or_seed);
    if (have[static_cast<std::size_t>(r.index)]) return discard(JournalDiscard::duplicate);
    have[static_cast<std::size_t>(r.index)] = true;
    out.legacy += legacy ? 1 : 0;
    taken.push_back(std::move(r));
  };
  std::string line;
  bool too_long = false;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      const char c = buf[i];
      if (c == '\n') {
        line_done(line, true, too_long);
        line.clear();
        too_long = false;
      } else if (!too_long) {
        if (line.size() >= kMaxJournalLine) {
          too_long = true;
          line.clear();
        } else {
          line.push_back(c);
        }
      }
    }
  }
  if (!line.empty() || too_long) line_done(line, false, too_long);
  std::sort(taken.begin(), taken.end(), [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
  out.records = std::move(taken);
  return out;
}

void open_journal(const std::filesystem::path& journal, const std::string& fingerprint) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(journal, ec);
  bool fresh = ec || size == 0;
  if (!fresh && size <= fingerprint.size()) {  // torn while being started (read_journal took it as empty)
    std::ifstream in(journal, std::ios::binary);
    std::string head((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fresh = head.find('\n') == std::string::npos;
  }
  if (fresh) {
    io::write_file_atomically(journal, fingerprint + "\n");
    return;
  }
  std::ifstream in(journal, std::ios::binary);
  in.seekg(-1, std::ios::end);
  char last = 0;
  in.get(last);
  if (last != '\n' && !append_journal_line(journal, "\n"))
    throw io::WriteError("cannot write " + journal.string() + ": cannot end its torn last line");
}

bool append_journal_line(const std::filesystem::path& journal, const std::string& line) {
  const int fd = ::open(journal.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return false;
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const bool closed = ::close(fd) == 0;
  return written && synced && closed;
}

}  // namespace conisim
