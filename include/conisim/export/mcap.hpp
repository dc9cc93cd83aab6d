#pragma once
// An MCAP writer (https://mcap.dev/spec, format version 0), written from the public specification:
// magic, Header, the data section (Schema and Channel records, then Chunks of Message records, each
// chunk followed by one Message Index per channel), Data End, a summary section (every Schema and
// Channel again, Statistics, one Chunk Index per chunk), Summary Offsets, Footer, magic. Chunks are
// zstd-compressed (libzstd) or stored. The whole file is built in memory; the caller writes it with
// io::write_file_atomically, so a reader never sees a truncated recording.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

enum class McapCompression { none, zstd };
inline constexpr EnumLabel<McapCompression> kMcapCompressionLabels[] = {{McapCompression::none, "none"},
                                                                        {McapCompression::zstd, "zstd"}};
inline std::span<const EnumLabel<McapCompression>> enum_labels(McapCompression) { return kMcapCompressionLabels; }

struct McapWriterOptions {
  McapCompression compression = McapCompression::zstd;
  int zstd_level = 3;                          // libzstd's level (1-19): 3 is its own default
  std::size_t chunk_size_bytes = 1024 * 1024;  // a chunk is closed once its records reach this (bytes)
  std::string profile = "ros2";                // the Header's profile: rosbag2's well-known profile
  std::string library = "conisim";             // the Header's library field
  /// Throws InputError naming the field.
  void validate() const;
};

/// What the Statistics record of a finished file says.
struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;  // log times (ns)
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class McapWriter {
 public:
  explicit McapWriter(McapWriterOptions options = {});
  /// A schema (e.g. name "tf2_msgs/msg/TFMessage", encoding "ros2msg", the concatenated .msg text);
  /// ids start at 1 (0 means "no schema" in MCAP).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel on a schema added before; ids start at 0.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::vector<std::pair<std::string, std::string>>& metadata = {});
  /// One message (log and publish time in ns). Sequence numbers count per channel from 0.
  void add_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                   std::string_view data);
  /// Closes the last chunk and returns the complete file. The writer is spent afterwards.
  std::string finish();
  const McapStatistics& statistics() const { return stats_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length, index_length, compressed_size, uncompressed_size;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;  // channel -> its Message Index's offset
  };
  void flush_chunk();
  McapWriterOptions o_;
  std::string file_;   // magic, header and the data section so far
  std::string chunk_;  // the open chunk's records, uncompressed
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>>
      chunk_index_;  // channel -> (time, offset)
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<std::string> schema_records_, channel_records_;  // repeated in the summary
  std::vector<std::uint32_t> sequence_;                        // next sequence number per channel
  std::vector<ChunkIndexEntry> chunks_;
  McapStatistics stats_;
  bool finished_ = false;
};

}  // namespace conisim
