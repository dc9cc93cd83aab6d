#include "conisim/planning/coni_oa.hpp"

#include <algorithm>
#include <cmath>

#include "conisim/core/simd.hpp"
#include "conisim/math/rotation.hpp"
#include "conisim/planning/factory.hpp"

namespace conisim {

namespace {
/// xi - xi_o, horizontal only for the planar field: the offset both Eq. 5 paths measure.
Eigen::Vector3d point_offset(const ConiOaParams& p, const Eigen::Vector3d& xi, const Eigen::Vector3f& q) {
  Eigen::Vector3d d = xi - q.cast<double>();
  if (p.planar) d.z() = 0.0;
  return d;
}
}  // namespace

Eigen::Vector3d reference_direction(const ConiOaParams& p, const Eigen::Vector3d& xi,
                                    std::span<const Eigen::Vector3f> points, double* raw_weight_sum,
                                    Eigen::Vector3d* centroid) {
  if (raw_weight_sum) *raw_weight_sum = 0.0;
  if (centroid) *centroid = xi;
  if (points.empty()) return Eigen::Vector3d::Zero();
  // D_o = |xi - xi_o| - R; when any D_o falls below the floor, all are shifted so the least equals
  // it (FOA's public code): points inside the robot sphere still push, with the largest weight.
  double d_min = std::numeric_limits<double>::infinity();
  auto offset = [&](const Eigen::Vector3f& q) { return point_offset(p, xi, q); };
  for (const auto& q : points) d_min = std::min(d_min, offset(q).norm() - p.robot_radius_m);
  const double shift = d_min < p.min_distance_m ? p.min_distance_m - d_min : 0.0;
  Eigen::Vector3d sum_dir = Eigen::Vector3d::Zero(), sum_point = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  for (const auto& q : points) {
    const Eigen::Vector3d diff = offset(q);
    const double dist = diff.norm();
    const double D = dist - p.robot_radius_m + shift;
    const double w = std::pow(p.d_scal_m / D, p.power_s);  // Eq. 7
    w_sum += w;
    if (dist > 0.0) sum_dir += w * diff / dist;
    if (centroid) sum_point += w * q.cast<double>();
  }
  // Eq. 6: normalise by min(sum, w_max) when that exceeds 1.
  if (raw_weight_sum) *raw_weight_sum = w_sum;
  if (centroid && w_sum > 0.0) *centroid = sum_point / w_sum;
  const double w_hat_sum = std::min(w_sum, p.w_max);
  return w_hat_sum > 1.0 ? Eigen::Vector3d(sum_dir / w_hat_sum) : sum_dir;
}

namespace {
/// Interleaved points (x, y, z, x, ...) minus the origin, rounded once to float, into three arrays:
/// element-wise, so the same bits at every vector width.
CONISIM_SIMD_INLINE void soa_body(const float* __restrict p, std::size_t n, double ox, double oy, double oz,
                                  float* __restrict x, float* __restrict y, float* __restrict z) {
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<float>(static_cast<double>(p[3 * i]) - ox);
    y[i] = static_cast<float>(static_cast<double>(p[3 * i + 1]) - oy);
    z[i] = static_cast<float>(static_cast<double>(p[3 * i + 2]) - oz);
  }
}
using SoaKernel = void (*)(const float*, std::size_t, double, double, double, float*, float*, float*);
void soa_baseline(const float* p, std::size_t n, double ox, double oy, double oz, float* x, float* y, float* z) {
  soa_body(p, n, ox, oy, oz, x, y, z);
}
CONISIM_TARGET_AVX2 void soa_avx2(const float* p, std::size_t n, double ox, double oy, double oz, float* x, float* y,
                                  float* z) {
  soa_body(p, n, ox, oy, oz, x, y, z);
}
CONISIM_TARGET_AVX512 void soa_avx512(const float* p, std::size_t n, double ox, double oy, double oz, float* x,
                                      float* y, float* z) {
  soa_body(p, n, ox, oy, oz, x, y, z);
}
}  // namespace

