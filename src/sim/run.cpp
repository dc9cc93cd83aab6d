#include "conisim/sim/run.hpp"

#include <chrono>

#include "conisim/io/build_info.hpp"
#include "conisim/io/h5.hpp"

namespace conisim {
namespace {

// Channel order is the order of the pushes in RunRecorder::sample.
const RecordedChannel kLayout[] = {
    {"/time", 1, "s", "", "simulated time of the sample", "t", {}},
    {"/uav/p_WB_W", 3, "m", "W", "UAV position in the world", "x,y,z", {}},
    {"/uav/v_WB_W", 3, "m/s", "W", "UAV velocity in the world", "x,y,z", {}},
    {"/uav/q_WB", 4, "-", "W<-B", "UAV attitude, Hamilton unit quaternion", "w,x,y,z", {}},
    {"/uav/omega_B", 3, "rad/s", "B", "UAV body rate", "x,y,z", {}},
    {"/uav/rotor_speed", 4, "rad/s", "", "rotor speeds (rotor i at azimuth 45+90i deg)", "w0,w1,w2,w3", {}},
    {"/ugv/p_WN_W", 3, "m", "W", "UGV frame origin (deck top centre) in the world", "x,y,z", {}},
    {"/ugv/v_WN_W", 3, "m/s", "W", "UGV velocity in the world", "x,y,z", {}},
    {"/ugv/q_WN", 4, "-", "W<-N", "UGV attitude (yaw only)", "w,x,y,z", {}},
    {"/ugv/omega_N", 3, "rad/s", "N", "UGV body rate", "x,y,z", {}},
    {"/ugv/command", 2, "m/s,rad/s", "N", "UGV driver command (forward speed, yaw rate)", "v,omega", {}},
    {"/relative/true/p_NB_N", 3, "m", "N", "true position of B relative to N (Eq. 1 state)", "x,y,z", {}},
    {"/relative/true/v_NB_N", 3, "m/s", "N", "true velocity of B relative to N, seen in N", "x,y,z", {}},
    {"/relative/true/q_NB", 4, "-", "N<-B", "true attitude of B relative to N", "w,x,y,z", {}},
    {"/relative/estimate/p_NB_N", 3, "m", "N", "relative position the UAV stack received", "x,y,z", {}},
    {"/relative/estimate/v_NB_N", 3, "m/s", "N", "relative velocity the UAV stack received", "x,y,z", {}},
    {"/relative/estimate/q_NB", 4, "-", "N<-B", "relative attitude the UAV stack received", "w,x,y,z", {}},
    {"/noninertial/true/a_imu_N",
     3,
     "m/s^2",
     "N",
     "true specific force of N's origin, +g along z at rest",
     "x,y,z",
     {}},
    {"/noninertial/true/omega_N", 3, "rad/s", "N", "true UGV body rate", "x,y,z", {}},
    {"/noninertial/true/beta_N", 3, "rad/s^2", "N", "true UGV angular acceleration", "x,y,z", {}},
    {"/noninertial/measured/a_imu_N", 3, "m/s^2", "N", "IMU specific force the UAV stack received", "x,y,z", {}},
    {"/noninertial/measured/omega_N", 3, "rad/s", "N", "IMU body rate the UAV stack received", "x,y,z", {}},
    {"/noninertial/measured/beta_N",
     3,
     "rad/s^2",
     "N",
     "angular acceleration estimate (zero or differenced)",
     "x,y,z",
     {}},
    {"/ugv/odometry",
     4,
     "m/s,m/s,rad/s,-",
     "N",
     "UGV wheel odometry the UAV stack received: N's forward and lateral speed, yaw rate; valid 0 (and zeros) "
     "before the first sample arrives",
     "v_x,v_y,omega_z,valid",
     {}},
    {"/input/commanded",
     4,
     "m/s^2,rad/s",
     "B",
     "command u = [T, Omega_B] sent to the body-rate loop",
     "T,wx,wy,wz",
     {}},
    {"/input/achieved", 4, "m/s^2,rad/s", "B", "achieved collective thrust / mass and body rate", "T,wx,wy,wz", {}},
    {"/uav/clearance_m",
     1,
     "m",
     "",
     "signed distance from the UAV collision sphere to the nearest obstacle (FCL)",
     "d",
     {}},
    {"/uav/nearest_obstacle",
     1,
     "-",
     "",
     "index of that obstacle in /world/primitives' obstacle column (-1 none)",
     "id",
     {}},
    {"/lidar/points_N", 1, "-", "", "points in the latest frame the UAV stack received (after filters)", "n", {}},
    {"/uav/ugv_clearance_m", 1, "m", "", "signed distance from the UAV collision sphere to the UGV body box", "d", {}},
    {"/ugv/in_collision",
     1,
     "-",
     "",
     "1 when the UGV body box intersects an obstacle (checked at the UGV driver rate)",
     "flag",
     {}},
    {"/reference/p_NB_N", 3, "m", "N", "the task's goal position now (what the reference tracks)", "x,y,z", {}},
    {"/reference/first_p_NB_N",
     3,
     "m",
     "N",
     "first point of the reference the controller received (one dt ahead)",
     "x,y,z",
     {}},
    {"/control/status",
     1,
     "-",
     "",
     "ControlStatus of the latest control tick (enum table /enums/control_status)",
     "status",
     {}},
    {"/control/solver_status", 1, "-", "", "the controller's solver status (mpc: /enums/nmpc_status)", "status", {}},
    {"/control/iterations", 1, "-", "", "solver iterations at the latest control tick", "n", {}},
    {"/control/compute_time_s", 1, "s", "", "wall time of the latest controller call", "t", {}},
    {"/planner/status",
     1,
     "-",
     "",
     "PlanStatus of the latest planner call (/enums/plan_status); 0 when planner.type is none",
     "status",
     {}},
    {"/planner/compute_time_s",
     1,
     "s",
     "",
     "wall time of the latest planner call (0 when planner.type is none)",
     "t",
     {}},
};

constexpr std::size_t kPrimitiveColumns = 14;
std::vector<double> primitive_table(const World& world) {
  std::vector<double> t;
  for (const Primitive& s : world.primitives()) {
    const double row[kPrimitiveColumns] = {static_cast<double>(s.type),
                                           static_cast<double>(s.obstacle),
                                           s.centre.x(),
                                           s.centre.y(),
                                           s.centre.z(),
                                           s.end.x(),
                                           s.end.y(),
                                           s.end.z(),
                                           s.half_extents.x(),
                                           s.half_extents.y(),
                                           s.half_extents.z(),
                                           s.radius,
                                           s.half_height,
                                           s.yaw};
    t.insert(t.end(), row, row + kPrimitiveColumns);
  }
  return t;
}

template <class V> void push(RecordedChannel& c, const V& v) {
  for (int i = 0; i < c.width; ++i) c.data.push_back(v[i]);
}
void push_quat(RecordedChannel& c, const Eigen::Quaterniond& q) {
  c.data.push_back(q.w());
  c.data.push_back(q.x());
  c.data.push_back(q.y());
  c.data.push_back(q.z());
}

}  // namespace

RunRecorder::RunRecorder(std::int64_t samples, int horizon) : channels_(std::begin(kLayout), std::end(kLayout)) {
  // The whole reference the controller received, its points' positions side by side.
  std::string cols;
  for (int k = 1; k <= horizon; ++k)
    cols += (k > 1 ? "," : "") + ("x" + std::to_string(k)) + ",y" + std::to_string(k) + ",z" + std::to_string(k);
  channels_.push_back(
      {"/reference/trajectory_p_NB_N",
       3 * horizon,
       "m",
       "N",
       "positions of the reference trajectory (planner's, or the task's with planner none) the controller "
       "received at the latest control tick, points 1..H at dt apart",
       cols,
       {}});
  for (auto& c : channels_) c.data.reserve(static_cast<std::size_t>(samples * c.width));
}

void RunRecorder::sample(const Simulation& sim) {
  const Plant& plant = sim.plant();
  const UavStack& stack = sim.stack();
  const QuadrotorState& uav = plant.uav();
  const FrameKinematics k = plant.ugv_kinematics();
  const RelativeState rel = relative_state(uav, k);
  const Observation& obs = stack.observation();
  const Eigen::Matrix<double, 9, 1> n_true = true_noninertial(k, sim.scenario().sim.gravity_mps2);
  const ControlInput& u = plant.command();
  auto c = channels_.begin();
  const double t = sim.time();
  (c++)->data.push_back(t);
  push(*c++, uav.p_WB_W);
  push(*c++, uav.v_WB_W);
  push_quat(*c++, uav.q_WB);
  push(*c++, uav.omega_B);
  push(*c++, uav.rotor_speed);
  push(*c++, k.p_WN_W);
  push(*c++, k.v_WN_W);
  push_quat(*c++, k.q_WN);
  push(*c++, k.omega_N);
  push(*c++, Eigen::Vector2d(plant.ugv_command().v_mps, plant.ugv_command().omega_radps));
  push(*c++, rel.p_NB_N);
  push(*c++, rel.v_NB_N);
  push_quat(*c++, rel.q_NB);
  push(*c++, obs.x_hat.p_NB_N);
  push(*c++, obs.x_hat.v_NB_N);
  push_quat(*c++, obs.x_hat.q_NB);
  push(*c++, n_true.segment<3>(0));
  push(*c++, n_true.segment<3>(3));
  push(*c++, n_true.segment<3>(6));
  push(*c++, obs.n_hat.segment<3>(0));
  push(*c++, obs.n_hat.segment<3>(3));
  push(*c++, obs.n_hat.segment<3>(6));
  push(*c++, Eigen::Vector4d(obs.odom.v_x_mps, obs.odom.v_y_mps, obs.odom.omega_z_radps, obs.odom.valid ? 1.0 : 0.0));
  push(*c++, Eigen::Vector4d(u.thrust_mps2, u.omega_B.x(), u.omega_B.y(), u.omega_B.z()));
  push(*c++, plant.achieved_input());
  (c++)->data.push_back(plant.clearance().distance_m);
  (c++)->data.push_back(plant.clearance().obstacle);
  (c++)->data.push_back(static_cast<double>(obs.points_N.size()));
  (c++)->data.push_back(plant.ugv_clearance());
  (c++)->data.push_back(plant.ugv_in_collision() ? 1.0 : 0.0);
  push(*c++, task_sample(sim.scenario().task, t).p_N);
  push(*c++, stack.reference().points.empty() ? Eigen::Vector3d::Constant(std::nan(""))
                                              : stack.reference().points.front().p_NB_N);
  const ControlReport& rep = stack.controller().report();
  (c++)->data.push_back(static_cast<double>(rep.status));
  (c++)->data.push_back(static_cast<double>(rep.solver_status));
  (c++)->data.push_back(static_cast<double>(rep.iterations));
  (c++)->data.push_back(rep.compute_time_s);
  (c++)->data.push_back(static_cast<double>(stack.plan_summary().status));
  (c++)->data.push_back(stack.last_tick().plan_time_s);
  RecordedChannel& traj = *c++;
  const auto& pts = stack.reference().points;
  for (int k = 0; k < traj.width / 3; ++k) {
    const Eigen::Vector3d p = k < static_cast<int>(pts.size()) ? pts[static_cast<std::size_t>(k)].p_NB_N
                                                               : Eigen::Vector3d::Constant(std::nan(""));
    traj.data.insert(traj.data.end(), {p.x(), p.y(), p.z()});
  }
  ++rows_;
}

void RunRecorder::sample_frame(const Simulation& sim, int every) {
  const Observation& obs = sim.stack().observation();
  if (every <= 0 || obs.frame_seq == last_frame_) return;
  last_frame_ = obs.frame_seq;
  if (obs.frame_seq % every != 0) return;
  for (const auto& p : obs.points_N) frame_points.insert(frame_points.end(), {p.x(), p.y(), p.z()});
  frame_offsets.push_back(static_cast<double>(frame_points.size() / 3));
  frame_times.push_back(obs.points_time_s);
  frame_p_NB_N.insert(frame_p_NB_N.end(), {obs.x_hat.p_NB_N.x(), obs.x_hat.p_NB_N.y(), obs.x_hat.p_NB_N.z()});
}

TrialRun::TrialRun(const Scenario& scenario, std::string resolved_yaml)
    : construct_start_(std::chrono::steady_clock::now()),
      scenario_(scenario),
      resolved_yaml_(std::move(resolved_yaml)),
      start_utc_(utc_now_iso8601()),
      sim_(scenario_),
      recorder_(sim_.plan().total / sim_.plan().record + 2, scenario_.uav_controller.mpc.horizon) {
  // The wall time counts building the trial (world, planner, solver) as run_scenario always did.
  wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - construct_start_).count();
}

