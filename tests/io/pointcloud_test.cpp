#include "conisim/io/pointcloud.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "conisim/core/fields.hpp"

namespace conisim::io {
namespace {
namespace fs = std::filesystem;

fs::path temp(const std::string& n) { return fs::temp_directory_path() / ("conisim_pc_" + n); }

std::string error_of(const fs::path& f) {
  try {
    read_pcd(f);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PointCloud, PcdAsciiAndBinaryRoundTripAndMatchCsv) {
  const std::vector<Eigen::Vector3f> pts = {{1.5f, -2.25f, 0.125f}, {3.0f, 4.0f, 5.0f}, {-1e-3f, 7.0f, 1e3f}};
  write_pcd(temp("a.pcd"), pts, false);
  write_pcd(temp("b.pcd"), pts, true);
  EXPECT_EQ(read_pcd(temp("a.pcd")), pts);
  EXPECT_EQ(read_pcd(temp("b.pcd")), pts);
  {
    std::ofstream f(temp("c.csv"));
    f << "x,y,z\n";
    for (const auto& p : pts) f << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  EXPECT_EQ(read_xyz_csv(temp("c.csv")), pts);
}

TEST(PointCloud, ReadsPclStyleFilesWithExtraFields) {
  // x y z intensity, as pcl_viewer and Livox drivers write them, binary with a double intensity.
  const fs::path f = temp("pcl.pcd");
  {
    std::ofstream o(f, std::ios::binary);
    o << "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
    for (int i = 0; i < 2; ++i) {
      const float xyz[3] = {1.0f + i, 2.0f, 3.0f};
      const double intensity = 50.0;
      o.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
      o.write(reinterpret_cast<const char*>(&intensity), sizeof intensity);
    }
  }
  const auto pts = read_pcd(f);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1], Eigen::Vector3f(2.0f, 2.0f, 3.0f));
}

TEST(PointCloud, MalformedFilesNameFileAndLineOrByte) {
  const fs::path f = temp("bad.pcd");
  std::ofstream(f)
      << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_NE(error_of(f).find("must include x, y and z"), std::string::npos) << error_of(f);
  std::ofstream(f) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 "
                      "3\n4 five 6\n";
  EXPECT_NE(error_of(f).find(f.string() + ":10:"), std::string::npos) << error_of(f);
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  std::ofstream(f) << header << "0123456789ab";
  // The second point would start 12 bytes into the data: the offset is counted from the file start.
  EXPECT_NE(error_of(f).find(":byte " + std::to_string(header.size() + 12) + ":"), std::string::npos) << error_of(f);
  std::ofstream(f) << "hello world\n";
  EXPECT_NE(error_of(f).find(f.string() + ":1:"), std::string::npos) << error_of(f);
  std::ofstream(f) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n";
  EXPECT_NE(error_of(f).find("binary_compressed"), std::string::npos);
  EXPECT_NE(error_of(temp("missing.pcd")).find("missing.pcd: no such file"), std::string::npos);
  // A hostile header: a trillion points promised, a zero COUNT, an overflowing WIDTH x HEIGHT.
  std::ofstream(f)
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary\n"
      << "0123456789ab";
  EXPECT_NE(error_of(f).find("binary data ends after 1 of 1000000000000 points"), std::string::npos) << error_of(f);
  std::ofstream(f) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(error_of(f).find("COUNT entries"), std::string::npos) << error_of(f);
  std::ofstream(f)
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4000000000\nHEIGHT 4000000000\nDATA ascii\n1 2 3\n";
  EXPECT_NE(error_of(f).find("WIDTH x HEIGHT"), std::string::npos) << error_of(f);
  std::ofstream(temp("bad.csv")) << "1,2,3\n4,5\n";
  EXPECT_THROW(read_xyz_csv(temp("bad.csv")), InputError);
  // A finite number too big for a float point (found by tests/fuzz): an error at its line, not Inf.
  std::ofstream(temp("huge.csv")) << "1,2,3\n2,1e39,1\n";
  try {
    read_xyz_csv(temp("huge.csv"));
    ADD_FAILURE() << "read a coordinate beyond float range";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(temp("huge.csv").string() + ":2: coordinate"), std::string::npos) << e.what();
  }
  std::ofstream(f) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 1e39 3\n";
  EXPECT_NE(error_of(f).find("non-finite coordinate"), std::string::npos) << error_of(f);
}

}  // namespace
}  // namespace conisim::io
