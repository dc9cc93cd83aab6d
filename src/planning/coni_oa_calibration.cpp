#include "conisim/planning/coni_oa_calibration.hpp"

#include <cmath>
#include <stdexcept>

namespace conisim {

const ConiOaCalibrationRow& ConiOaCalibration::nearest(double distance_m) const {
  if (rows.empty()) throw std::logic_error("ConiOaCalibration::nearest: no rows");
  const ConiOaCalibrationRow* best = &rows.front();
  for (const ConiOaCalibrationRow& r : rows)
    if (std::abs(r.distance_m - distance_m) < std::abs(best->distance_m - distance_m)) best = &r;
  return *best;
}

ConiOaCalibration calibrate_coni_oa(const ConiOaParams& p, const ConiOaCalibrationOptions& o,
                                    const PillarFrame& frame_at) {
  if (!(o.onset_m > o.reverse_m && o.reverse_m > 0.0)) throw std::invalid_argument("onset_m must exceed reverse_m > 0");
  ConiOaCalibration c;
  // d accumulates step by step (not first + k step): the distances the profile has always had.
  for (double d = o.first_m; d <= o.last_m + 1e-9; d += o.step_m) {
    const Eigen::Vector3d p_NB_N(-(o.pillar_radius_m + d), 0.0, o.uav_height_m);
    const std::vector<Eigen::Vector3f> pts = frame_at(p_NB_N);
    double raw = 0.0;  // sum of (D_scal / D_o)^2: S = raw / D_scal^2 (s = 2), planar or not as configured
    const Eigen::Vector3d r = reference_direction(p, p_NB_N, pts, &raw);
    const Eigen::Vector3d v(1.0, 0.0, 0.0);  // towards the pillar
    c.rows.push_back({d, static_cast<double>(pts.size()), raw / (p.d_scal_m * p.d_scal_m), r.norm(),
                      lambda_r(r.norm(), r.dot(v) > 0.0 && r.norm() > 1.0), lambda_t(r.norm())});
  }
  // The raw weight sum reaches 1 at the onset distance, and |r| ~ sum / w_max reaches 1 (normal
  // velocity stops, then reverses) at the reversal distance.
  c.suggested_d_scal_m = 1.0 / std::sqrt(c.nearest(o.onset_m).S);
  c.suggested_w_max = c.suggested_d_scal_m * c.suggested_d_scal_m * c.nearest(o.reverse_m).S;
  return c;
}

}  // namespace conisim