void PointsSoA::assign(std::span<const Eigen::Vector3f> points, const Eigen::Vector3d& o) {
  origin = o;
  source = points;
  count = points.size();
  // Padded with zeros to whole kLanes chunks: the kernel masks the padding by index.
  const std::size_t padded = (count + kLanes - 1) / kLanes * kLanes;
  x.resize(padded), y.resize(padded), z.resize(padded);
  near_blocks.reserve(count / kBlock + 1);
  block_dist_min.resize(count / kBlock + 1);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  if (count > 0)
    simd_variant<SoaKernel>(simd, soa_baseline, soa_avx2, soa_avx512)(points.data()->data(), count, o.x(), o.y(), o.z(),
                                                                      x.data(), y.data(), z.data());
  for (std::size_t i = count; i < padded; ++i) x[i] = y[i] = z[i] = 0.0f;
}

namespace {
constexpr float kNearD = 0.05f;  // below this D_o (m), a point's term is summed in double (floors up to 4.8 cm)
constexpr int kLanes = static_cast<int>(PointsSoA::kLanes);
constexpr int kBlock = static_cast<int>(PointsSoA::kBlock);

struct Sums {
  double w = 0.0, x = 0.0, y = 0.0, z = 0.0;
  double cx = 0.0, cy = 0.0, cz = 0.0;  // sums of w times the point (relative to the origin), with kCentroid
  float dist_min = std::numeric_limits<float>::infinity();  // the least float distance |xi - xi_o| (m)
};

/// What one pass over the points needs, in float: the UAV's position relative to the points'
/// origin, r_eff = R - shift (so D + shift = dist - r_eff), the near band's outer distance
/// near_dist = R + near_d and D_scal.
struct SumsInput {
  const float *x, *y, *z;
  int n;
  float xi_x, xi_y, xi_z, r_eff, near_dist, d_scal;
};

/// |xi - xi_o| in float, horizontal only for the planar field: the one expression both the kernel
/// and the exact near pass use, so they split the points alike.
template <bool kPlanar> CONISIM_SIMD_INLINE float float_distance(float dx, float dy, float dz) {
  float d2 = dx * dx + dy * dy;
  if constexpr (!kPlanar) d2 += dz * dz;
  return std::sqrt(d2);
}

/// The 16 lanes of one block, each widened to double, summed in one fixed tree.
CONISIM_SIMD_INLINE double lane_sum(const float* a) {
  double t[8];
  for (int j = 0; j < 8; ++j) t[j] = static_cast<double>(a[j]) + static_cast<double>(a[j + 8]);
  for (int j = 0; j < 4; ++j) t[j] += t[j + 4];
  return (t[0] + t[2]) + (t[1] + t[3]);
}

/// Sums of the first m (a multiple of kLanes) terms of each array: lane j of an array sums its
/// terms j, j + 16, j + 32, ... in float, then lane_sum. Element-wise, so the same bits at every
/// vector width; the arrays in one loop give independent chains of additions.
template <bool kZ, bool kCentroid>
CONISIM_SIMD_INLINE void block_sums(const float* __restrict tw, const float* __restrict tx, const float* __restrict ty,
                                    const float* __restrict tz, const float* __restrict tcx,
                                    const float* __restrict tcy, const float* __restrict tcz, int m, Sums& s) {
  alignas(64) float aw[kLanes] = {}, ax[kLanes] = {}, ay[kLanes] = {}, az[kLanes] = {};
  alignas(64) float acx[kLanes] = {}, acy[kLanes] = {}, acz[kLanes] = {};
  for (int c = 0; c < m; c += kLanes) {
#pragma omp simd
    for (int j = 0; j < kLanes; ++j) {
      aw[j] += tw[c + j], ax[j] += tx[c + j], ay[j] += ty[c + j];
      if constexpr (kZ) az[j] += tz[c + j];
      if constexpr (kCentroid) acx[j] += tcx[c + j], acy[j] += tcy[c + j], acz[j] += tcz[c + j];
    }
  }
  s.w += lane_sum(aw), s.x += lane_sum(ax), s.y += lane_sum(ay);
  if constexpr (kZ) s.z += lane_sum(az);
  if constexpr (kCentroid) s.cx += lane_sum(acx), s.cy += lane_sum(acy), s.cz += lane_sum(acz);
}

/// The terms of points [i0, i1) of a block into its term arrays, and their least distance. With
/// kTail, the chunk holding the block's end, whose points from m on are padding (terms 0).
template <bool kCentroid, bool kPlanar, bool kTail>
CONISIM_SIMD_INLINE float point_terms(const SumsInput& in, const float* px, const float* py, const float* pz, int i0,
                                      int i1, int m, float* tw, float* tx, float* ty, float* tz, float* tcx, float* tcy,
                                      float* tcz) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float dist_min = kInf;
#pragma omp simd reduction(min : dist_min)
  for (int i = i0; i < i1; ++i) {
    const float dx = in.xi_x - px[i], dy = in.xi_y - py[i];
    const float dz = kPlanar ? 0.0f : in.xi_z - pz[i];
    const float dist = float_distance<kPlanar>(dx, dy, dz);
    const bool in_range = !kTail || i < m;
    // Padding and near points (summed exactly elsewhere) add 0. A far point has
    // dist >= R + near_d > 0 and D + shift > near_d, so its t is finite.
    const bool far = in_range & !(dist < in.near_dist);
    const float t = in.d_scal / ((dist - in.r_eff) * dist);
    const float q = t * dist;  // D_scal / (D + shift)
    const float wd = q * t;    // w / dist
    const float w = far ? q * q : 0.0f;
    tw[i] = w;
    tx[i] = far ? wd * dx : 0.0f;
    ty[i] = far ? wd * dy : 0.0f;
    if constexpr (!kPlanar) tz[i] = far ? wd * dz : 0.0f;
    if constexpr (kCentroid) tcx[i] = w * px[i], tcy[i] = w * py[i], tcz[i] = w * pz[i];
    dist_min = std::min(dist_min, in_range ? dist : kInf);
  }
  return dist_min;
}

