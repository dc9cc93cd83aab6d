#pragma once
// A rigid pose (position and attitude) and its interpolation within one physics step, shared by
// the LiDAR (rays fired along the sensor's path) and perception (deskewing by the estimate).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace conisim {

struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// Normalised lerp of unit quaternions qa + s dq (coefficients x, y, z, w; dq2 = |dq|^2), on
/// scalars so that the batched pose loop vectorises. For unit ends |q|^2 = 1 - s (1 - s) dq2:
/// within a physics step dq2 ~ 1e-5, where the first-order inverse is exact to 1e-10; larger steps
/// normalise exactly.
struct Quat4 {
  double x, y, z, w;
};
inline Quat4 nlerp(const Quat4& qa, const Quat4& dq, double dq2, double s) {
  Quat4 q{qa.x + s * dq.x, qa.y + s * dq.y, qa.z + s * dq.z, qa.w + s * dq.w};
  const double k = s * (1.0 - s) * dq2;
  const double scale =
      k < 1e-6 ? 1.0 + 0.5 * k + 0.375 * k * k : 1.0 / std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return {q.x * scale, q.y * scale, q.z * scale, q.w * scale};
}
inline Quat4 quat4(const Eigen::Vector4d& c) { return {c[0], c[1], c[2], c[3]}; }

/// Linear interpolation of positions and normalised linear interpolation of rotations (exact to
/// second order over one physics step).
inline Pose interpolate(const Pose& a, const Pose& b, double s) {
  Pose p;
  p.p = a.p + s * (b.p - a.p);
  const double sign = a.q.dot(b.q) < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector4d qa = a.q.coeffs(), dq = sign * b.q.coeffs() - qa;
  const Quat4 q = nlerp(quat4(qa), quat4(dq), dq.squaredNorm(), s);
  p.q.coeffs() << q.x, q.y, q.z, q.w;
  return p;
}

}  // namespace conisim
