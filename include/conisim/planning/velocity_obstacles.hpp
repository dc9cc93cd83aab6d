#pragma once
// The velocity-obstacle baselines of the paper's Table I, on the same observations as CoNi-OA:
// every downsampled LiDAR point near the UAV is a small spherical obstacle whose velocity (and
// acceleration) in N comes from nearest-neighbour association with the previous frames (the
// paper: "each point was treated as a small obstacle", no obstacle detection).
//  - vo: sampling-based velocity selection (van den Berg, Lin, Manocha, ICRA 2008): candidates in
//    the velocity set reachable within the acceleration limit, penalty w / t_c + |v_pref - v|.
//    The obstacles are passive, so the reciprocal half-split does not apply: the full VO.
//  - avo: acceleration-velocity obstacles (van den Berg, Snape, Guy, Manocha, ICRA 2011) in 3D:
//    the agent reaches a new velocity with time constant delta, each AVO is a union of spheres
//    over the horizon, its tangent half-space bounds a 3D linear program over the new velocity
//    inside the acceleration ball |v_new - v| <= delta a_max.
// Both plan in N as if it were inertial and roll their own model out over the reference horizon
// (obstacles at constant velocity, or acceleration for avo); points go through the flatness step.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "conisim/core/simd.hpp"
#include "conisim/planning/planner.hpp"
#include "conisim/planning/reference.hpp"

namespace conisim {

/// Keys both baselines share (configs/planners.yaml gives each its source).
/// Where VO and AVO get the obstacles' velocities. The paper: VO "rel[ies] on accurate estimates
/// of obstacle velocities and accelerations ... Without this information, VO may struggle"
/// (Sec. II), and it does not say how its baselines estimated them. filtered (the default): the
/// tracker's nearest-neighbour differences, low-passed (velocity_filter) and clamped
/// (max_obstacle_speed_mps, max_obstacle_accel_mps2); raw: the differences as they are, neither
/// low-passed nor clamped; none: every point at rest in N (what a single frame shows).
enum class ObstacleVelocity { filtered, raw, none };
inline constexpr EnumLabel<ObstacleVelocity> kObstacleVelocityLabels[] = {
    {ObstacleVelocity::filtered, "filtered"}, {ObstacleVelocity::raw, "raw"}, {ObstacleVelocity::none, "none"}};
inline std::span<const EnumLabel<ObstacleVelocity>> enum_labels(ObstacleVelocity) { return kObstacleVelocityLabels; }

struct VelocityObstacleCommon {
  double neighbor_dist_m = 3.0;       // obstacles farther than this from the rollout's reach are ignored (m)
  int max_neighbors = 100;            // the nearest this many points (planar: x-y columns) are obstacles
  double time_horizon_s = 1.0;        // collisions later than this are ignored (s); docs/baselines.md, "Tuning"
  double robot_radius_m = 0.3;        // UAV sphere 0.2 m + the 0.1 m success clearance (m)
  double obstacle_radius_m = 0.05;    // a downsampled point stands for a 0.1 m voxel (m)
  double max_speed_mps = 2.0;         // |v| bound (m/s); Ego-Planner's max_vel, one limit for all baselines
  double max_accel_mps2 = 3.0;        // acceleration bound (m/s^2); Ego-Planner's max_acc
  double k_p = 3.0;                   // preferred velocity v_task + k_p (goal - p), as CoNi-OA's Eq. 13 (1/s)
  double association_radius_m = 0.5;  // nearest neighbour in the previous frame within this (m)
  // The association's estimates are noisy: a non-repeating scan samples other surface points each
  // frame, so a matched pair is ~0.05-0.2 m apart even on a still obstacle. Low-pass and clamp them.
  double velocity_filter = 0.2;          // weight of the newest difference in the track's v and a (1: raw) (-)
  double max_obstacle_speed_mps = 3.0;   // |v| of a point clamped to this (m/s): fast UGV 1.5 m/s + yaw at 1 m
  double max_obstacle_accel_mps2 = 3.0;  // |a| of a point clamped to this (m/s^2)
  ObstacleVelocity obstacle_velocity = ObstacleVelocity::filtered;  // see ObstacleVelocity
  // Horizontal geometry only: each point stands for a vertical column, as CoNi-OA's planar field
  // (the Mid-360 sees the pillars from one side vertically; false: points as 3D spheres).
  bool planar = true;

