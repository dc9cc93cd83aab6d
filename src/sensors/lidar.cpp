#include "conisim/sensors/lidar.hpp"

#include <cmath>

#include "conisim/math/pose.hpp"
#include "conisim/math/rotation.hpp"

namespace conisim {

void LidarParams::validate() const {
  try {
    pattern.validate();
  } catch (const ValidationError& e) {
    throw ValidationError("pattern." + e.key, e.what());
  }
  if (!(max_range_m > min_range_m)) throw ValidationError("max_range_m", "must exceed min_range_m");
  // A frame's buffers are reserved for rate / frame_rate rays (a CSV pattern fires at point_rate_hz).
  const double rate = pattern.type == ScanPatternType::spinning
                          ? pattern.channels * (360.0 / pattern.azimuth_resolution_deg) * pattern.spin_rate_hz
                          : pattern.point_rate_hz;
  if (rate / frame_rate_hz > kMaxPatternRays)
    throw ValidationError("frame_rate_hz", "the pattern's " + format_number(rate) + " rays/s at " +
                                               format_number(frame_rate_hz) + " frames/s are more than " +
                                               format_number(kMaxPatternRays) + " rays a frame");
}

Eigen::Isometry3d LidarParams::T_BS() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = mount_xyz_B_m;
  T.linear() = quat_from_rpy(deg2rad(mount_rpy_B_deg.x()), deg2rad(mount_rpy_B_deg.y()), deg2rad(mount_rpy_B_deg.z()))
                   .toRotationMatrix();
  return T;
}

LidarSensor::LidarSensor(const LidarParams& params, std::shared_ptr<const ScanPattern> pattern, const RayTracer& tracer,
                         Rng rng)
    : params_(params), pattern_(std::move(pattern)), tracer_(tracer), rng_(rng) {
  // A frame holds about rate / frame_rate rays; reserve so casting never reallocates.
  const std::size_t per_frame = static_cast<std::size_t>(pattern_->rate_hz() / params.frame_rate_hz) + 64;
  for (LidarScan* f : {&building_, &done_}) {
    f->points_S.reserve(per_frame);
    f->time_s.reserve(per_frame);
  }
  for (LidarTruth* f : {&building_truth_, &done_truth_}) {
    f->hit_W.reserve(per_frame);
    f->obstacle.reserve(per_frame);
  }
}

MovingObstacle MovingObstacle::box(const Eigen::Vector3d& half_extents) {
  return {Primitive::box(Eigen::Vector3d::Zero(), half_extents, 0.0, -4), half_extents.norm(), {}, {}};
}

MovingObstacle MovingObstacle::cylinder(double r, double hh, int obstacle) {
  return {Primitive::cylinder(0.0, 0.0, -hh, hh, r, obstacle), std::hypot(r, hh), {}, {}};
}

namespace {
/// Cheap cull before the exact moving-obstacle test: does the ray pass within the obstacle's
/// bounding sphere (centre interpolated) before t_max? Most rays do not.
bool ray_near(const MovingObstacle& m, double s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) {
  const Eigen::Vector3d c = m.start.p + s * (m.end.p - m.start.p);
  const double r2 = m.bound_radius_m * m.bound_radius_m * 1.0001 + 1e-9;
  const Eigen::Vector3d oc = c - o;
  const double along = oc.dot(d);
  const double dist2 = oc.squaredNorm();
  if (dist2 <= r2) return true;
  if (along <= 0.0) return false;                    // behind the sensor
  if (along - std::sqrt(r2) >= t_max) return false;  // beyond the best hit
  return dist2 - along * along <= r2;
}
}  // namespace

