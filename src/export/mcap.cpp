#include "conisim/export/mcap.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace conisim {
namespace {

// Record opcodes (MCAP specification, "Records").
namespace op {
constexpr std::uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
                       kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E,
                       kDataEnd = 0x0F;
}  // namespace op
using namespace op;
constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes

// Little-endian primitives and the spec's composite types into a byte string.
struct Bytes {
  std::string s;
  template <class T> Bytes& put(T v) {
    static_assert(std::is_integral_v<T>);
    for (std::size_t i = 0; i < sizeof(T); ++i)
      s.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
    return *this;
  }
  Bytes& str(std::string_view v) {  // String: uint32 length, then the bytes
    put(static_cast<std::uint32_t>(v.size()));
    s.append(v);
    return *this;
  }
  Bytes& raw(std::string_view v) {
    s.append(v);
    return *this;
  }
};

void put_record(std::string* out, std::uint8_t op, std::string_view content) {
  Bytes b;
  b.put(op).put(static_cast<std::uint64_t>(content.size()));
  out->append(b.s);
  out->append(content);
}

std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  return static_cast<std::uint32_t>(
      ::crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<z_size_t>(bytes.size())));
}

}  // namespace

void McapWriterOptions::validate() const {
  if (zstd_level < 1 || zstd_level > ZSTD_maxCLevel())
    throw InputError("mcap.zstd_level: " + std::to_string(zstd_level) + " is outside [1, " +
                     std::to_string(ZSTD_maxCLevel()) + "]");
  if (chunk_size_bytes < 1024) throw InputError("mcap.chunk_size_bytes: below 1024 bytes");
}

McapWriter::McapWriter(McapWriterOptions options) : o_(std::move(options)) {
  o_.validate();
  file_.append(kMagic, 8);
  put_record(&file_, kHeader, Bytes{}.str(o_.profile).str(o_.library).s);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (finished_) throw std::logic_error("McapWriter: add_schema after finish");
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max() - 1u)
    throw std::length_error("McapWriter: too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string rec;
  put_record(&rec, kSchema,
             Bytes{}.put(id).str(name).str(encoding).put(static_cast<std::uint32_t>(data.size())).raw(data).s);
  file_ += rec;
  schema_records_.push_back(std::move(rec));
  stats_.schema_count = static_cast<std::uint16_t>(schema_records_.size());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const std::vector<std::pair<std::string, std::string>>& metadata) {
  if (finished_) throw std::logic_error("McapWriter: add_channel after finish");
  if (schema_id == 0 || schema_id > schema_records_.size())
    throw std::invalid_argument("McapWriter: channel '" + std::string(topic) + "' names an unknown schema");
  if (channel_records_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("McapWriter: too many channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Bytes map;  // Map<string, string>: uint32 byte length, then the pairs
  for (const auto& [k, v] : metadata) map.str(k).str(v);
  std::string rec;
  put_record(&rec, kChannel,
             Bytes{}
                 .put(id)
                 .put(schema_id)
                 .str(topic)
                 .str(message_encoding)
                 .put(static_cast<std::uint32_t>(map.s.size()))
                 .raw(map.s)
                 .s);
  file_ += rec;
  channel_records_.push_back(std::move(rec));
  sequence_.push_back(0);
  stats_.channel_count = static_cast<std::uint32_t>(channel_records_.size());
  stats_.channel_message_counts[id] = 0;
  return id;
}

void McapWriter::add_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                             std::string_view data) {
  if (finished_) throw std::logic_error("McapWriter: add_message after finish");
  if (channel_id >= channel_records_.size()) throw std::invalid_argument("McapWriter: unknown channel");
  if (chunk_.empty()) chunk_start_ = log_time_ns, chunk_end_ = log_time_ns;
  chunk_start_ = std::min(chunk_start_, log_time_ns), chunk_end_ = std::max(chunk_end_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Bytes head;
  head.put(kMessage).put(static_cast<std::uint64_t>(2 + 4 + 8 + 8 + data.size()));
  head.put(channel_id).put(sequence_[channel_id]++).put(log_time_ns).put(publish_time_ns);
  chunk_ += head.s;
  chunk_.append(data);
  if (stats_.message_count == 0) stats_.message_start_time = log_time_ns, stats_.message_end_time = log_time_ns;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= o_.chunk_size_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  std::string compressed;
  std::string_view records = chunk_;
  const char* compression = "";
  if (o_.compression == McapCompression::zstd) {
    compressed.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n =
        ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), o_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    records = compressed;
    compression = "zstd";
  }
  ChunkIndexEntry e{};
  e.start_time = chunk_start_, e.end_time = chunk_end_;
  e.chunk_offset = file_.size();
  e.compressed_size = records.size(), e.uncompressed_size = chunk_.size();
  put_record(&file_, kChunk,
             Bytes{}
                 .put(chunk_start_)
                 .put(chunk_end_)
                 .put(static_cast<std::uint64_t>(chunk_.size()))
                 .put(crc32_of(chunk_))
                 .str(compression)
                 .put(static_cast<std::uint64_t>(records.size()))
                 .raw(records)
                 .s);
  e.chunk_length = file_.size() - e.chunk_offset;
  // One Message Index per channel with messages in the chunk, in channel order.
  const std::uint64_t index_start = file_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    Bytes arr;
    for (const auto& [t, off] : entries) arr.put(t).put(off);
    e.index_offsets.emplace_back(channel, file_.size());
    put_record(&file_, kMessageIndex, Bytes{}.put(channel).put(static_cast<std::uint32_t>(arr.s.size())).raw(arr.s).s);
  }
  e.index_length = file_.size() - index_start;
  chunks_.push_back(std::move(e));
  stats_.chunk_count = static_cast<std::uint32_t>(chunks_.size());
  chunk_.clear();
  chunk_index_.clear();
}

