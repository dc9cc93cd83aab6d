#pragma once
// Fault injection (scenario section `faults`, configs/faults.yaml): corrupts what the UAV stack
// receives -- LiDAR points, whole frames, IMU samples, UGV odometry -- on its own random stream ("faults"), so
// turning a fault on never changes the map, the UGV's goals or any other noise stream. Faults
// are data: the stack's guards (non-finite points dropped, non-finite IMU samples replaced by the
// last good one) count what they caught, and a trial that still fails ends with an outcome.
// Solver failures are injected by uav_controller.mpc.inject_failure_every; an unreachable UGV goal
// by the driver's own settings (outcome no_ugv_goal).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "conisim/core/fields.hpp"
#include "conisim/math/rng.hpp"
#include "conisim/dynamics/ugv_odometry.hpp"
#include "conisim/sensors/lidar.hpp"

namespace conisim {

struct FaultParams {
  double point_nonfinite_probability = 0.0;            // per LiDAR point: a coordinate becomes NaN, +Inf or -Inf (-)
  double empty_frame_probability = 0.0;                // per LiDAR frame: it arrives with no points (-)
  std::vector<std::vector<double>> lidar_blackouts_s;  // rows [start, duration] (s): frames ending inside arrive empty
  double imu_nonfinite_probability = 0.0;  // per IMU sample the stack reads: a component becomes NaN or Inf (-)
  double imu_spike_probability = 0.0;  // per IMU sample: a_IMU gets a spike of imu_spike_mps2 in a random direction (-)
  double imu_spike_mps2 = 30.0;        // (m/s^2)
  double odometry_dropout_probability =
      0.0;                                  // per UGV odometry sample: it never arrives (the stack keeps the last) (-)
  double odometry_spike_probability = 0.0;  // per odometry sample: v_x gets +-odometry_spike_mps (-)
  double odometry_spike_mps = 2.0;          // a wheel slipping or an encoder glitch (m/s)

  template <class A> void visit(A& a) {
    a("point_nonfinite_probability", point_nonfinite_probability, "-", Check{0.0, 1.0, false, false});
    a("empty_frame_probability", empty_frame_probability, "-", Check{0.0, 1.0, false, false});
    a("lidar_blackouts_s", lidar_blackouts_s, "[start, duration] s", Check::any());
    a("imu_nonfinite_probability", imu_nonfinite_probability, "-", Check{0.0, 1.0, false, false});
    a("imu_spike_probability", imu_spike_probability, "-", Check{0.0, 1.0, false, false});
    a("imu_spike_mps2", imu_spike_mps2, "m/s^2", Check::non_negative());
    a("odometry_dropout_probability", odometry_dropout_probability, "-", Check{0.0, 1.0, false, false});
    a("odometry_spike_probability", odometry_spike_probability, "-", Check{0.0, 1.0, false, false});
    a("odometry_spike_mps", odometry_spike_mps, "m/s", Check::non_negative());
  }
  /// Rows of lidar_blackouts_s have two entries, duration >= 0 (ValidationError otherwise).
  void validate() const;
  bool any() const {
    return point_nonfinite_probability > 0.0 || empty_frame_probability > 0.0 || !lidar_blackouts_s.empty() ||
           imu_nonfinite_probability > 0.0 || imu_spike_probability > 0.0 || odometry_dropout_probability > 0.0 ||
           odometry_spike_probability > 0.0;
  }
};

/// What was injected in a trial (the campaign records the sum).
struct FaultCounts {
  std::int64_t nonfinite_points = 0, empty_frames = 0, blackout_frames = 0, nonfinite_imu = 0, imu_spikes = 0;
  std::int64_t odometry_dropouts = 0, odometry_spikes = 0;
  std::int64_t total() const {
    return nonfinite_points + empty_frames + blackout_frames + nonfinite_imu + imu_spikes + odometry_dropouts +
           odometry_spikes;
  }
};

/// The injector: the parameters and its random stream. Allocation happens only when a fault is
/// configured (the frame is copied to corrupt it).
class FaultInjector {
 public:
  FaultInjector(const FaultParams& params, Rng rng) : params_(params), rng_(std::move(rng)) {}
  bool active() const { return params_.any(); }
  /// The frame the stack receives: `frame` itself, or a corrupted copy held by the injector.
  const LidarScan& frame(const LidarScan& frame);
  /// Corrupts the IMU sample the stack reads, in place.
  void imu(Eigen::Matrix<double, 9, 1>* n_hat);
  /// Decides the fate of a new odometry sample: false when it is dropped; a spike is added in place.
  bool odometry(UgvOdometry* odom);
  const FaultCounts& counts() const { return counts_; }

 private:
  FaultParams params_;
  Rng rng_;
  LidarScan copy_;
  FaultCounts counts_;
};

}  // namespace conisim