/// One pass over the points: sums of w = (D_scal / (D + shift))^2 over the far points and of
/// their weighted unit directions, and the least distance, per block of kBlock points in
/// block_dist_min (a block holds near points, left out of the sums, when its least distance is
/// below near_dist). kCentroid adds the weighted sums of the points themselves (coni_oa_dynamic's
/// weighted centroid); kPlanar measures horizontal offsets only (ConiOaParams::planar).
///
/// The order of every sum is fixed by the code, not by the vector width: each point's terms are
/// computed element-wise into a block's term arrays, lane j of a block then sums the terms j,
/// j + 16, j + 32, ... in float (block_sums), the 16 lanes are added in double in one tree, and
/// the blocks in double in order. So the SSE, AVX2 and AVX-512 builds of this body give the same
/// bits (conisim/core/simd.hpp). One division per point: t = D_scal / ((D + shift) dist) gives
/// both q = D_scal / (D + shift) = t dist and w / dist = q t. The index mask for the padding
/// costs only the last chunk of a block (a loop of its own).
template <bool kCentroid, bool kPlanar>
CONISIM_SIMD_INLINE Sums far_sums_body(const SumsInput& in, float* block_dist_min) {
  alignas(64) float tw[kBlock], tx[kBlock], ty[kBlock], tz[kBlock], tcx[kBlock], tcy[kBlock], tcz[kBlock];
  Sums s;
  for (int b0 = 0, b = 0; b0 < in.n; b0 += kBlock, ++b) {
    const int m = std::min(kBlock, in.n - b0);
    const int full = m / kLanes * kLanes;
    const int padded = (m + kLanes - 1) / kLanes * kLanes;  // PointsSoA pads to whole chunks
    const float* px = in.x + b0;
    const float* py = in.y + b0;
    const float* pz = in.z + b0;
    float dist_min = point_terms<kCentroid, kPlanar, false>(in, px, py, pz, 0, full, m, tw, tx, ty, tz, tcx, tcy, tcz);
    if (full < m)
      dist_min = std::min(dist_min, point_terms<kCentroid, kPlanar, true>(in, px, py, pz, full, padded, m, tw, tx, ty,
                                                                          tz, tcx, tcy, tcz));
    block_sums<!kPlanar, kCentroid>(tw, tx, ty, tz, tcx, tcy, tcz, padded, s);
    block_dist_min[b] = dist_min;
    s.dist_min = std::min(s.dist_min, dist_min);
  }
  return s;
}

using SumsKernel = Sums (*)(const SumsInput&, float*);
template <bool kCentroid, bool kPlanar> Sums far_sums_baseline(const SumsInput& in, float* bd) {
  return far_sums_body<kCentroid, kPlanar>(in, bd);
}
template <bool kCentroid, bool kPlanar> CONISIM_TARGET_AVX2 Sums far_sums_avx2(const SumsInput& in, float* bd) {
  return far_sums_body<kCentroid, kPlanar>(in, bd);
}
template <bool kCentroid, bool kPlanar> CONISIM_TARGET_AVX512 Sums far_sums_avx512(const SumsInput& in, float* bd) {
  return far_sums_body<kCentroid, kPlanar>(in, bd);
}
template <bool kCentroid, bool kPlanar> SumsKernel far_sums_kernel(SimdLevel level) {
  return simd_variant<SumsKernel>(level, far_sums_baseline<kCentroid, kPlanar>, far_sums_avx2<kCentroid, kPlanar>,
                                  far_sums_avx512<kCentroid, kPlanar>);
}

