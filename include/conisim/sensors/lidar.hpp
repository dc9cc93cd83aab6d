#pragma once
// A LiDAR on the quadrotor (Livox Mid-360 by default). Rays fire at their own timestamps; each is
// cast from the sensor pose at that instant (interpolated within the physics step), so a moving
// drone sees real scan distortion. Output frames hold raw points in the sensor frame S with
// per-point times, as a real driver delivers them; expressing them in N is the UAV stack's job
// (perception).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <vector>

#include "conisim/core/simd.hpp"
#include "conisim/core/fields.hpp"
#include "conisim/math/pose.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/msgs/lidar_scan.hpp"
#include "conisim/sensors/raycaster.hpp"
#include "conisim/sensors/scan_pattern.hpp"
#include "conisim/world/primitives.hpp"

namespace conisim {

struct LidarParams {
  bool enabled = true;
  ScanPatternParams pattern;
  double frame_rate_hz = 10.0;                         // frames per second (Hz)
  double min_range_m = 0.1;                            // blind zone (m)
  double max_range_m = 40.0;                           // at 10 % reflectivity (m)
  double range_noise_sigma_m = 0.02;                   // (m), Mid-360: <= 2 cm 1 sigma
  double angular_noise_sigma_deg = 0.15;               // per axis (deg), Mid-360: < 0.15 deg
  double dropout_probability = 0.0;                    // chance that a ray returns nothing (-)
  Eigen::Vector3d mount_xyz_B_m{0.0, 0.0, -0.08};      // sensor origin in B (m): under the frame
  Eigen::Vector3d mount_rpy_B_deg{180.0, 0.0, 0.0};    // Z-Y-X; [180, 0, 0] mounts it inverted (deg)
  RaycastBackend backend = RaycastBackend::automatic;  // auto: analytic for primitives, octomap for OctoMap worlds
  double grid_cell_m = 1.0;                            // analytic tracer's x-y grid cell (m)
  bool record_truth = false;                           // also keep each return's true hit point and obstacle

  template <class A> void visit(A& a) {
    a("enabled", enabled, "", Check::any());
    a("pattern", pattern);
    a("frame_rate_hz", frame_rate_hz, "Hz", Check{0.0, 1.0e3, true, false});
    a("min_range_m", min_range_m, "m", Check::non_negative());
    a("max_range_m", max_range_m, "m", Check::positive());
    a("range_noise_sigma_m", range_noise_sigma_m, "m", Check::non_negative());
    a("angular_noise_sigma_deg", angular_noise_sigma_deg, "deg", Check::closed(0.0, 10.0));
    a("dropout_probability", dropout_probability, "-", Check::probability());
    a("mount_xyz_B_m", mount_xyz_B_m, "m", Check::any());
    a("mount_rpy_B_deg", mount_rpy_B_deg, "deg", Check::closed(-180.0, 180.0));
    a("backend", backend, "", Check::any());
    a("grid_cell_m", grid_cell_m, "m", Check{0.05, 100.0, false, false});
    a("record_truth", record_truth, "", Check::any());
  }
  void validate() const;
  /// Pose of S in B.
  Eigen::Isometry3d T_BS() const;
};

/// Per-return truth of a frame, index for index with its LidarScan's points (filled with
/// lidar.record_truth): for tests, plots and exports. It never reaches the UAV stack.
struct LidarTruth {
  std::vector<Eigen::Vector3d> hit_W;  // true hit point (m), W
  std::vector<int> obstacle;           // what was hit (RayHit::obstacle)
  void clear() {
    hit_W.clear();
    obstacle.clear();
  }
};

/// An obstacle that moves during a step (the UGV body, world.moving_cylinders): its shape in its
/// own frame and that frame's pose in W at both ends of the step, interpolated per ray.
struct MovingObstacle {
  Primitive local;            // centred on its frame's origin
  double bound_radius_m = 0;  // a sphere about that origin holding the shape (the rays' cheap cull)
  Pose start, end;
  /// The UGV's body box (half extents, m), obstacle id -4 as in the truth.
  static MovingObstacle box(const Eigen::Vector3d& half_extents);
  /// A vertical cylinder of radius r and half height hh, with the world's obstacle id.
  static MovingObstacle cylinder(double r, double hh, int obstacle);
};

class LidarSensor {
 public:
  LidarSensor(const LidarParams& params, std::shared_ptr<const ScanPattern> pattern, const RayTracer& tracer, Rng rng);

  /// Fires every ray with time in [t0, t1) from the sensor pose interpolated between S0 (at t0)
  /// and S1 (at t1), both in W. Completes a frame when t1 crosses a frame boundary.
  void cast(double t0, double t1, const Pose& S0_W, const Pose& S1_W, std::span<const MovingObstacle> moving = {});
  /// The latest completed frame (and its truth), and a counter that changes whenever a new one completes.
  const LidarScan& last_scan() const { return done_; }
  const LidarTruth& last_truth() const { return done_truth_; }
  std::int64_t frames_completed() const { return frames_; }
  const ScanPattern& pattern() const { return *pattern_; }
  const LidarParams& params() const { return params_; }
  /// The vector instructions of the per-ray interpolation (default simd_level()); no level changes a bit.
  void set_simd_level(SimdLevel level) { simd_ = level; }

 private:
  /// Fires rays [next_ray_, end) (all in the current frame) as one batch.
  void fire_batch(std::int64_t end, double t0, double h, const Pose& S0_W, const Pose& S1_W,
                  std::span<const MovingObstacle> moving);
  /// The moving obstacles, noise and storage for the ray fired at t (s); inv_ce = 1 / cos(elevation
  /// of d_S), 0 at the pole.
  void record(double t, const Eigen::Vector3d& d_S, double inv_ce, const Eigen::Vector3d& o_W,
              const Eigen::Vector3d& d_W, RayHit hit, std::span<const MovingObstacle> moving, double s);
  void close_frame();
  LidarParams params_;
  std::shared_ptr<const ScanPattern> pattern_;
  const RayTracer& tracer_;
  Rng rng_;
  std::int64_t next_ray_ = 0;
  std::size_t pattern_pos_ = 0;  // next_ray_ % pattern size, kept incrementally
  std::int64_t frames_ = 0;
  double frame_start_ = 0.0;
  LidarScan building_, done_;
  LidarTruth building_truth_, done_truth_;
  std::unique_ptr<RayBatch> batch_ = std::make_unique<RayBatch>();
  std::vector<RayHit> hits_ = std::vector<RayHit>(RayBatch::kCapacity);
  SimdLevel simd_ = simd_level();
};

}  // namespace conisim