void LidarSensor::record(double t, const Eigen::Vector3d& d_S, double inv_ce, const Eigen::Vector3d& o_W,
                         const Eigen::Vector3d& d_W, RayHit hit, std::span<const MovingObstacle> moving, double s) {
  for (const MovingObstacle& m : moving) {
    if (!ray_near(m, s, o_W, d_W, std::min(hit.t, params_.max_range_m))) continue;
    const Pose bp = interpolate(m.start, m.end, s);
    const Eigen::Vector3d o_b = bp.q.conjugate() * (o_W - bp.p), d_b = bp.q.conjugate() * d_W;
    double tb;
    if (ray_intersect(m.local, o_b, d_b, std::min(hit.t, params_.max_range_m), &tb)) hit = {tb, m.local.obstacle};
  }
  ++building_.rays;
  // Noise is drawn only for returns (and only the kinds configured): deterministic for a given
  // seed and geometry, and about 3x cheaper than drawing for every ray.
  if (!(hit.t < params_.max_range_m) || hit.t < params_.min_range_m) return;
  if (params_.dropout_probability > 0.0 && rng_.uniform() < params_.dropout_probability) return;
  Eigen::Vector3d d_meas = d_S;
  if (params_.angular_noise_sigma_deg > 0.0 && inv_ce > 0.0) {
    const double n_a = rng_.normal(), n_e = rng_.normal();
    // Perturb azimuth and elevation by small angles (first order, then renormalise).
    const double sig = deg2rad(params_.angular_noise_sigma_deg);
    const double ce = (d_S.x() * d_S.x() + d_S.y() * d_S.y()) * inv_ce;
    const Eigen::Vector3d e_az(-d_S.y() * inv_ce, d_S.x() * inv_ce, 0.0);
    const Eigen::Vector3d e_el(-d_S.z() * d_S.x() * inv_ce, -d_S.z() * d_S.y() * inv_ce, ce);
    // e_az, e_el and d_S are orthonormal, so |d_S + delta|^2 = 1 + eps exactly, and for
    // eps ~ 1e-5 the series 1 - eps/2 + 3 eps^2/8 is 1/sqrt(1 + eps) to double precision.
    const double a = sig * n_a, e = sig * n_e, eps = a * a + e * e;
    const double scale = eps < 1e-4 ? 1.0 - 0.5 * eps + 0.375 * eps * eps : 1.0 / std::sqrt(1.0 + eps);
    d_meas = (d_S + a * e_az + e * e_el) * scale;
  }
  const double r = params_.range_noise_sigma_m > 0.0 ? hit.t + params_.range_noise_sigma_m * rng_.normal() : hit.t;
  building_.points_S.push_back((r * d_meas).cast<float>());
  building_.time_s.push_back(static_cast<float>(t - frame_start_));
  if (params_.record_truth) {
    building_truth_.hit_W.push_back(o_W + hit.t * d_W);
    building_truth_.obstacle.push_back(hit.obstacle);
  }
}

void LidarSensor::close_frame() {
  building_.t_start = frame_start_;
  building_.t_end = static_cast<double>(frames_ + 1) / params_.frame_rate_hz;
  std::swap(building_, done_);
  std::swap(building_truth_, done_truth_);
  building_.clear();
  building_truth_.clear();
  frame_start_ = done_.t_end;  // from the frame count, so boundaries never drift
  ++frames_;
}

namespace {

/// One batch's rays: their times, poses interpolated between the step's two sensor poses, and
/// directions in W. Element-wise arithmetic only, so every vector level gives the same bits.
struct RayInterpolation {
  int n;
  double first_ray, rate, t0, h;
  double p0x, p0y, p0z, dpx, dpy, dpz;
  Quat4 qa4, dq4;
  double dq2;
  const double *sx, *sy, *sz;
  double *inv_ce, *t_ray, *s_ray;
  RayBatch* b;
};

CONISIM_SIMD_INLINE void interpolate_rays(const RayInterpolation& w) {
  const double *sx = w.sx, *sy = w.sy, *sz = w.sz;
  double *inv_ce = w.inv_ce, *t_ray = w.t_ray, *s_ray = w.s_ray;
  RayBatch& b = *w.b;
#pragma omp simd
  for (int i = 0; i < w.n; ++i) {
    const double ce = std::sqrt(sx[i] * sx[i] + sy[i] * sy[i]);  // cos(elevation), for the angular noise
    inv_ce[i] = ce > 1e-9 ? 1.0 / ce : 0.0;
    // Both integers and their sum are exact in a double (below 2^53): the value of
    // double(next_ray + i), written so the loop vectorises (SSE and AVX2 have no packed
    // int64 -> double conversion).
    const double t = (w.first_ray + static_cast<double>(i)) / w.rate;
    const double s = w.h > 0.0 ? (t - w.t0) / w.h : 0.0;
    t_ray[i] = t, s_ray[i] = s;
    b.ox[i] = w.p0x + s * w.dpx, b.oy[i] = w.p0y + s * w.dpy, b.oz[i] = w.p0z + s * w.dpz;
    const Quat4 q = nlerp(w.qa4, w.dq4, w.dq2, s);
    const double qx = q.x, qy = q.y, qz = q.z, qw = q.w;
    // v + 2 w (u x v) + 2 u x (u x v), u = (qx, qy, qz): the rotation Eigen's q * v computes.
    const double vx = sx[i], vy = sy[i], vz = sz[i];
    const double cx = 2.0 * (qy * vz - qz * vy), cy = 2.0 * (qz * vx - qx * vz), cz = 2.0 * (qx * vy - qy * vx);
    b.dx[i] = vx + qw * cx + (qy * cz - qz * cy);
    b.dy[i] = vy + qw * cy + (qz * cx - qx * cz);
    b.dz[i] = vz + qw * cz + (qx * cy - qy * cx);
  }
}
void interpolate_rays_baseline(const RayInterpolation& w) { interpolate_rays(w); }
CONISIM_TARGET_AVX2 void interpolate_rays_avx2(const RayInterpolation& w) { interpolate_rays(w); }
CONISIM_TARGET_AVX512 void interpolate_rays_avx512(const RayInterpolation& w) { interpolate_rays(w); }

}  // namespace