/// One pass of the kernel the points' SIMD level selects; with `near_blocks`, the first index of
/// every block holding near points is listed there, so the exact near pass visits only them.
template <bool kCentroid> Sums far_sums(PointsSoA& pts, const Eigen::Vector3f& xi, float r_eff, float near_dist,
                                        float d_scal, bool planar, std::vector<int>* near_blocks = nullptr) {
  const SumsInput in{pts.x.data(), pts.y.data(), pts.z.data(), static_cast<int>(pts.size()), xi.x(), xi.y(), xi.z(),
                     r_eff,        near_dist,    d_scal};
  float* block_dist_min = pts.block_dist_min.data();
  const Sums s = (planar ? far_sums_kernel<kCentroid, true>(pts.simd) : far_sums_kernel<kCentroid, false>(pts.simd))(
      in, block_dist_min);
  if (near_blocks)
    for (int b0 = 0, b = 0; b0 < in.n; b0 += kBlock, ++b)
      if (block_dist_min[b] < near_dist) near_blocks->push_back(b0);
  return s;
}
}  // namespace

namespace {
template <bool kCentroid> Eigen::Vector3d direction_simd(const ConiOaParams& p, const Eigen::Vector3d& xi,
                                                         PointsSoA& points, double* raw_weight_sum,
                                                         Eigen::Vector3d* centroid) {
  const float R = static_cast<float>(p.robot_radius_m), d_scal = static_cast<float>(p.d_scal_m);
  const Eigen::Vector3f xl = (xi - points.origin).cast<float>();
  auto offset = [&](const Eigen::Vector3f& q) { return point_offset(p, xi, q); };
  // The near band holds every point whose D_o could reach the floor (plus 1 mm), so a point
  // outside it can never set the shift.
  const float near_d = std::max(kNearD, static_cast<float>(p.min_distance_m + 2e-3));
  const float near_dist = R + near_d;
  points.near_blocks.clear();
  Sums s = far_sums<kCentroid>(points, xl, R, near_dist, d_scal, p.planar, &points.near_blocks);
  double shift = 0.0;
  if (!points.near_blocks.empty()) {
    // Exact floor and exact near terms, in double, from the original points. The exact least D_o
    // is only needed when the float one comes within 1 mm (far above float rounding here) of the
    // floor: otherwise the floor cannot apply. A point outside the near blocks has D_o >= near_d
    // (to float rounding, microns here), above the floor: when the least D_o is below the floor,
    // it is in a near block, so those blocks decide the shift exactly as all points would.
    const int n = static_cast<int>(points.size());
    if (s.dist_min - R < static_cast<float>(p.min_distance_m + 1e-3)) {
      double d_min = std::numeric_limits<double>::infinity();
      for (const int b0 : points.near_blocks)
        for (int i = b0; i < std::min(n, b0 + kBlock); ++i)
          d_min = std::min(d_min, offset(points.source[static_cast<std::size_t>(i)]).norm() - p.robot_radius_m);
      if (d_min < p.min_distance_m) {
        shift = p.min_distance_m - d_min;
        s = far_sums<kCentroid>(points, xl, R - static_cast<float>(shift), near_dist, d_scal, p.planar);
      }
    }
    for (const int b0 : points.near_blocks) {
      for (int i = b0; i < std::min(n, b0 + kBlock); ++i) {
        // The same near/far split as the float pass (the same float distance); summed exactly.
        const float dxf = xl.x() - points.x[i], dyf = xl.y() - points.y[i], dzf = xl.z() - points.z[i];
        const float dist_f = p.planar ? float_distance<true>(dxf, dyf, dzf) : float_distance<false>(dxf, dyf, dzf);
        if (!(dist_f < near_dist)) continue;
        const Eigen::Vector3f& q = points.source[static_cast<std::size_t>(i)];
        const Eigen::Vector3d diff = offset(q);
        const double dist = diff.norm();
        const double w = std::pow(p.d_scal_m / (dist - p.robot_radius_m + shift), 2.0);
        s.w += w;
        if (dist > 0.0) s.x += w * diff.x() / dist, s.y += w * diff.y() / dist, s.z += w * diff.z() / dist;
        if constexpr (kCentroid) {
          const Eigen::Vector3d c = q.cast<double>() - points.origin;
          s.cx += w * c.x(), s.cy += w * c.y(), s.cz += w * c.z();
        }
      }
    }
  }  // without near points every D_o exceeds near_d, so the floor cannot apply
  if (raw_weight_sum) *raw_weight_sum = s.w;
  if constexpr (kCentroid)
    if (s.w > 0.0) *centroid = points.origin + Eigen::Vector3d(s.cx, s.cy, s.cz) / s.w;
  const double w_hat_sum = std::min(s.w, p.w_max);
  const Eigen::Vector3d sum_dir(s.x, s.y, s.z);
  return w_hat_sum > 1.0 ? Eigen::Vector3d(sum_dir / w_hat_sum) : sum_dir;
}
}  // namespace

