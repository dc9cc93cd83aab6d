#include "conisim/export/run_mcap.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "conisim/export/ros2_msgs.hpp"

namespace conisim {
namespace {

using ros2::Stamp;

// A dataset of the run read whole, row-major.
struct Table {
  std::vector<double> v;
  std::size_t rows = 0, cols = 0;
  const double* row(std::size_t i) const { return v.data() + i * cols; }
  Eigen::Vector3d vec3(std::size_t i, std::size_t c0 = 0) const {
    const double* r = row(i) + c0;
    return {r[0], r[1], r[2]};
  }
  Eigen::Quaterniond quat(std::size_t i) const {  // stored w, x, y, z
    const double* r = row(i);
    return Eigen::Quaterniond(r[0], r[1], r[2], r[3]);
  }
};

Table read(const io::H5Reader& h5, const std::string& path, std::size_t rows, std::size_t cols) {
  if (!h5.exists(path)) throw InputError("the run file has no dataset " + path + " (docs/output.md)");
  Table t;
  t.v = h5.matrix(path, &t.rows, &t.cols);
  if ((rows != 0 && t.rows != rows) || (cols != 0 && t.cols != cols))
    throw InputError("dataset " + path + " is " + std::to_string(t.rows) + " x " + std::to_string(t.cols) +
                     ", expected " + std::to_string(rows) + " x " + std::to_string(cols));
  return t;
}

std::string label(const std::vector<std::string>& labels, double value) {
  const auto i = static_cast<std::int64_t>(value);
  return std::isfinite(value) && i >= 0 && static_cast<std::size_t>(i) < labels.size()
             ? labels[static_cast<std::size_t>(i)]
             : "unknown";
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

bool finite(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) { return p.allFinite() && q.coeffs().allFinite(); }

// rosbag2's QoS of a latched topic (durability transient_local, keep last 1, reliable), so that
// `ros2 bag play` offers it to late subscribers as the recording's publisher did.
constexpr const char* kLatchedQos =
    "- history: 1\n  depth: 1\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 2147483647\n    nsec: "
    "4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  "
    "liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";
constexpr const char* kStreamQos =
    "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 2147483647\n    nsec: "
    "4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  "
    "liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";

// Points on the surface of each obstacle piece, `spacing` apart (W), labelled with the obstacle.
void sample_obstacles(const Table& prim, double spacing, std::vector<float>* xyz, std::vector<std::uint32_t>* label) {
  auto add = [&](const Eigen::Vector3d& p, double obstacle) {
    xyz->push_back(static_cast<float>(p.x())), xyz->push_back(static_cast<float>(p.y()));
    xyz->push_back(static_cast<float>(p.z()));
    label->push_back(static_cast<std::uint32_t>(std::max(0.0, obstacle)));
  };
  auto steps = [&](double length) { return std::max(1, static_cast<int>(std::ceil(length / spacing))); };
  for (std::size_t i = 0; i < prim.rows; ++i) {
    const double* r = prim.row(i);
    const int type = static_cast<int>(r[0]);
    const double obstacle = r[1];
    const Eigen::Vector3d c(r[2], r[3], r[4]), e(r[5], r[6], r[7]), h(r[8], r[9], r[10]);
    const double radius = r[11], half_height = r[12], yaw = r[13];
    if (type == 0) {  // cylinder, vertical axis
      const int na = steps(2.0 * M_PI * radius), nz = steps(2.0 * half_height);
      for (int k = 0; k <= nz; ++k)
        for (int a = 0; a < na; ++a) {
          const double phi = 2.0 * M_PI * a / na;
          add(c + Eigen::Vector3d(radius * std::cos(phi), radius * std::sin(phi),
                                  -half_height + 2.0 * half_height * k / nz),
              obstacle);
        }
    } else if (type == 1) {  // box: its edges, yawed
      const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (int axis = 0; axis < 3; ++axis) {
        const int n = steps(2.0 * h[axis]);
        for (int sa = -1; sa <= 1; sa += 2)
          for (int sb = -1; sb <= 1; sb += 2)
            for (int k = 0; k <= n; ++k) {
              Eigen::Vector3d q;
              q[axis] = -h[axis] + 2.0 * h[axis] * k / n;
              q[(axis + 1) % 3] = sa * h[(axis + 1) % 3];
              q[(axis + 2) % 3] = sb * h[(axis + 2) % 3];
              add(c + R * q, obstacle);
            }
      }
    } else if (type == 2 || type == 3) {  // sphere, or a capsule: rings along its segment
      const Eigen::Vector3d a = c, b = type == 3 ? e : c;
      const double len = (b - a).norm();
      const Eigen::Vector3d axis = len > 1e-9 ? Eigen::Vector3d((b - a) / len) : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
      const int nl = steps(len + 2.0 * radius), na = steps(2.0 * M_PI * radius);
      for (int k = 0; k <= nl; ++k) {
        const double s = -radius + (len + 2.0 * radius) * k / nl;  // along the axis from a
        const double over = s < 0.0 ? -s : (s > len ? s - len : 0.0);
        const double ring = std::sqrt(std::max(0.0, radius * radius - over * over));
        for (int j = 0; j < na; ++j) {
          const double phi = 2.0 * M_PI * j / na;
          add(a + s * axis + ring * (std::cos(phi) * u + std::sin(phi) * w), obstacle);
        }
      }
    }
  }
}

}  // namespace

void RunMcapOptions::validate() const {
  mcap.validate();
  if (!(obstacle_point_spacing_m >= 0.01 && obstacle_point_spacing_m <= 10.0))
    throw InputError("obstacle_point_spacing_m: " + number(obstacle_point_spacing_m) + " is outside [0.01, 10] m");
  if (!(reference_dt_s > 0.0)) throw InputError("reference_dt_s: must be positive");
  if (!T_BS.matrix().allFinite()) throw InputError("T_BS: not finite");
}

std::string export_run_mcap(const io::H5Reader& h5, const RunMcapOptions& o, RunMcapSummary* summary) {
  o.validate();
  std::string format;
  try {
    format = h5.string_attribute("/", "format");
  } catch (const std::exception&) {
    throw InputError("not a conisim run file: no `format` attribute (a run file says conisim-run; docs/output.md)");
  }
  if (format != "conisim-run")
    throw InputError("not a conisim run file: its format is '" + format +
                     "' (a run file says conisim-run; a campaign's trial becomes one with `conisim run --replay`)");
  const Table time = read(h5, "/time", 0, 1);
  const std::size_t n = time.rows;
  if (n == 0) throw InputError("the run file has no samples");
  const Table p_WN = read(h5, "/ugv/p_WN_W", n, 3), q_WN = read(h5, "/ugv/q_WN", n, 4);
  const Table v_WN = read(h5, "/ugv/v_WN_W", n, 3), w_N = read(h5, "/ugv/omega_N", n, 3);
  const Table p_WB = read(h5, "/uav/p_WB_W", n, 3), q_WB = read(h5, "/uav/q_WB", n, 4);
  const Table v_WB = read(h5, "/uav/v_WB_W", n, 3), w_B = read(h5, "/uav/omega_B", n, 3);
  const Table p_NB = read(h5, "/relative/true/p_NB_N", n, 3), q_NB = read(h5, "/relative/true/q_NB", n, 4);
  const Table p_NB_est = read(h5, "/relative/estimate/p_NB_N", n, 3);
  const Table q_NB_est = read(h5, "/relative/estimate/q_NB", n, 4);
  const Table task = read(h5, "/reference/p_NB_N", n, 3);
  const Table plan = read(h5, "/reference/trajectory_p_NB_N", n, 0);
  const Table clearance = read(h5, "/uav/clearance_m", n, 1);
  const Table plan_status = read(h5, "/planner/status", n, 1), plan_time = read(h5, "/planner/compute_time_s", n, 1);
  const Table control_status = read(h5, "/control/status", n, 1), solver = read(h5, "/control/solver_status", n, 1);
  const Table iterations = read(h5, "/control/iterations", n, 1),
              control_time = read(h5, "/control/compute_time_s", n, 1);
  const Table prim = read(h5, "/world/primitives", 0, 14);
  const Table frames_xyz = read(h5, "/lidar/frames/points_N", 0, 3);
  const Table frames_off = read(h5, "/lidar/frames/offsets", 0, 1), frames_t = read(h5, "/lidar/frames/time", 0, 1);
  const auto plan_labels = h5.strings("/enums/plan_status"), control_labels = h5.strings("/enums/control_status");
  const auto nmpc_labels = h5.strings("/enums/nmpc_status");
  if (plan.cols % 3 != 0) throw InputError("/reference/trajectory_p_NB_N: its width is not a multiple of 3");
  if (frames_off.rows != frames_t.rows + 1) throw InputError("/lidar/frames: offsets and times disagree");

  McapWriter w(o.mcap);
  RunMcapSummary s;
  std::map<std::uint16_t, std::string> topic_of;
  std::map<std::string, std::uint16_t> schema_of;
  auto channel = [&](const std::string& topic, const std::string& type, bool latched) {
    if (!schema_of.count(type)) schema_of[type] = w.add_schema(type, "ros2msg", ros2::schema_text(type));
    const std::uint16_t id =
        w.add_channel(schema_of[type], topic, "cdr", {{"offered_qos_profiles", latched ? kLatchedQos : kStreamQos}});
    topic_of[id] = topic;
    return id;
  };
  const auto ch_tf = channel("/tf", "tf2_msgs/msg/TFMessage", false);
  const auto ch_tf_static = channel("/tf_static", "tf2_msgs/msg/TFMessage", true);
  const auto ch_obstacles = channel("/world/obstacles", "sensor_msgs/msg/PointCloud2", true);
  const auto ch_lidar = channel("/lidar/points", "sensor_msgs/msg/PointCloud2", false);
  const auto ch_task = channel("/task/reference", "nav_msgs/msg/Path", true);
  const auto ch_plan = channel("/planner/reference", "nav_msgs/msg/Path", false);
  const auto ch_uav_path = channel("/uav/path", "nav_msgs/msg/Path", true);
  const auto ch_ugv_path = channel("/ugv/path", "nav_msgs/msg/Path", true);
  const auto ch_uav_pose = channel("/uav/pose", "geometry_msgs/msg/PoseStamped", false);
  const auto ch_ugv_pose = channel("/ugv/pose", "geometry_msgs/msg/PoseStamped", false);
  const auto ch_uav_twist = channel("/uav/twist", "geometry_msgs/msg/TwistStamped", false);
  const auto ch_ugv_twist = channel("/ugv/twist", "geometry_msgs/msg/TwistStamped", false);
  const auto ch_status = channel("/status", "diagnostic_msgs/msg/DiagnosticArray", false);

  ros2::CdrWriter cdr;
  auto emit = [&](std::uint16_t ch, Stamp stamp) {
    w.add_message(ch, stamp.nanoseconds(), stamp.nanoseconds(), cdr.data());
    cdr.clear();
  };
  const Stamp t0 = Stamp::from_seconds(time.v[0]);
  std::vector<Stamp> stamps(n);
  for (std::size_t i = 0; i < n; ++i) stamps[i] = Stamp::from_seconds(time.v[i]);

  // Latched, at the first sample: the LiDAR mount, the map, the task and both flown paths.
  ros2::tf_message(cdr, t0, {{"uav", "lidar", o.T_BS.translation(), Eigen::Quaterniond(o.T_BS.rotation())}});
  emit(ch_tf_static, t0);
  {
    std::vector<float> xyz;
    std::vector<std::uint32_t> obstacle;
    sample_obstacles(prim, o.obstacle_point_spacing_m, &xyz, &obstacle);
    ros2::point_cloud(cdr, t0, "world", xyz.data(), obstacle.size(), obstacle.data(), "obstacle");
    emit(ch_obstacles, t0);
  }
  auto positions = [&](const Table& t) {
    std::vector<Eigen::Vector3d> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = t.vec3(i);
    return p;
  };
  auto orientations = [&](const Table& t) {
    std::vector<Eigen::Quaterniond> q(n);
    for (std::size_t i = 0; i < n; ++i) q[i] = t.quat(i);
    return q;
  };
  ros2::path(cdr, t0, "ugv", stamps, positions(task));
  emit(ch_task, t0);
  ros2::path(cdr, t0, "world", stamps, positions(p_WB), orientations(q_WB));
  emit(ch_uav_path, t0);
  ros2::path(cdr, t0, "world", stamps, positions(p_WN), orientations(q_WN));
  emit(ch_ugv_path, t0);

  // Per sample: transforms, poses, twists (world frame; angular rates rotated into W), status.
  std::vector<ros2::Transform> tfs;
  const std::size_t horizon = plan.cols / 3;
  std::vector<Stamp> plan_stamps(horizon);
  std::vector<Eigen::Vector3d> plan_points(horizon);
  double min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Stamp st = stamps[i];
    tfs.clear();
    if (finite(p_WN.vec3(i), q_WN.quat(i))) tfs.push_back({"world", "ugv", p_WN.vec3(i), q_WN.quat(i)});
    if (finite(p_NB.vec3(i), q_NB.quat(i))) tfs.push_back({"ugv", "uav", p_NB.vec3(i), q_NB.quat(i)});
    if (finite(p_NB_est.vec3(i), q_NB_est.quat(i)))
      tfs.push_back({"ugv", "uav_estimate", p_NB_est.vec3(i), q_NB_est.quat(i)});
    ros2::tf_message(cdr, st, tfs);
    emit(ch_tf, st);
    ros2::pose_stamped(cdr, st, "world", p_WB.vec3(i), q_WB.quat(i));
    emit(ch_uav_pose, st);
    ros2::pose_stamped(cdr, st, "world", p_WN.vec3(i), q_WN.quat(i));
    emit(ch_ugv_pose, st);
    ros2::twist_stamped(cdr, st, "world", v_WB.vec3(i), q_WB.quat(i).normalized() * w_B.vec3(i));
    emit(ch_uav_twist, st);
    ros2::twist_stamped(cdr, st, "world", v_WN.vec3(i), q_WN.quat(i).normalized() * w_N.vec3(i));
    emit(ch_ugv_twist, st);
    // The planner's reference whenever the controller received a new one.
    const bool fresh = i == 0 || !std::equal(plan.row(i), plan.row(i) + plan.cols, plan.row(i - 1));
    if (fresh && std::all_of(plan.row(i), plan.row(i) + plan.cols, [](double x) { return std::isfinite(x); })) {
      for (std::size_t k = 0; k < horizon; ++k) {
        plan_points[k] = plan.vec3(i, 3 * k);
        plan_stamps[k] = Stamp::from_seconds(time.v[i] + o.reference_dt_s * static_cast<double>(k + 1));
      }
      ros2::path(cdr, st, "ugv", plan_stamps, plan_points);
      emit(ch_plan, st);
    }
    const double c = clearance.v[i];
    if (std::isfinite(c)) min_clearance = std::min(min_clearance, c);
    ros2::DiagnosticStatus d;
    const std::string control = label(control_labels, control_status.v[i]);
    d.level = control == "ok" ? 0 : (control == "fallback" ? 1 : 2);
    d.name = "conisim";
    d.message = "planner " + label(plan_labels, plan_status.v[i]) + ", control " + control;
    d.hardware_id = "uav";
    d.values = {{"planner_status", label(plan_labels, plan_status.v[i])},
                {"planner_time_ms", number(1e3 * plan_time.v[i])},
                {"control_status", control},
                {"nmpc_status", label(nmpc_labels, solver.v[i])},
                {"nmpc_iterations", number(iterations.v[i])},
                {"nmpc_time_ms", number(1e3 * control_time.v[i])},
                {"clearance_m", number(c)},
                {"min_clearance_m", number(min_clearance)}};
    std::vector<ros2::DiagnosticStatus> all{d};
    if (i + 1 == n) {  // the trial's outcome, with the last sample
      ros2::DiagnosticStatus out;
      const std::string outcome = h5.string_attribute("/", "outcome");
      out.level = outcome == "success" || outcome == "completed" ? 0 : 2;
      out.name = "trial";
      out.message = outcome + ": " + h5.string_attribute("/", "outcome_message");
      out.hardware_id = "conisim";
      out.values = {{"outcome", outcome}, {"outcome_time_s", number(h5.number_attribute("/", "outcome_time_s"))}};
      all.push_back(out);
    }
    ros2::diagnostic_array(cdr, st, all);
    emit(ch_status, st);
  }
  // Every stored LiDAR frame, in N, stamped with the frame's end (when the stack received it).
  std::vector<float> pts;
  for (std::size_t f = 0; f < frames_t.rows; ++f) {
    const auto a = static_cast<std::size_t>(frames_off.v[f]), b = static_cast<std::size_t>(frames_off.v[f + 1]);
    if (b < a || b > frames_xyz.rows)
      throw InputError("/lidar/frames/offsets: frame " + std::to_string(f) + " is out of range");
    pts.assign(frames_xyz.v.begin() + static_cast<std::ptrdiff_t>(3 * a),
               frames_xyz.v.begin() + static_cast<std::ptrdiff_t>(3 * b));
    const Stamp st = Stamp::from_seconds(frames_t.v[f]);
    ros2::point_cloud(cdr, st, "ugv", pts.data(), b - a);
    emit(ch_lidar, st);
  }
  s.lidar_frames_exported = static_cast<std::int64_t>(frames_t.rows);
  s.lidar_frames_received = static_cast<std::int64_t>(h5.number_attribute("/", "lidar_frames"));
  if (s.lidar_frames_exported < s.lidar_frames_received) {
    s.status = RunMcapStatus::partial_lidar;
    s.message =
        "the run stored " + std::to_string(s.lidar_frames_exported) + " of the " +
        std::to_string(s.lidar_frames_received) +
        " LiDAR frames the UAV stack received (sim.record_lidar_every); `conisim run --mcap` stores every frame";
  }
  std::string bytes = w.finish();
  s.statistics = w.statistics();
  for (const auto& [id, count] : s.statistics.channel_message_counts) s.messages_per_topic[topic_of[id]] = count;
  s.bytes = bytes.size();
  if (summary) *summary = std::move(s);
  return bytes;
}

}  // namespace conisim
