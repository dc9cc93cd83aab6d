#include "conisim/io/h5.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/small_disk.hpp"
#include "conisim/io/output_file.hpp"

namespace conisim::io {
namespace {
namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / ("conisim_h5_" + name); }

TEST(H5, WritesAndReadsMatricesTextAndAttributes) {
  const fs::path p = temp("roundtrip.h5");
  fs::remove(p);
  {
    H5Writer w(p);
    const double data[6] = {1, 2, 3, 4, 5, 6};
    w.matrix("/a/b/m", data, 2, 3, {"m", "W", "test", "x,y,z"});
    w.matrix("/t", data, 6, 1, {"s", "", "time", "t"});
    w.text("/config/yaml", "a: 1\n");
    w.attribute("/", "format", std::string("conisim-run"));
    w.attribute("/", "x", 2.5);
    w.commit();
  }
  H5Reader r(p);
  std::size_t rows, cols;
  const auto m = r.matrix("/a/b/m", &rows, &cols);
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(cols, 3u);
  EXPECT_EQ(m[5], 6.0);
  r.matrix("/t", &rows, &cols);
  EXPECT_EQ(cols, 1u);
  EXPECT_EQ(r.text("/config/yaml"), "a: 1\n");
  EXPECT_EQ(r.string_attribute("/a/b/m", "units"), "m");
  EXPECT_EQ(r.string_attribute("/", "format"), "conisim-run");
  EXPECT_EQ(r.number_attribute("/", "x"), 2.5);
  EXPECT_FALSE(r.exists("/nope/x"));
  fs::remove(p);
}

TEST(H5, UncommittedWriterLeavesNoFileBehind) {
  const fs::path p = temp("aborted.h5");
  fs::remove(p);
  {
    H5Writer w(p);
    const double x = 1.0;
    w.matrix("/x", &x, 1, 1, {});
  }
  EXPECT_FALSE(fs::exists(p));
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("conisim_h5_aborted.h5.tmp"), std::string::npos);
}

// A full disk (libhdf5 1.10 crashed while closing a file written to one): the writer builds the
// file in memory, so the error is a WriteError with the system's reason, the earlier file stays
// and nothing else is left on the disk.
TEST(H5, AFullDiskIsAWriteErrorNotACrashAndKeepsTheEarlierFile) {
  const test::SmallDisk disk(256 * 1024, "h5");
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not();
  const fs::path p = disk.dir() / "run.h5";
  {
    H5Writer w(p);
    w.text("/note", "the earlier file");
    w.commit();
  }
  disk.fill();
  std::vector<double> big(100000, 1.5);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i) * 0.37;  // little to compress
  try {
    H5Writer w(p);
    w.matrix("/big", big.data(), big.size(), 1, {});
    w.commit();
    FAIL() << "no error on a full disk";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  EXPECT_EQ(H5Reader(p).text("/note"), "the earlier file");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(disk.dir())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"fill", "run.h5"}));
}

TEST(H5, ReaderRejectsNonHdf5FilesClearly) {
  const fs::path p = temp("not.h5");
  { std::ofstream(p) << "hello"; }
  try {
    H5Reader r(p);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable HDF5 file"), std::string::npos);
  }
  fs::remove(p);
}

}  // namespace
}  // namespace conisim::io
