#pragma once
// ROS 2 messages as rosbag2 stores them: CDR (OMG XCDR1, little-endian, the 4-byte encapsulation
// header 00 01 00 00; each primitive aligned to its size, counted from after that header; strings
// as uint32 length with the terminating NUL, then the bytes; sequences as a uint32 count), and their
// `ros2msg` schemas (the type's .msg text, then every type it uses, each after a line of 80 '=' and
// "MSG: pkg/Type"). Only the types conisim exports; field lists as in ROS 2 Humble's interfaces.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace conisim::ros2 {

class CdrWriter {
 public:
  CdrWriter() { clear(); }
  void clear() { buf_.assign("\x00\x01\x00\x00", 4); }
  template <class T> void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    const auto* p = reinterpret_cast<const char*>(&v);  // x86-64 and aarch64 are little-endian
    buf_.append(p, sizeof(T));
  }
  void boolean(bool v) { put(static_cast<std::uint8_t>(v ? 1 : 0)); }
  void string(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    buf_.append(s);
    buf_.push_back('\0');
  }
  void sequence_size(std::size_t n) { put(static_cast<std::uint32_t>(n)); }
  void bytes(const void* data, std::size_t n) { buf_.append(static_cast<const char*>(data), n); }
  std::string_view data() const { return buf_; }

 private:
  void align(std::size_t n) {
    while ((buf_.size() - 4) % n != 0) buf_.push_back('\0');
  }
  std::string buf_;
};

/// Simulation time (s) as builtin_interfaces/Time (sec, nanosec), rounded to the nanosecond.
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  static Stamp from_seconds(double t_s);
  std::uint64_t nanoseconds() const {
    return static_cast<std::uint64_t>(sec) * 1000000000ull + static_cast<std::uint64_t>(nanosec);
  }
};

void header(CdrWriter& w, Stamp stamp, std::string_view frame_id);
void vector3(CdrWriter& w, const Eigen::Vector3d& v);
void quaternion(CdrWriter& w, const Eigen::Quaterniond& q);  // x, y, z, w
void pose(CdrWriter& w, const Eigen::Vector3d& p, const Eigen::Quaterniond& q);

struct Transform {
  std::string parent, child;
  Eigen::Vector3d p_PC_P = Eigen::Vector3d::Zero();  // child origin in the parent frame (m)
  Eigen::Quaterniond q_PC = Eigen::Quaterniond::Identity();
};
/// tf2_msgs/msg/TFMessage.
void tf_message(CdrWriter& w, Stamp stamp, const std::vector<Transform>& transforms);
/// sensor_msgs/msg/PointCloud2, unorganised (height 1), fields x, y, z as float32 and, when
/// `labels` is given, a uint32 field named `label_name`.
void point_cloud(CdrWriter& w, Stamp stamp, std::string_view frame_id, const float* xyz, std::size_t n,
                 const std::uint32_t* labels = nullptr, std::string_view label_name = "");
/// geometry_msgs/msg/PoseStamped.
void pose_stamped(CdrWriter& w, Stamp stamp, std::string_view frame_id, const Eigen::Vector3d& p,
                  const Eigen::Quaterniond& q);
/// geometry_msgs/msg/TwistStamped.
void twist_stamped(CdrWriter& w, Stamp stamp, std::string_view frame_id, const Eigen::Vector3d& linear,
                   const Eigen::Vector3d& angular);
/// nav_msgs/msg/Path: every pose stamped `stamps[i]` in `frame_id` (identity orientation when
/// `orientations` is empty).
void path(CdrWriter& w, Stamp stamp, std::string_view frame_id, const std::vector<Stamp>& stamps,
          const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Quaterniond>& orientations = {});

struct DiagnosticStatus {
  std::uint8_t level = 0;  // OK 0, WARN 1, ERROR 2, STALE 3
  std::string name, message, hardware_id;
  std::vector<std::pair<std::string, std::string>> values;
};
/// diagnostic_msgs/msg/DiagnosticArray.
void diagnostic_array(CdrWriter& w, Stamp stamp, const std::vector<DiagnosticStatus>& status);

/// The ros2msg schema text of one of the types above ("tf2_msgs/msg/TFMessage", ...), with every
/// type it depends on; throws std::invalid_argument for another name.
std::string schema_text(std::string_view type_name);
/// The type names schema_text knows.
std::vector<std::string> schema_types();

}  // namespace conisim::ros2