Eigen::Vector3d reference_direction_simd(const ConiOaParams& p, const Eigen::Vector3d& xi, PointsSoA& points,
                                         double* raw_weight_sum, Eigen::Vector3d* centroid) {
  if (raw_weight_sum) *raw_weight_sum = 0.0;
  if (centroid) *centroid = xi;
  if (points.size() == 0) return Eigen::Vector3d::Zero();
  return centroid ? direction_simd<true>(p, xi, points, raw_weight_sum, centroid)
                  : direction_simd<false>(p, xi, points, raw_weight_sum, nullptr);
}

Eigen::Vector3d escape_velocity(const ConiOaParams& p, const Eigen::Vector3d& r, double raw_weight_sum) {
  const double rn = r.norm();
  if (p.escape_speed_mps <= 0.0 || rn <= 0.0) return Eigen::Vector3d::Zero();
  const double fade = p.w_max > p.escape_onset
                          ? std::clamp((raw_weight_sum - p.escape_onset) / (p.w_max - p.escape_onset), 0.0, 1.0)
                          : (raw_weight_sum >= p.w_max ? 1.0 : 0.0);
  // |r| < 1 means the points' directions partly cancel (a corridor): the escape shrinks with it.
  return p.escape_speed_mps * fade / std::max(1.0, rn) * r;
}

Eigen::Matrix3d basis_matrix(const Eigen::Vector3d& r) {
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d rn = r.normalized();
  const Eigen::Vector3d w = rn.x() > 0.0 ? Eigen::Vector3d(rn + e1) : Eigen::Vector3d(rn - e1);  // never ~0
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity() - 2.0 * w * w.transpose() / w.squaredNorm();
  if (r.dot(E * e1) < 0.0) E = -E;  // Algorithm 1: align E e1 with r
  return E;
}

double lambda_r(double r_norm, bool flip) {
  const double l = r_norm < 2.0 ? std::cos(0.5 * kPi * r_norm) : -1.0;  // Eq. 8
  return flip ? -l : l;                                                 // Eq. 9
}

double lambda_t(double r_norm) {
  return r_norm < 1.0 ? 1.0 + std::sin(0.5 * kPi * r_norm) : 2.0 * std::sin(0.5 * kPi / r_norm);  // Eq. 10
}

Eigen::Matrix3d modulation_matrix(const ConiOaParams& p, const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  const double rn = r.norm();
  if (rn <= 0.0) return Eigen::Matrix3d::Identity();  // no points, or perfectly balanced: no modulation
  const double rv = r.dot(v);
  const double lr = lambda_r(rn, rv > 0.0 && rn > 1.0);
  const double lt = lambda_t(rn);
  // Eqs. 11-12: moving away from the virtual obstacle, blend both towards unmodulated.
  const double pw = std::min(1.0, 1.0 / rn);
  const double vn = v.norm();
  const double s = vn > 0.0 ? std::pow(std::max(0.0, rv / (rn * vn)), p.tail_power_c) : 0.0;
  const double sgn = s > 0.0 ? 1.0 : 0.0;
  const double lt_tilde = pw * s + (1.0 - pw * s) * lt;
  const double lr_tilde = sgn * pw * lt_tilde + (1.0 - sgn * pw) * lr;
  const Eigen::Matrix3d E = basis_matrix(r);
  return E * Eigen::Vector3d(lr_tilde, lt_tilde, lt_tilde).asDiagonal() * E.transpose();
}