void TrialRun::advance() {
  sim_.run_events();
  if (sim_.tick() % sim_.plan().record == 0) recorder_.sample(sim_);
  if (sim_.tick() % sim_.plan().control == 0) recorder_.sample_frame(sim_, scenario_.sim.record_lidar_every);
  sim_.step_physics();
  if (sim_.ended() && sim_.tick() % sim_.plan().record == 0) recorder_.sample(sim_);  // the final state
}

bool TrialRun::step() {
  if (sim_.ended()) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  advance();
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return !sim_.ended();
}

void TrialRun::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  while (!sim_.ended()) advance();
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

RunSummary TrialRun::summary() const {
  const Simulation& sim = sim_;
  RunSummary s;
  s.outcome = sim.outcome();
  s.message = sim.outcome_message();
  s.outcome_time_s = sim.outcome_time();
  s.sim_time_s = sim.time();
  s.wall_time_s = wall_s_;
  s.real_time_factor = wall_s_ > 0.0 ? s.sim_time_s / wall_s_ : 0.0;
  s.physics_ticks = sim.tick();
  s.samples = recorder_.rows();
  s.metrics = sim.metrics();
  s.controller_failures = s.metrics.controller_failures;
  s.seed = scenario_.sim.seed;
  s.min_clearance_m = sim.monitor().min_clearance().distance_m;
  s.min_clearance_time_s = sim.monitor().min_clearance_time();
  s.lidar_frames = sim.plant().lidar() ? sim.plant().lidar()->frames_completed() : 0;
  s.obstacles = static_cast<std::int64_t>(sim.plant().world().obstacles().size());
  return s;
}