  template <class A> void visit(A& a) {
    a("neighbor_dist_m", neighbor_dist_m, "m", Check::positive());
    a("max_neighbors", max_neighbors, "", Check{1.0, 100000.0, false, false});
    a("time_horizon_s", time_horizon_s, "s", Check::positive());
    a("robot_radius_m", robot_radius_m, "m", Check::positive());
    a("obstacle_radius_m", obstacle_radius_m, "m", Check::non_negative());
    a("max_speed_mps", max_speed_mps, "m/s", Check::positive());
    a("max_accel_mps2", max_accel_mps2, "m/s^2", Check::positive());
    a("k_p", k_p, "1/s", Check::positive());
    a("association_radius_m", association_radius_m, "m", Check::positive());
    a("velocity_filter", velocity_filter, "-", Check{0.0, 1.0, true, false});
    a("max_obstacle_speed_mps", max_obstacle_speed_mps, "m/s", Check::non_negative());
    a("max_obstacle_accel_mps2", max_obstacle_accel_mps2, "m/s^2", Check::non_negative());
    a("obstacle_velocity", obstacle_velocity, "", Check::any());
    a("planar", planar, "", Check::any());
  }
};

struct VoParams : VelocityObstacleCommon {
  int samples = 250;           // candidate velocities per decision (the 2008 paper's 250)
  double safety_factor = 1.0;  // w of the penalty w / t_c + |v_pref - v| (m)
  // The tuning sweep chose a 2 s horizon for VO and kept 1 s for AVO (results/tuning/).
  VoParams() { time_horizon_s = 2.0; }

  template <class A> void visit(A& a) {
    VelocityObstacleCommon::visit(a);
    a("samples", samples, "", Check{1.0, 100000.0, false, false});
    a("safety_factor", safety_factor, "m", Check::non_negative());
  }
};

struct AvoParams : VelocityObstacleCommon {
  double delta_s = 0.2;   // control time constant delta (s): v converges to v_new as exp(-t / delta)
  int time_samples = 16;  // spheres per AVO over (0, time_horizon]

  template <class A> void visit(A& a) {
    VelocityObstacleCommon::visit(a);
    a("delta_s", delta_s, "s", Check::positive());
    a("time_samples", time_samples, "", Check{1.0, 1000.0, false, false});
  }
};

/// A LiDAR point tracked across frames by nearest-neighbour association (m, m/s, m/s^2 in N).
struct PointTrack {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  int age = 0;  // 0: first seen (v, a zero), 1: v estimated, 2: v and a estimated
};

class PointTracker {
 public:
  struct Options {
    double range_m = 4.0;         // points within this of the centre become tracks (m)
    double radius_m = 0.5;        // association radius (m)
    double filter = 1.0;          // weight of the newest difference (1: raw backward differences)
    double max_speed_mps = 1e9;   // clamp on |v| (m/s)
    double max_accel_mps2 = 1e9;  // clamp on |a| (m/s^2)
  };
  /// Points near the centre become tracks; each takes its nearest neighbour of the previous
  /// frame within the radius as its past: v = dp / dt, a = dv / dt, low-passed and clamped.
  void update(std::span<const Eigen::Vector3f> points, double t_s, const Eigen::Vector3d& centre, const Options& o);
  std::span<const PointTrack> tracks() const { return cur_; }
  void reset() { cur_.clear(), prev_.clear(), have_prev_ = false; }

 private:
  std::vector<PointTrack> cur_, prev_;
  std::vector<int> cell_start_, cell_fill_, cell_items_;  // previous points bucketed by cell (CSR)
  double t_prev_ = 0.0;
  bool have_prev_ = false;
};

/// Shared part of both planners: the tracker, neighbour selection and the output.
class VelocityObstaclePlanner : public LocalPlanner {
 public:
  VelocityObstaclePlanner(const VelocityObstacleCommon& common, const ReferenceParams& ref)
      : common_(common), ref_(ref) {}
  PlanSummary plan(const PlannerInput& in, ReferenceTrajectory* out) final;

 protected:
  struct Neighbour {
    Eigen::Vector3d p, v, a;  // at the plan's start (m, m/s, m/s^2 in N)
  };
  /// The new velocity at rollout step t_s from state (p, v), given the preferred velocity.
  virtual Eigen::Vector3d choose(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_pref,
                                 double t_s) = 0;
  /// Advances (p, v) by dt towards v_new under the planner's own agent model; returns the
  /// acceleration at the step's end (m/s^2).
  virtual Eigen::Vector3d advance(const Eigen::Vector3d& v_new, double dt, Eigen::Vector3d* p, Eigen::Vector3d* v) = 0;
  std::span<const Neighbour> neighbours() const { return neighbours_; }
  const VelocityObstacleCommon& common() const { return common_; }
  double combined_radius() const { return common_.robot_radius_m + common_.obstacle_radius_m; }
  double dt() const { return ref_.dt_s; }

