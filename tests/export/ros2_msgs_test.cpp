// ROS 2 CDR bytes against hand-laid-out expectations, and the ros2msg schema texts.
#include "conisim/export/ros2_msgs.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace conisim::ros2 {
namespace {

std::string le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string le64(double v) { return std::string(reinterpret_cast<const char*>(&v), 8); }

TEST(Ros2Msgs, CdrAlignsEachPrimitiveToItsSizeCountedAfterTheEncapsulationHeader) {
  // geometry_msgs/PoseStamped: stamp (int32, uint32), frame_id "ab" (length 3 with NUL), then
  // seven float64 aligned to 8 from the payload start: 4 + 4 + 4 + 3 = 15 -> 1 byte of padding.
  CdrWriter w;
  pose_stamped(w, {1, 2}, "ab", Eigen::Vector3d(1.5, -2.0, 3.0), Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5));
  std::string want("\x00\x01\x00\x00", 4);
  want += le32(1) + le32(2) + le32(3) + std::string("ab\0", 3) + std::string(1, '\0');
  for (double v : {1.5, -2.0, 3.0, 0.5, -0.5, 0.5, 0.5}) want += le64(v);  // x, y, z; qx, qy, qz, qw
  EXPECT_EQ(std::string(w.data()), want);
}

TEST(Ros2Msgs, APointCloudCarriesItsPointsPackedWithTheirFields) {
  const float xyz[6] = {1.0f, 2.0f, 3.0f, -4.0f, 5.5f, 0.25f};
  CdrWriter w;
  point_cloud(w, {0, 0}, "ugv", xyz, 2);
  const std::string_view d = w.data();
  // The data block is the 24 bytes of the points, after its uint32 length, then is_dense = 1.
  ASSERT_GE(d.size(), 24u + 1u);
  EXPECT_EQ(std::memcmp(d.data() + d.size() - 1 - 24, xyz, 24), 0);
  EXPECT_EQ(d.back(), '\x01');
  EXPECT_EQ(std::string(d.substr(d.size() - 1 - 24 - 4, 4)), le32(24));
  const std::uint32_t labels[2] = {7, 9};
  CdrWriter l;
  point_cloud(l, {0, 0}, "world", xyz, 2, labels, "obstacle");
  const std::string_view dl = l.data();
  EXPECT_EQ(std::string(dl.substr(dl.size() - 1 - 32 - 4, 4)), le32(32));  // point_step 16
  EXPECT_EQ(std::memcmp(dl.data() + dl.size() - 1 - 32 + 12, &labels[0], 4), 0);
  EXPECT_NE(std::string(dl).find("obstacle"), std::string::npos);
}

TEST(Ros2Msgs, StampsAreSimulationTimeToTheNanosecond) {
  EXPECT_EQ(Stamp::from_seconds(25.721).sec, 25);
  EXPECT_EQ(Stamp::from_seconds(25.721).nanosec, 721000000u);
  EXPECT_EQ(Stamp::from_seconds(0.0).nanoseconds(), 0u);
  EXPECT_EQ(Stamp::from_seconds(1e-9).nanoseconds(), 1u);
  EXPECT_EQ(Stamp::from_seconds(-1.0).nanoseconds(), 0u);  // before the start: clamped
}

TEST(Ros2Msgs, EverySchemaListsEachTypeItUsesOnceAfterItself) {
  const std::string tf = schema_text("tf2_msgs/msg/TFMessage");
  EXPECT_EQ(tf.rfind("geometry_msgs/TransformStamped[] transforms\n", 0), 0u);
  for (const char* dep : {"geometry_msgs/TransformStamped", "std_msgs/Header", "builtin_interfaces/Time",
                          "geometry_msgs/Transform", "geometry_msgs/Vector3", "geometry_msgs/Quaternion"}) {
    const std::string marker = std::string(80, '=') + "\nMSG: " + dep + "\n";
    const auto at = tf.find(marker);
    EXPECT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(tf.find(marker, at + 1), std::string::npos) << dep << " twice";
  }
  for (const std::string& type : schema_types()) {
    const std::string text = schema_text(type);
    // Every complex field type a definition names has its own section.
    std::size_t pos = 0;
    while ((pos = text.find('/', pos)) != std::string::npos) {
      const auto line_start = text.rfind('\n', pos) + 1;
      const std::string line = text.substr(line_start, text.find('\n', pos) - line_start);
      pos = text.find('\n', pos);
      if (line.rfind("MSG: ", 0) == 0) continue;
      std::string field_type = line.substr(0, line.find(' '));
      if (field_type.size() > 2 && field_type.substr(field_type.size() - 2) == "[]")
        field_type.resize(field_type.size() - 2);
      EXPECT_NE(text.find("MSG: " + field_type + "\n"), std::string::npos) << type << " lacks " << field_type;
    }
  }
  EXPECT_THROW(schema_text("visualization_msgs/msg/Marker"), std::invalid_argument);
}

}  // namespace
}  // namespace conisim::ros2