Eigen::Vector3d approach_velocity(const Eigen::Vector3d& r, const Eigen::Vector3d& v_obs) {
  const double rn = r.norm();
  if (rn <= 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d n = r / rn;  // from the points towards the UAV
  return std::max(0.0, n.dot(v_obs)) * n;
}

Eigen::Vector3d bound_norm(const Eigen::Vector3d& x, double cap) {
  const double n = x.norm();
  return n >= cap ? Eigen::Vector3d(x / n * cap) : x;  // x / n first: bit-identical to the unit clip at cap 1
}

ConiOaParams effective_params(const ConiOaParams& p) {
  if (!p.paper_form) return p;
  ConiOaParams q = p;
  q.task_feedforward = false;
  q.escape_speed_mps = 0.0;
  q.planar = false;
  q.speed_cap_mps = 1.0;
  return q;
}

Eigen::Quaterniond reference_attitude(const ConiOaParams& p, const Eigen::Vector3d& a_ref, const Eigen::Vector3d& p_ref,
                                      const Eigen::Vector3d& v_ref, const Eigen::Matrix<double, 9, 1>& n) {
  const Eigen::Vector3d a_imu = n.segment<3>(0), omega = n.segment<3>(3), beta = n.segment<3>(6);
  // Eq. 15: t = a_ref - (-beta x p - 2 Omega x v - Omega x (Omega x p) - a_IMU).
  const Eigen::Vector3d t =
      a_ref + beta.cross(p_ref) + 2.0 * omega.cross(v_ref) + omega.cross(omega.cross(p_ref)) + a_imu;
  Eigen::Vector3d z = t.norm() > 1e-9 ? Eigen::Vector3d(t.normalized()) : Eigen::Vector3d::UnitZ();
  // Cone limit: the thrust axis keeps an elevation of at least theta_low above N's x-y plane.
  const double theta_low = deg2rad(p.theta_low_deg);
  const double horiz = std::hypot(z.x(), z.y());
  if (std::atan2(z.z(), horiz) < theta_low) {
    const double scale = horiz > 1e-12 ? std::cos(theta_low) / horiz : 0.0;
    z = Eigen::Vector3d(z.x() * scale, z.y() * scale, std::sin(theta_low));
    if (horiz <= 1e-12) z = Eigen::Vector3d(std::cos(theta_low), 0.0, std::sin(theta_low));
  }
  // Eq. 14-15 onward: x_C = N's x axis; z inside the cone keeps z x x_C away from zero.
  const Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d R;
  R << x, y, z;
  return Eigen::Quaterniond(R).normalized();
}

FramePrediction predict_frame(const Eigen::Vector3d& v_N, const Eigen::Vector3d& omega_N, double t) {
  // Closed form of exp of the twist (Omega t, v t): R by Rodrigues, p = V v t with V the left
  // Jacobian of SO(3); series below 1e-4 rad, where the closed form loses digits.
  const Eigen::Vector3d phi = omega_N * t;
  const double th = phi.norm();
  Eigen::Matrix3d K;
  K << 0.0, -phi.z(), phi.y(), phi.z(), 0.0, -phi.x(), -phi.y(), phi.x(), 0.0;
  const Eigen::Matrix3d K2 = K * K;
  double a, b, c;  // R = I + a K + b K^2, V = I + b K + c K^2
  if (th < 1e-4) {
    const double th2 = th * th;
    a = 1.0 - th2 / 6.0, b = 0.5 - th2 / 24.0, c = 1.0 / 6.0 - th2 / 120.0;
  } else {
    a = std::sin(th) / th, b = (1.0 - std::cos(th)) / (th * th), c = (th - std::sin(th)) / (th * th * th);
  }
  FramePrediction f;
  f.R = Eigen::Matrix3d::Identity() + a * K + b * K2;
  f.p = (Eigen::Matrix3d::Identity() + b * K + c * K2) * (v_N * t);
  return f;
}

PlanSummary ConiOaPlanner::plan(const PlannerInput& in, ReferenceTrajectory* out) {
  const Observation& obs = *in.observation;
  const std::span<const Eigen::Vector3f> pts(obs.points_N);
  const ConiOaParams& p = params_;
  // The vectorised kernel needs s = 2 (the paper's value); other powers take the double path.
  const bool simd = p.power_s == 2.0;
  if (simd) soa_.assign(pts, obs.x_hat.p_NB_N);
  auto direction = [&](const Eigen::Vector3d& xi, double* w_raw, Eigen::Vector3d* centroid) {
    return simd ? reference_direction_simd(p, xi, soa_, w_raw, centroid)
                : reference_direction(p, xi, pts, w_raw, centroid);
  };
  out->dt_s = p.dt_s;
  out->points.resize(static_cast<std::size_t>(p.horizon));
  if (!obs.x_hat.p_NB_N.allFinite() || !in.goal_N.allFinite() || !in.goal_v_N.allFinite())
    return {PlanStatus::invalid_input, "non-finite position or goal"};

  // coni_oa_dynamic: N's twist from the UGV (odometry for v_N; the gyro or the odometry for Omega),
  // held over the horizon. Before the first odometry sample, v_N = 0.
  const DynamicFieldParams* dyn = dynamic_ ? &*dynamic_ : nullptr;
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero(), omega_N = Eigen::Vector3d::Zero();
  double frame_age_s = 0.0;  // from the LiDAR frame's end to now: the cloud has moved since (s)
  if (dyn) {
    if (obs.odom.valid) v_N = Eigen::Vector3d(obs.odom.v_x_mps, obs.odom.v_y_mps, 0.0);
    omega_N = dyn->omega_source == OmegaSource::imu
                  ? Eigen::Vector3d(obs.n_hat.segment<3>(3))
                  : Eigen::Vector3d(0.0, 0.0, obs.odom.valid ? obs.odom.omega_z_radps : 0.0);
    if (!v_N.allFinite() || !omega_N.allFinite()) return {PlanStatus::invalid_input, "non-finite UGV twist"};
    if (dyn->predict_cloud_motion && obs.frame_seq > 0) frame_age_s = std::max(0.0, obs.t_s - obs.points_time_s);
  }
  // r and the raw weight sum at xi, a point in N t seconds after now; for coni_oa_dynamic also
  // v_obs, the Eq. 7-weighted mean velocity of the points, i.e. the static-point velocity at their
  // weighted centroid (the field is affine in the point). With predict_cloud_motion, the cloud is
  // where N's twist carries it by then: the query goes back to the frame's N, r comes forward.
  auto field = [&](const Eigen::Vector3d& xi, double t, double* w_raw, Eigen::Vector3d* v_obs) -> Eigen::Vector3d {
    if (!dyn) return direction(xi, w_raw, nullptr);
    const FramePrediction f =
        dyn->predict_cloud_motion ? predict_frame(v_N, omega_N, frame_age_s + t) : FramePrediction{};
    Eigen::Vector3d c;
    const Eigen::Vector3d r0 = direction(f.R * xi + f.p, w_raw, &c);
    *v_obs = static_point_velocity(v_N, omega_N, f.R.transpose() * (c - f.p));
    return f.R.transpose() * r0;
  };
  // Eq. 13, with conisim's two optional terms: the task's velocity and the escape along r.
  const double ff = p.task_feedforward ? 1.0 : 0.0;
  const double cap = dyn && dyn->speed_cap_mps > 0.0 ? dyn->speed_cap_mps : p.speed_cap_mps;
  auto initial_velocity = [&](const Eigen::Vector3d& xi, const Eigen::Vector3d& r, double w_raw,
                              const Eigen::Vector3d& goal, const Eigen::Vector3d& goal_v) {
    return bound_norm(ff * goal_v - p.k_p * (xi - goal) + escape_velocity(p, r, w_raw), cap);
  };
  // M v_init (Eq. 4); coni_oa_dynamic: M (v_init - v_obs) + v_obs, the moving-obstacle form of
  // the modulation (Khansari-Zadeh and Billard, Auton. Robots 32, 2012, Sec. 4; Huber, Billard
  // and Slotine, RA-L 4(2), 2019), with the tail effect judged on the relative velocity.
  auto modulated = [&](const Eigen::Vector3d& r, const Eigen::Vector3d& v_init, const Eigen::Vector3d& v_obs) {
    if (!dyn) return Eigen::Vector3d(modulation_matrix(p, r, v_init) * v_init);
    const Eigen::Vector3d v_o = dyn->velocity_part == VelocityPart::full ? v_obs : approach_velocity(r, v_obs);
    const Eigen::Vector3d v_rel = v_init - v_o;
    const Eigen::Vector3d v = modulation_matrix(p, r, v_rel) * v_rel + v_o;
    return dyn->max_speed_mps > 0.0 ? bound_norm(v, dyn->max_speed_mps) : v;
  };

  // Algorithm 2; the goal of step i is the task trajectory's point at that step's time.
  double w_raw = 0.0;
  Eigen::Vector3d v_obs = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_last = obs.x_hat.p_NB_N;
  Eigen::Vector3d r = field(p_last, 0.0, &w_raw, &v_obs);
  Eigen::Vector3d v_init = initial_velocity(p_last, r, w_raw, in.goal_N, in.goal_v_N);
  Eigen::Vector3d v_last = modulated(r, v_init, v_obs);
  Eigen::Quaterniond q_prev = obs.x_hat.q_NB;
  bool any_modulation = false;
  for (int i = 0; i < p.horizon; ++i) {
    const Eigen::Vector3d p_ref = p_last + v_last * p.dt_s;
    const bool on_task = static_cast<std::size_t>(i) < in.task_N.size();
    const Eigen::Vector3d goal = on_task ? in.task_N[static_cast<std::size_t>(i)].p_NB_N : in.goal_N;
    const Eigen::Vector3d goal_v = on_task ? in.task_N[static_cast<std::size_t>(i)].v_NB_N : in.goal_v_N;
    r = field(p_ref, (i + 1) * p.dt_s, &w_raw, &v_obs);
    v_init = initial_velocity(p_ref, r, w_raw, goal, goal_v);
    any_modulation = any_modulation || r.norm() > 0.0;
    const Eigen::Vector3d v_ref = modulated(r, v_init, v_obs);
    const Eigen::Vector3d a_ref = (v_ref - v_last) / p.dt_s;  // Eq. 14
    Eigen::Quaterniond q_ref =
        dynamics_aware_ ? reference_attitude(p, a_ref, p_ref, v_ref, obs.n_hat) : Eigen::Quaterniond::Identity();
    if (q_ref.dot(q_prev) < 0.0) q_ref.coeffs() = -q_ref.coeffs();  // sign continuity along the trajectory
    ReferencePoint& rp = out->points[static_cast<std::size_t>(i)];
    rp.t_s = (i + 1) * p.dt_s;
    rp.p_NB_N = p_ref;
    rp.v_NB_N = v_ref;
    rp.q_NB = q_ref;
    rp.u = Eigen::Vector4d(in.gravity_mps2, 0.0, 0.0, 0.0);  // conservative hover input (paper)
    q_prev = q_ref;
    p_last = p_ref;
    v_last = v_ref;
  }
  if (!any_modulation) return {PlanStatus::unmodulated, "no obstacle points: the trajectory is the unmodulated field"};
  return {PlanStatus::ok, ""};
}

namespace {
ReferenceParams coni_oa_grid(const PlannerConfig& c) {
  const auto& p = c.params<ConiOaParams>("coni_oa");
  return {p.horizon, p.dt_s, p.theta_low_deg};
}
}  // namespace

CONISIM_REGISTER_PLANNERS(coni_oa) {
  r.section<ConiOaParams>("coni_oa");
  r.section<DynamicFieldParams>("coni_oa_dynamic");
  PlannerEntry e;
  e.grid = &coni_oa_grid;
  e.grid_section = "coni_oa";
  e.sections = {"coni_oa"};
  e.name = "coni_oa";
  e.summary = "the paper's planner: Eqs. 5-15, Algorithms 1-2 (docs/coni_oa.md)";
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<ConiOaPlanner>(c.params<ConiOaParams>("coni_oa"), true);
  };
  r.add(e);
  e.name = "foa_pointmass";
  e.summary = "coni_oa's field integrated as a point mass with a level attitude (Eq. 4; an ablation of Eq. 15)";
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<ConiOaPlanner>(c.params<ConiOaParams>("coni_oa"), false);
  };
  r.add(e);
  e.name = "coni_oa_dynamic";
  e.summary = "beyond the paper: CoNi-OA on the velocity relative to the obstacles (docs/coni_oa_dynamic.md)";
  e.sections = {"coni_oa", "coni_oa_dynamic"};
  e.make = [](const PlannerConfig& c) -> std::unique_ptr<LocalPlanner> {
    return std::make_unique<ConiOaPlanner>(c.params<ConiOaParams>("coni_oa"), true,
                                           c.params<DynamicFieldParams>("coni_oa_dynamic"));
  };
  r.add(e);
}

}  // namespace conisim