 private:
  VelocityObstacleCommon common_;
  ReferenceParams ref_;
  PointTracker tracker_;
  std::int64_t frame_seq_ = -1;
  std::vector<Neighbour> neighbours_;
  std::vector<std::pair<double, int>> order_;
  struct Column {
    std::int64_t key;
    double d2;
    int index;
  };
  std::vector<Column> columns_;
  std::vector<int> candidates_;  // tracks that may become neighbours (per frame)
};

/// VO's inner loop: the least time to collision of the candidate velocity (vcx, vcy, vcz) with n
/// neighbours (structure of arrays: positions r relative to the agent, velocities v), spheres of
/// squared combined radius r2, the vertical part weighted by kz (0: planar); inf when none. One
/// variant per SimdLevel, every one bit-identical to the baseline (conisim/core/simd.hpp).
using TimeToCollisionKernel = float (*)(const float* rx, const float* ry, const float* rz, const float* vx,
                                        const float* vy, const float* vz, int n, float vcx, float vcy, float vcz,
                                        float r2, float kz);
TimeToCollisionKernel time_to_collision_kernel(SimdLevel level);

class VoPlanner final : public VelocityObstaclePlanner {
 public:
  VoPlanner(const VoParams& params, const ReferenceParams& ref);
  const char* name() const override { return "vo"; }
  /// true: evaluate every candidate velocity. The default skips candidates that provably cannot
  /// win (their distance term alone reaches the best cost); this is the reference it is tested
  /// against, bit for bit.
  void set_exhaustive(bool exhaustive) { exhaustive_ = exhaustive; }
  /// The vector instructions of its inner loop (default simd_level()); no level changes a bit.
  void set_simd_level(SimdLevel level) { time_to_collision_ = time_to_collision_kernel(level); }

 private:
  Eigen::Vector3d choose(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_pref,
                         double t_s) override;
  Eigen::Vector3d advance(const Eigen::Vector3d& v_new, double dt, Eigen::Vector3d* p, Eigen::Vector3d* v) override;
  void load_neighbours(const Eigen::Vector3d& p, double t_s);
  VoParams params_;
  TimeToCollisionKernel time_to_collision_ = time_to_collision_kernel(simd_level());
  std::vector<Eigen::Vector3d> ball_;               // unit-ball samples (deterministic)
  std::vector<float> rx_, ry_, rz_, vx_, vy_, vz_;  // neighbours relative to p at t_s (SoA)
  bool exhaustive_ = false;
};

/// Half-space n . (v - q) >= 0 in velocity space (n unit).
struct VelocityHalfSpace {
  Eigen::Vector3d n, q;
};
/// The velocity closest to `target` inside the ball |v - centre| <= radius and every half-space.
/// Returns false when they do not intersect; `v` then minimises the largest violation over a
/// fixed sample set of the ball.
bool solve_velocity_lp(std::span<const VelocityHalfSpace> planes, const Eigen::Vector3d& centre, double radius,
                       const Eigen::Vector3d& target, Eigen::Vector3d* v);

class AvoPlanner final : public VelocityObstaclePlanner {
 public:
  AvoPlanner(const AvoParams& params, const ReferenceParams& ref);
  const char* name() const override { return "avo"; }
  /// The AVO half-space of one obstacle (relative position p_BA = p_B - p_A, its v_B and a_B) for
  /// an agent at velocity v_A; false when the obstacle's AVO lies beyond every sphere sample.
  bool half_space(const Eigen::Vector3d& p_BA, const Eigen::Vector3d& v_B, const Eigen::Vector3d& a_B,
                  const Eigen::Vector3d& v_A, VelocityHalfSpace* h) const;
  /// true: visit every time sample of every obstacle. The default first rejects obstacles that a
  /// distance bound proves inactive; this is the reference it is tested against, bit for bit.
  void set_exhaustive(bool exhaustive) { exhaustive_ = exhaustive; }
  /// The vector instructions of the time-sample loop (default simd_level()); no level changes a bit.
  void set_simd_level(SimdLevel level) { simd_ = level; }

 private:
  Eigen::Vector3d choose(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& v_pref,
                         double t_s) override;
  Eigen::Vector3d advance(const Eigen::Vector3d& v_new, double dt, Eigen::Vector3d* p, Eigen::Vector3d* v) override;
  AvoParams params_;
  struct TimeSample {
    double t, e, kt;  // t, 1 - exp(-t / delta), k(t) = t - delta e
  };
  std::vector<TimeSample> samples_;
  std::vector<double> sample_t_, sample_e_, sample_kt_;  // the same, as arrays for the vector loop
  mutable std::vector<double> sample_dist_;              // per sample: |v_A - c(t)| - r / k(t)
  SimdLevel simd_ = simd_level();
  double t_max_s_ = 0.0, kt_max_s_ = 0.0;  // the largest sample time and k(t) (s)
  std::vector<VelocityHalfSpace> planes_;
  bool exhaustive_ = false;
};

/// n deterministic samples filling the unit ball uniformly (spherical Fibonacci shells); the
/// first is the centre.
std::vector<Eigen::Vector3d> unit_ball_samples(int n);

}  // namespace conisim