void LidarSensor::fire_batch(std::int64_t end, double t0, double h, const Pose& S0_W, const Pose& S1_W,
                             std::span<const MovingObstacle> moving) {
  RayBatch& b = *batch_;
  b.n = static_cast<int>(end - next_ray_);
  const double rate = pattern_->rate_hz();
  // interpolate(S0, S1, s) for every ray, on scalars so the loop vectorises.
  const Eigen::Vector3d p0 = S0_W.p, dp = S1_W.p - S0_W.p;
  const double sign = S0_W.q.dot(S1_W.q) < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector4d qa = S0_W.q.coeffs(), dq = sign * S1_W.q.coeffs() - qa;  // (x, y, z, w)
  const double dq2 = dq.squaredNorm();
  const Quat4 qa4 = quat4(qa), dq4 = quat4(dq);
  alignas(64) double t_ray[RayBatch::kCapacity], s_ray[RayBatch::kCapacity], sx[RayBatch::kCapacity],
      sy[RayBatch::kCapacity], sz[RayBatch::kCapacity], inv_ce[RayBatch::kCapacity];
  const std::size_t period = pattern_->size();
  const double first_ray = static_cast<double>(next_ray_);
  for (int i = 0; i < b.n; ++i) {
    const Eigen::Vector3d& d_S = pattern_->entry(pattern_pos_);
    if (++pattern_pos_ == period) pattern_pos_ = 0;
    sx[i] = d_S.x(), sy[i] = d_S.y(), sz[i] = d_S.z();
  }
  const RayInterpolation work{b.n, first_ray, rate, t0, h,  p0.x(), p0.y(), p0.z(), dp.x(), dp.y(), dp.z(),
                              qa4, dq4,       dq2,  sx, sy, sz,     inv_ce, t_ray,  s_ray,  &b};
  simd_variant<void (*)(const RayInterpolation&)>(simd_, interpolate_rays_baseline, interpolate_rays_avx2,
                                                  interpolate_rays_avx512)(work);
  tracer_.cast_batch(b, params_.max_range_m, hits_.data());
  for (int i = 0; i < b.n; ++i)
    record(t_ray[i], {sx[i], sy[i], sz[i]}, inv_ce[i], {b.ox[i], b.oy[i], b.oz[i]}, {b.dx[i], b.dy[i], b.dz[i]},
           hits_[i], moving, s_ray[i]);
  next_ray_ = end;
}

void LidarSensor::cast(double t0, double t1, const Pose& S0_W, const Pose& S1_W,
                       std::span<const MovingObstacle> moving) {
  if (!params_.enabled) return;
  const double rate = pattern_->rate_hz(), h = t1 - t0, period = 1.0 / params_.frame_rate_hz;
  auto in_step = [&](std::int64_t ray) { return static_cast<double>(ray) / rate < t1; };
  auto in_frame = [&](std::int64_t ray) { return static_cast<double>(ray) / rate < frame_start_ + period - 1e-12; };
  while (in_step(next_ray_)) {
    while (!in_frame(next_ray_)) close_frame();  // the ray belongs to the next frame
    // A batch: the rays of this step and frame, at most a batch's capacity.
    std::int64_t end = next_ray_ + 1;
    while (end - next_ray_ < RayBatch::kCapacity && in_step(end) && in_frame(end)) ++end;
    fire_batch(end, t0, h, S0_W, S1_W, moving);
  }
  while (t1 >= frame_start_ + period - 1e-12) close_frame();  // every ray of the frame has fired
}

}  // namespace conisim