std::string McapWriter::finish() {
  if (finished_) throw std::logic_error("McapWriter: finish twice");
  flush_chunk();
  finished_ = true;
  // Data End carries the CRC of every byte before it (magic and header included).
  put_record(&file_, kDataEnd, Bytes{}.put(crc32_of(file_)).s);
  const std::uint64_t summary_start = file_.size();
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, auto&& write) {
    const std::uint64_t start = file_.size();
    write();
    if (file_.size() > start) groups.push_back({op, start, file_.size() - start});
  };
  group(kSchema, [&] {
    for (const std::string& r : schema_records_) file_ += r;
  });
  group(kChannel, [&] {
    for (const std::string& r : channel_records_) file_ += r;
  });
  group(kStatistics, [&] {
    Bytes counts;
    for (const auto& [c, n] : stats_.channel_message_counts) counts.put(c).put(n);
    put_record(&file_, kStatistics,
               Bytes{}
                   .put(stats_.message_count)
                   .put(stats_.schema_count)
                   .put(stats_.channel_count)
                   .put(std::uint32_t{0})  // attachments
                   .put(std::uint32_t{0})  // metadata
                   .put(stats_.chunk_count)
                   .put(stats_.message_start_time)
                   .put(stats_.message_end_time)
                   .put(static_cast<std::uint32_t>(counts.s.size()))
                   .raw(counts.s)
                   .s);
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndexEntry& e : chunks_) {
      Bytes offsets;
      for (const auto& [c, off] : e.index_offsets) offsets.put(c).put(off);
      put_record(&file_, kChunkIndex,
                 Bytes{}
                     .put(e.start_time)
                     .put(e.end_time)
                     .put(e.chunk_offset)
                     .put(e.chunk_length)
                     .put(static_cast<std::uint32_t>(offsets.s.size()))
                     .raw(offsets.s)
                     .put(e.index_length)
                     .str(o_.compression == McapCompression::zstd ? "zstd" : "")
                     .put(e.compressed_size)
                     .put(e.uncompressed_size)
                     .s);
    }
  });
  const std::uint64_t summary_offset_start = file_.size();
  for (const Group& g : groups) put_record(&file_, kSummaryOffset, Bytes{}.put(g.op).put(g.start).put(g.length).s);
  // Footer: the summary CRC covers the summary and summary-offset sections and the footer's own
  // fields before the CRC (opcode, length, summary_start, summary_offset_start).
  Bytes footer;
  footer.put(kFooter).put(std::uint64_t{8 + 8 + 4}).put(summary_start).put(summary_offset_start);
  std::uint32_t crc = crc32_of(std::string_view(file_).substr(summary_start));
  crc = crc32_of(footer.s, crc);
  footer.put(crc);
  file_ += footer.s;
  file_.append(kMagic, 8);
  return std::move(file_);
}

}  // namespace conisim
