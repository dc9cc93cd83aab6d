#include "conisim/sensors/lidar.hpp"

#include <cmath>

#include "conisim/math/rotation.hpp"

namespace conisim {

void LidarParams::validate() const {
  try {
    pattern.validate();
  } catch (const ValidationError& e) {
    throw ValidationError("pattern." + e.key, e.what());
  }
  if (!(max_range_m > min_range_m)) throw ValidationError("max_range_m", "must exceed min_range_m");
}

Eigen::Isometry3d LidarParams::T_BS() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = mount_xyz_B_m;
  T.linear() = quat_from_rpy(deg2rad(mount_rpy_B_deg.x()), deg2rad(mount_rpy_B_deg.y()), deg2rad(mount_rpy_B_deg.z()))
                   .toRotationMatrix();
  return T;
}

void LidarFrame::clear() {
  rays = 0;
  points_S.clear();
  time_s.clear();
  hit_W.clear();
  obstacle.clear();
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  Pose p;
  p.p = a.p + s * (b.p - a.p);
  const double sign = a.q.dot(b.q) < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector4d qa = a.q.coeffs(), dq = sign * b.q.coeffs() - qa;
  const Eigen::Vector4d q = qa + s * dq;
  // For unit a, b: |q|^2 = 1 - s (1 - s) |dq|^2. Within a physics step |dq|^2 ~ 1e-5, where the
  // first-order inverse is exact to 1e-10; larger steps normalise exactly.
  const double k = s * (1.0 - s) * dq.squaredNorm();
  p.q.coeffs() = q * (k < 1e-6 ? 1.0 + 0.5 * k + 0.375 * k * k : 1.0 / q.norm());
  return p;
}

LidarSensor::LidarSensor(const LidarParams& params, std::shared_ptr<const ScanPattern> pattern, const RayTracer& tracer,
                         Rng rng)
    : params_(params), pattern_(std::move(pattern)), tracer_(tracer), rng_(rng) {
  // A frame holds about rate / frame_rate rays; reserve so casting never reallocates.
  const std::size_t per_frame = static_cast<std::size_t>(pattern_->rate_hz() / params.frame_rate_hz) + 64;
  for (LidarFrame* f : {&building_, &done_}) {
    f->points_S.reserve(per_frame);
    f->time_s.reserve(per_frame);
    f->hit_W.reserve(per_frame);
    f->obstacle.reserve(per_frame);
  }
}

namespace {
/// Cheap cull before the exact moving-box test: does the ray pass within the box's bounding
/// sphere (centre interpolated) before t_max? Most rays do not.
bool ray_near_box(const MovingBox& box, double s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) {
  const Eigen::Vector3d c = box.start.p + s * (box.end.p - box.start.p);
  const double r2 = box.half_extents.squaredNorm() * 1.0001 + 1e-9;
  const Eigen::Vector3d oc = c - o;
  const double along = oc.dot(d);
  const double dist2 = oc.squaredNorm();
  if (dist2 <= r2) return true;
  if (along <= 0.0) return false;                    // behind the sensor
  if (along - std::sqrt(r2) >= t_max) return false;  // beyond the best hit
  return dist2 - along * along <= r2;
}
}  // namespace

void LidarSensor::fire(double t, const Pose& S_W, const MovingBox* box, double s) {
  const Eigen::Vector3d& d_S = pattern_->entry(pattern_pos_);
  if (++pattern_pos_ == pattern_->size()) pattern_pos_ = 0;
  const Eigen::Vector3d d_W = S_W.q * d_S;
  RayHit hit = tracer_.cast(S_W.p, d_W, params_.max_range_m);
  if (box && ray_near_box(*box, s, S_W.p, d_W, std::min(hit.t, params_.max_range_m))) {
    const Pose bp = interpolate(box->start, box->end, s);
    const Eigen::Vector3d o_b = bp.q.conjugate() * (S_W.p - bp.p), d_b = bp.q.conjugate() * d_W;
    const Primitive local = Primitive::box(Eigen::Vector3d::Zero(), box->half_extents, 0.0, -4);
    double tb;
    if (ray_intersect(local, o_b, d_b, std::min(hit.t, params_.max_range_m), &tb)) hit = {tb, -4};
  }
  ++building_.rays;
  // Noise is drawn only for returns (and only the kinds configured): deterministic for a given
  // seed and geometry, and about 3x cheaper than drawing for every ray.
  if (!(hit.t < params_.max_range_m) || hit.t < params_.min_range_m) return;
  if (params_.dropout_probability > 0.0 && rng_.uniform() < params_.dropout_probability) return;
  Eigen::Vector3d d_meas = d_S;
  if (params_.angular_noise_sigma_deg > 0.0) {
    const double n_a = rng_.normal(), n_e = rng_.normal();
    // Perturb azimuth and elevation by small angles (first order, then renormalise).
    const double sig = deg2rad(params_.angular_noise_sigma_deg);
    const double ce = std::sqrt(d_S.x() * d_S.x() + d_S.y() * d_S.y());
    if (ce > 1e-9) {
      const double inv_ce = 1.0 / ce;
      const Eigen::Vector3d e_az(-d_S.y() * inv_ce, d_S.x() * inv_ce, 0.0);
      const Eigen::Vector3d e_el(-d_S.z() * d_S.x() * inv_ce, -d_S.z() * d_S.y() * inv_ce, ce);
      // e_az, e_el and d_S are orthonormal, so |d_S + delta|^2 = 1 + eps exactly, and for
      // eps ~ 1e-5 the series 1 - eps/2 + 3 eps^2/8 is 1/sqrt(1 + eps) to double precision.
      const double a = sig * n_a, e = sig * n_e, eps = a * a + e * e;
      const double scale = eps < 1e-4 ? 1.0 - 0.5 * eps + 0.375 * eps * eps : 1.0 / std::sqrt(1.0 + eps);
      d_meas = (d_S + a * e_az + e * e_el) * scale;
    }
  }
  const double r = params_.range_noise_sigma_m > 0.0 ? hit.t + params_.range_noise_sigma_m * rng_.normal() : hit.t;
  building_.points_S.push_back((r * d_meas).cast<float>());
  building_.time_s.push_back(static_cast<float>(t - frame_start_));
  if (params_.record_truth) {
    building_.hit_W.push_back(S_W.p + hit.t * d_W);
    building_.obstacle.push_back(hit.obstacle);
  }
}

void LidarSensor::close_frame() {
  building_.t_start = frame_start_;
  building_.t_end = static_cast<double>(frames_ + 1) / params_.frame_rate_hz;
  std::swap(building_, done_);
  building_.clear();
  frame_start_ = done_.t_end;  // from the frame count, so boundaries never drift
  ++frames_;
}

void LidarSensor::cast(double t0, double t1, const Pose& S0_W, const Pose& S1_W, const MovingBox* box) {
  if (!params_.enabled) return;
  const double rate = pattern_->rate_hz(), h = t1 - t0, period = 1.0 / params_.frame_rate_hz;
  for (double t = static_cast<double>(next_ray_) / rate; t < t1; t = static_cast<double>(++next_ray_) / rate) {
    while (t >= frame_start_ + period - 1e-12) close_frame();  // the ray belongs to the next frame
    const double s = h > 0.0 ? (t - t0) / h : 0.0;
    fire(t, interpolate(S0_W, S1_W, s), box, s);
  }
  while (t1 >= frame_start_ + period - 1e-12) close_frame();  // every ray of the frame has fired
}

}  // namespace conisim
