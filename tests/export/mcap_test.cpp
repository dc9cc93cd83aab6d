// The MCAP writer against the specification's layout, read back by a record walker written here
// from the specification (tests/node/check_mcap.mjs reads real exports with @mcap/core).
#include "conisim/export/mcap.hpp"

#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace conisim {
namespace {

const std::string kMagic("\x89MCAP0\r\n", 8);

struct Cursor {
  std::string_view s;
  std::size_t at = 0;
  template <class T> T get() {
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i));
    at += sizeof(T);
    return v;
  }
  std::string_view take(std::size_t n) {
    const std::string_view v = s.substr(at, n);
    at += n;
    return v;
  }
  std::string_view str() { return take(get<std::uint32_t>()); }
};

struct Record {
  std::uint8_t op;
  std::size_t offset;  // of the opcode
  std::string_view body;
};

// Records from `from` to `to` (offsets into s).
std::vector<Record> records(std::string_view s, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  Cursor c{s, from};
  while (c.at < to) {
    const std::size_t at = c.at;
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    EXPECT_LE(c.at + len, to) << "record at " << at << " runs past its section";
    out.push_back({op, at, c.take(static_cast<std::size_t>(len))});
  }
  EXPECT_EQ(c.at, to);
  return out;
}

std::uint32_t crc(std::string_view b) {
  return static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(b.data()), b.size()));
}

struct Layout {
  std::vector<Record> data, summary, offsets;
  std::uint64_t summary_start, summary_offset_start;
};

// Checks magic, header, footer and both CRCs; returns the sections' records.
Layout parse(const std::string& f) {
  Layout l;
  EXPECT_EQ(f.substr(0, 8), kMagic);
  EXPECT_EQ(f.substr(f.size() - 8), kMagic);
  const std::size_t footer = f.size() - 8 - (1 + 8 + 20);
  Cursor c{f, footer};
  EXPECT_EQ(c.get<std::uint8_t>(), 0x02);
  EXPECT_EQ(c.get<std::uint64_t>(), 20u);
  l.summary_start = c.get<std::uint64_t>();
  l.summary_offset_start = c.get<std::uint64_t>();
  const auto summary_crc = c.get<std::uint32_t>();
  EXPECT_EQ(summary_crc, crc32_z(crc(std::string_view(f).substr(l.summary_start, footer - l.summary_start)),
                                 reinterpret_cast<const Bytef*>(f.data() + footer), 1 + 8 + 16));
  const auto all = records(f, 8, l.summary_start);
  EXPECT_FALSE(all.empty());
  EXPECT_EQ(all.front().op, 0x01);  // Header
  EXPECT_EQ(all.back().op, 0x0F);   // Data End
  Cursor de{all.back().body};
  EXPECT_EQ(de.get<std::uint32_t>(), crc(std::string_view(f).substr(0, all.back().offset)));
  l.data.assign(all.begin() + 1, all.end() - 1);
  l.summary = records(f, l.summary_start, l.summary_offset_start);
  l.offsets = records(f, l.summary_offset_start, footer);
  return l;
}

TEST(Mcap, AnEmptyRecordingHasEveryRequiredSectionAndValidCrcs) {
  McapWriter w;
  const std::string f = w.finish();
  const Layout l = parse(f);
  EXPECT_TRUE(l.data.empty());
  ASSERT_EQ(l.summary.size(), 1u);  // Statistics alone
  EXPECT_EQ(l.summary[0].op, 0x0B);
  Cursor c{l.summary[0].body};
  EXPECT_EQ(c.get<std::uint64_t>(), 0u);  // messages
  ASSERT_EQ(l.offsets.size(), 1u);
}

