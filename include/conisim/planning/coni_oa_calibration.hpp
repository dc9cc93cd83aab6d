#pragma once
// CoNi-OA weight calibration (docs/coni_oa.md): one pillar seen from a UAV at a range of distances
// from its surface; per distance the frame's point count, the raw weight sum S(d) = sum 1 / D_o^2
// (for D_scal = 1, s = 2) and, with the current parameters, |r|, lambda_r and lambda_t for a
// velocity towards the pillar; from S(d), the D_scal and w_max that start the modulation at an
// onset distance and stop (then reverse) the normal velocity at a reversal distance.
//
// The planning component does not simulate sensors: the caller supplies the frame the UAV stack
// sees from each position (the CLI casts the scenario's LiDAR and perception at one pillar).
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "conisim/planning/coni_oa.hpp"

namespace conisim {

struct ConiOaCalibrationOptions {
  double onset_m = 1.5;                                // distance to the surface where the modulation should start
  double reverse_m = 0.5;                              // distance where the normal velocity should stop and reverse
  double pillar_radius_m = 0.3;                        // the pillar stands on the origin of N, its axis along z
  double uav_height_m = 1.5;                           // the UAV's height in N while it looks at the pillar
  double first_m = 0.05, last_m = 5.0, step_m = 0.05;  // the distances profiled
};

/// One distance of the profile.
struct ConiOaCalibrationRow {
  double distance_m = 0.0;  // from the pillar's surface
  double points = 0.0;      // in the frame
  double S = 0.0;           // raw weight sum for D_scal = 1, s = 2 (1 / m^2)
  double r_norm = 0.0;      // |r| with the current parameters
  double lambda_r = 0.0;    // Eqs. 8-9 for a velocity towards the pillar
  double lambda_t = 0.0;    // Eq. 10
};

struct ConiOaCalibration {
  std::vector<ConiOaCalibrationRow> rows;  // first_m, first_m + step_m, ... up to last_m
  double suggested_d_scal_m = 0.0;         // S at the onset reaches 1 / D_scal^2
  double suggested_w_max = 0.0;            // |r| ~ sum / w_max reaches 1 at the reversal

  /// The row nearest to distance_m (the first of two equally near).
  const ConiOaCalibrationRow& nearest(double distance_m) const;
};

/// The points (in N) the UAV stack sees from UAV position p_NB_N, level, x towards the pillar.
using PillarFrame = std::function<std::vector<Eigen::Vector3f>(const Eigen::Vector3d& p_NB_N)>;

/// The profile and suggestions for `params`. Requires onset_m > reverse_m > 0 (std::invalid_argument).
ConiOaCalibration calibrate_coni_oa(const ConiOaParams& params, const ConiOaCalibrationOptions& options,
                                    const PillarFrame& frame_at);

}  // namespace conisim