void TrialRun::write(const std::filesystem::path& out_h5) const {
  if (!sim_.ended()) throw InputError("the run has not ended: step it to its end before writing " + out_h5.string());
  RunSummary s = summary();
  s.output = out_h5.string();
  write_run_file(out_h5, scenario_, resolved_yaml_, recorder_, s, start_utc_, sim_.plant().world());
}

RunSummary run_scenario(const Scenario& scenario, const std::string& resolved_yaml, const std::filesystem::path& out_h5,
                        const std::function<bool(const RunSummary&)>& write_if) {
  TrialRun run(scenario, resolved_yaml);
  run.run();
  RunSummary s = run.summary();
  if (!out_h5.empty() && (!write_if || write_if(s))) {
    run.write(out_h5);
    s.output = out_h5.string();
  }
  return s;
}

void write_run_file(const std::filesystem::path& out_h5, const Scenario& scenario, const std::string& resolved_yaml,
                    const RunRecorder& recorder, const RunSummary& summary, const std::string& start_time_utc,
                    const World& world) {
  io::H5Writer w(out_h5);
  const std::vector<double> table = primitive_table(world);
  w.matrix("/world/primitives", table.data(), world.primitives().size(), kPrimitiveColumns,
           {"m,rad", "W",
            "obstacle pieces: type (0 cylinder, 1 box, 2 sphere, 3 capsule), obstacle index, centre, end "
            "(capsules), half extents (boxes), radius, half height (cylinders), yaw (boxes)",
            "type,obstacle,cx,cy,cz,ex,ey,ez,hx,hy,hz,radius,half_height,yaw"});
  for (const auto& c : recorder.channels())
    w.matrix(c.path, c.data.data(), static_cast<std::size_t>(recorder.rows()), static_cast<std::size_t>(c.width),
             {c.units, c.frame, c.description, c.columns});
  const std::size_t frames = recorder.frame_times.size();
  w.matrix("/lidar/frames/points_N", recorder.frame_points.data(), recorder.frame_points.size() / 3, 3,
           {"m", "N", "points of the stored frames as the UAV stack received them, concatenated", "x,y,z"});
  w.matrix("/lidar/frames/offsets", recorder.frame_offsets.data(), recorder.frame_offsets.size(), 1,
           {"-", "", "frame k's points are rows [offsets[k], offsets[k+1]) of points_N", "row"});
  w.matrix("/lidar/frames/time", recorder.frame_times.data(), frames, 1,
           {"s", "", "end time of each stored frame", "t"});
  w.matrix("/lidar/frames/p_NB_N", recorder.frame_p_NB_N.data(), frames, 3,
           {"m", "N", "the relative position estimate the frame was expressed with", "x,y,z"});
  w.text("/config/resolved_yaml", resolved_yaml, "resolved scenario; `conisim run` accepts this file to re-run it");
  auto enum_table = [&](const std::string& path, auto value, const std::string& what) {
    std::vector<std::string> labels;
    for (const auto& e : enum_labels(value)) labels.emplace_back(e.label);
    w.strings(path, labels, "label of each " + what + " value, indexed by value");
  };
  enum_table("/enums/trial_outcome", TrialOutcome{}, "TrialOutcome");
  enum_table("/enums/control_status", ControlStatus{}, "ControlStatus");
  enum_table("/enums/nmpc_status", NmpcStatus{}, "NmpcStatus");
  enum_table("/enums/plan_status", PlanStatus{}, "PlanStatus");

  const BuildInfo& b = build_info();
  w.attribute("/", "format", std::string("conisim-run"));
  w.attribute("/", "format_version", std::int64_t{1});
  w.attribute("/", "conisim_version", std::string(b.version));
  w.attribute("/", "git_commit", std::string(b.git_commit) + (b.git_dirty ? "-dirty" : ""));
  w.attribute("/", "host", host_name());
  w.attribute("/", "build", std::string(b.compiler) + ", " + build_target_description());
  w.attribute("/", "start_time_utc", start_time_utc);
  w.attribute("/", "scenario", scenario.name);
  w.attribute("/", "seed", std::to_string(summary.seed));  // decimal string: seeds are unsigned 64-bit
  w.attribute("/", "outcome", std::string(to_string(summary.outcome)));
  w.attribute("/", "outcome_value", static_cast<std::int64_t>(summary.outcome));
  w.attribute("/", "outcome_message", summary.message);
  w.attribute("/", "outcome_time_s", summary.outcome_time_s);
  w.attribute("/", "sim_time_s", summary.sim_time_s);
  w.attribute("/", "wall_time_s", summary.wall_time_s);
  w.attribute("/", "physics_rate_hz", scenario.sim.physics_rate_hz);
  w.attribute("/", "record_rate_hz", scenario.sim.record_rate_hz);
  w.attribute("/", "controller_failures", summary.controller_failures);
  w.attribute("/", "min_clearance_m", summary.min_clearance_m);
  w.attribute("/", "min_clearance_time_s", summary.min_clearance_time_s);
  w.attribute("/", "lidar_frames", summary.lidar_frames);
  std::vector<double> values;
  std::string names;
  for (const auto& [name, value] : metric_values(summary.metrics)) {
    values.push_back(value);
    names += (names.empty() ? "" : ",") + name;
  }
  w.matrix(
      "/metrics/values", values.data(), values.size(), 1,
      {"-", "", "per-trial metrics, one value per name in `columns` (units in the names; NaN: not applicable)", names});
  w.commit();
}

}  // namespace conisim