// Messages on three channels, chunks of about 2 KiB: every chunk decompresses to its stated size
// and CRC, every Message Index points at a Message of its channel and time, and the summary
// repeats the schemas and channels, counts every message and indexes every chunk.
void expect_round_trip(McapCompression compression) {
  McapWriterOptions o;
  o.compression = compression;
  o.chunk_size_bytes = 2048;
  McapWriter w(o);
  const auto s1 = w.add_schema("pkg/msg/A", "ros2msg", "int32 a\n"), s2 = w.add_schema("pkg/msg/B", "ros2msg", "");
  EXPECT_EQ(s1, 1);
  EXPECT_EQ(s2, 2);
  const auto c0 = w.add_channel(s1, "/a", "cdr", {{"k", "v"}}), c1 = w.add_channel(s2, "/b", "cdr"),
             c2 = w.add_channel(s1, "/c", "cdr");
  EXPECT_THROW(w.add_channel(9, "/d", "cdr"), std::invalid_argument);
  std::map<std::uint16_t, int> sent;
  std::vector<std::tuple<std::uint16_t, std::uint64_t, std::string>> messages;
  for (int i = 0; i < 500; ++i) {
    const std::uint16_t ch = i % 7 == 0 ? c1 : (i % 3 == 0 ? c2 : c0);
    const std::string payload(static_cast<std::size_t>(5 + i % 40), static_cast<char>('a' + i % 26));
    w.add_message(ch, 1000u * static_cast<std::uint64_t>(i), 7, payload);
    messages.emplace_back(ch, 1000u * static_cast<std::uint64_t>(i), payload);
    ++sent[ch];
  }
  EXPECT_THROW(w.add_message(3, 0, 0, "x"), std::invalid_argument);
  const std::string f = w.finish();
  const Layout l = parse(f);
  int chunks = 0, found = 0;
  std::map<std::uint64_t, std::size_t> chunk_at;  // file offset of each chunk -> its index
  std::vector<std::string> chunk_records;
  for (const Record& r : l.data) {
    if (r.op != 0x06) continue;
    Cursor c{r.body};
    const auto start = c.get<std::uint64_t>(), end = c.get<std::uint64_t>();
    const auto size = c.get<std::uint64_t>();
    const auto ucrc = c.get<std::uint32_t>();
    const std::string_view comp = c.str();
    const std::string_view data = c.take(static_cast<std::size_t>(c.get<std::uint64_t>()));
    EXPECT_EQ(comp, compression == McapCompression::zstd ? "zstd" : "");
    std::string plain(static_cast<std::size_t>(size), '\0');
    if (compression == McapCompression::zstd) {
      ASSERT_EQ(ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size()), size);
    } else {
      plain = std::string(data);
    }
    EXPECT_EQ(crc(plain), ucrc);
    EXPECT_LE(start, end);
    chunk_at[r.offset] = chunk_records.size();
    chunk_records.push_back(plain);
    ++chunks;
  }
  EXPECT_GT(chunks, 3);
  // Message Index records follow their chunk; each entry points at a Message record of that channel.
  std::size_t current = 0;
  for (const Record& r : l.data) {
    if (r.op == 0x06) current = chunk_at[r.offset];
    if (r.op != 0x07) continue;
    Cursor c{r.body};
    const auto ch = c.get<std::uint16_t>();
    const auto bytes = c.get<std::uint32_t>();
    for (std::uint32_t k = 0; k < bytes / 16; ++k) {
      const auto t = c.get<std::uint64_t>(), off = c.get<std::uint64_t>();
      Cursor m{chunk_records[current], static_cast<std::size_t>(off)};
      ASSERT_EQ(m.get<std::uint8_t>(), 0x05);
      const auto len = m.get<std::uint64_t>();
      EXPECT_EQ(m.get<std::uint16_t>(), ch);
      const auto seq = m.get<std::uint32_t>();
      EXPECT_EQ(m.get<std::uint64_t>(), t);
      EXPECT_EQ(m.get<std::uint64_t>(), 7u);
      const std::string_view payload = m.take(static_cast<std::size_t>(len - 22));
      const auto& [want_ch, want_t, want_payload] = messages[static_cast<std::size_t>(t / 1000)];
      EXPECT_EQ(want_ch, ch);
      EXPECT_EQ(want_payload, payload);
      EXPECT_LT(seq, static_cast<std::uint32_t>(sent[ch]));
      ++found;
    }
  }
  EXPECT_EQ(found, 500);
  int schemas = 0, channels = 0, indexes = 0;
  for (const Record& r : l.summary) {
    schemas += r.op == 0x03, channels += r.op == 0x04, indexes += r.op == 0x08;
    if (r.op == 0x0B) {
      Cursor c{r.body};
      EXPECT_EQ(c.get<std::uint64_t>(), 500u);
      EXPECT_EQ(c.get<std::uint16_t>(), 2u);
      EXPECT_EQ(c.get<std::uint32_t>(), 3u);
      c.get<std::uint32_t>(), c.get<std::uint32_t>();
      EXPECT_EQ(c.get<std::uint32_t>(), static_cast<std::uint32_t>(chunks));
      EXPECT_EQ(c.get<std::uint64_t>(), 0u);
      EXPECT_EQ(c.get<std::uint64_t>(), 499000u);
      const auto bytes = c.get<std::uint32_t>();
      EXPECT_EQ(bytes, 3u * 10u);
      for (int k = 0; k < 3; ++k) {
        const auto ch = c.get<std::uint16_t>();
        EXPECT_EQ(c.get<std::uint64_t>(), static_cast<std::uint64_t>(sent[ch]));
      }
    }
    if (r.op == 0x08) {
      Cursor c{r.body};
      c.get<std::uint64_t>(), c.get<std::uint64_t>();
      const auto offset = c.get<std::uint64_t>();
      EXPECT_TRUE(chunk_at.count(offset)) << "a chunk index points at no chunk";
    }
  }
  EXPECT_EQ(schemas, 2);
  EXPECT_EQ(channels, 3);
  EXPECT_EQ(indexes, chunks);
  EXPECT_EQ(l.offsets.size(), 4u);  // schema, channel, statistics and chunk index groups
  EXPECT_EQ(w.statistics().message_count, 500u);
}

TEST(Mcap, ZstdChunksRoundTripEveryMessageThroughTheirIndexes) { expect_round_trip(McapCompression::zstd); }
TEST(Mcap, StoredChunksRoundTripEveryMessageThroughTheirIndexes) { expect_round_trip(McapCompression::none); }

TEST(Mcap, OptionsOutsideTheirRangeAreRefused) {
  McapWriterOptions o;
  o.zstd_level = 0;
  EXPECT_THROW(o.validate(), InputError);
  o.zstd_level = 3, o.chunk_size_bytes = 10;
  EXPECT_THROW(o.validate(), InputError);
  McapWriter w;
  w.finish();
  EXPECT_THROW(w.finish(), std::logic_error);
}

}  // namespace
}  // namespace conisim
