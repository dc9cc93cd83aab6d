#include "conisim/export/ros2_msgs.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

namespace conisim::ros2 {

Stamp Stamp::from_seconds(double t_s) {
  const auto ns = static_cast<std::int64_t>(std::llround(std::max(0.0, t_s) * 1e9));
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

void header(CdrWriter& w, Stamp stamp, std::string_view frame_id) {
  w.put(stamp.sec);
  w.put(stamp.nanosec);
  w.string(frame_id);
}

void vector3(CdrWriter& w, const Eigen::Vector3d& v) { w.put(v.x()), w.put(v.y()), w.put(v.z()); }

void quaternion(CdrWriter& w, const Eigen::Quaterniond& q) { w.put(q.x()), w.put(q.y()), w.put(q.z()), w.put(q.w()); }

void pose(CdrWriter& w, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  vector3(w, p);
  quaternion(w, q);
}

void tf_message(CdrWriter& w, Stamp stamp, const std::vector<Transform>& transforms) {
  w.sequence_size(transforms.size());
  for (const Transform& t : transforms) {
    header(w, stamp, t.parent);
    w.string(t.child);
    vector3(w, t.p_PC_P);
    quaternion(w, t.q_PC);
  }
}

void point_cloud(CdrWriter& w, Stamp stamp, std::string_view frame_id, const float* xyz, std::size_t n,
                 const std::uint32_t* labels, std::string_view label_name) {
  header(w, stamp, frame_id);
  const std::uint32_t point_step = labels ? 16 : 12;
  w.put(std::uint32_t{1});               // height: unorganised
  w.put(static_cast<std::uint32_t>(n));  // width
  w.sequence_size(labels ? 4 : 3);       // fields
  auto field = [&](std::string_view name, std::uint32_t offset, std::uint8_t datatype) {
    w.string(name);
    w.put(offset);
    w.put(datatype);
    w.put(std::uint32_t{1});  // count
  };
  field("x", 0, 7), field("y", 4, 7), field("z", 8, 7);  // FLOAT32 = 7
  if (labels) field(label_name, 12, 6);                  // UINT32 = 6
  w.boolean(false);                                      // is_bigendian
  w.put(point_step);
  w.put(static_cast<std::uint32_t>(point_step * n));  // row_step
  w.sequence_size(point_step * n);                    // data: uint8[]
  if (!labels) {
    w.bytes(xyz, sizeof(float) * 3 * n);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      w.bytes(xyz + 3 * i, sizeof(float) * 3);
      w.bytes(labels + i, sizeof(std::uint32_t));
    }
  }
  w.boolean(true);  // is_dense: no invalid points
}

void pose_stamped(CdrWriter& w, Stamp stamp, std::string_view frame_id, const Eigen::Vector3d& p,
                  const Eigen::Quaterniond& q) {
  header(w, stamp, frame_id);
  pose(w, p, q);
}

void twist_stamped(CdrWriter& w, Stamp stamp, std::string_view frame_id, const Eigen::Vector3d& linear,
                   const Eigen::Vector3d& angular) {
  header(w, stamp, frame_id);
  vector3(w, linear);
  vector3(w, angular);
}

void path(CdrWriter& w, Stamp stamp, std::string_view frame_id, const std::vector<Stamp>& stamps,
          const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Quaterniond>& orientations) {
  if (stamps.size() != positions.size() || (!orientations.empty() && orientations.size() != positions.size()))
    throw std::invalid_argument("ros2::path: stamps, positions and orientations differ in length");
  header(w, stamp, frame_id);
  w.sequence_size(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    header(w, stamps[i], frame_id);
    pose(w, positions[i], orientations.empty() ? Eigen::Quaterniond::Identity() : orientations[i]);
  }
}

void diagnostic_array(CdrWriter& w, Stamp stamp, const std::vector<DiagnosticStatus>& status) {
  header(w, stamp, "");
  w.sequence_size(status.size());
  for (const DiagnosticStatus& s : status) {
    w.put(s.level);
    w.string(s.name);
    w.string(s.message);
    w.string(s.hardware_id);
    w.sequence_size(s.values.size());
    for (const auto& [k, v] : s.values) w.string(k), w.string(v);
  }
}

namespace {
struct Definition {
  const char* text;
  std::vector<const char*> uses;  // the types its fields name, in order of first use
};

// The .msg texts (ROS 2 Humble's common_interfaces and rcl_interfaces, constants included).
const std::map<std::string_view, Definition>& definitions() {
  static const std::map<std::string_view, Definition> d = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"tf2_msgs/TFMessage", {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n", {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n", {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistStamped",
       {"std_msgs/Header header\ngeometry_msgs/Twist twist\n", {"std_msgs/Header", "geometry_msgs/Twist"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
      {"sensor_msgs/PointField",
       {"uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\n"
        "uint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n",
        {}}},
      {"sensor_msgs/PointCloud2",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
        "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        {"std_msgs/Header", "sensor_msgs/PointField"}}},
      {"diagnostic_msgs/KeyValue", {"string key\nstring value\n", {}}},
      {"diagnostic_msgs/DiagnosticStatus",
       {"byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\n"
        "string hardware_id\ndiagnostic_msgs/KeyValue[] values\n",
        {"diagnostic_msgs/KeyValue"}}},
      {"diagnostic_msgs/DiagnosticArray",
       {"std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n",
        {"std_msgs/Header", "diagnostic_msgs/DiagnosticStatus"}}},
  };
  return d;
}

// "tf2_msgs/msg/TFMessage" -> "tf2_msgs/TFMessage".
std::string short_name(std::string_view type_name) {
  const auto slash = type_name.find("/msg/");
  return slash == std::string_view::npos
             ? std::string(type_name)
             : std::string(type_name.substr(0, slash)) + "/" + std::string(type_name.substr(slash + 5));
}
}  // namespace

std::string schema_text(std::string_view type_name) {
  const auto& d = definitions();
  const std::string top = short_name(type_name);
  const auto it = d.find(top);
  if (it == d.end()) throw std::invalid_argument("no ros2msg schema for " + std::string(type_name));
  std::string out = it->second.text;
  std::vector<std::string> done{top};
  std::vector<std::string> stack;
  for (auto u = it->second.uses.rbegin(); u != it->second.uses.rend(); ++u) stack.emplace_back(*u);
  // Depth-first, each dependency once, in the order the fields first name it.
  while (!stack.empty()) {
    const std::string name = stack.back();
    stack.pop_back();
    if (std::find(done.begin(), done.end(), name) != done.end()) continue;
    done.push_back(name);
    const Definition& def = d.at(name);
    out += std::string(80, '=') + "\nMSG: " + name + "\n" + def.text;
    for (auto u = def.uses.rbegin(); u != def.uses.rend(); ++u) stack.emplace_back(*u);
  }
  return out;
}

std::vector<std::string> schema_types() {
  std::vector<std::string> names;
  for (const auto& [name, def] : definitions()) {
    const auto slash = name.find('/');
    names.push_back(std::string(name.substr(0, slash)) + "/msg/" + std::string(name.substr(slash + 1)));
  }
  return names;
}

}  // namespace conisim::ros2
