#pragma once
// Rotations and quaternions. Conventions (used everywhere in conisim):
//  - Hamilton quaternions stored w first: q = [w, x, y, z]; q_AB rotates vectors from B to A,
//    v_A = q_AB (x) [0, v_B] (x) q_AB^-1, and q_AC = q_AB (x) q_BC.
//  - R_AB is the matching rotation matrix, v_A = R_AB v_B.
//  - Angular velocities are expressed in the moving frame (omega_B for body B).
// The templated helpers work on Eigen 4-vectors so the same code serves double and autodiff scalars.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace conisim {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vec4 = Eigen::Matrix<S, 4, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Mat4 = Eigen::Matrix<S, 4, 4>;

/// [v]_x such that skew(a) * b = a x b.
template <class S> Mat3<S> skew(const Vec3<S>& v) {
  Mat3<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

/// Hamilton product a (x) b, both stored [w, x, y, z].
template <class S> Vec4<S> quat_mul(const Vec4<S>& a, const Vec4<S>& b) {
  return Vec4<S>(
      a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

/// Left-multiplication matrix: quat_mul(a, b) = quat_left(a) * b.
template <class S> Mat4<S> quat_left(const Vec4<S>& a) {
  Mat4<S> m;
  m << a[0], -a[1], -a[2], -a[3],  //
      a[1], a[0], -a[3], a[2],     //
      a[2], a[3], a[0], -a[1],     //
      a[3], -a[2], a[1], a[0];
  return m;
}

/// Right-multiplication matrix: quat_mul(a, b) = quat_right(b) * a.
template <class S> Mat4<S> quat_right(const Vec4<S>& b) {
  Mat4<S> m;
  m << b[0], -b[1], -b[2], -b[3],  //
      b[1], b[0], b[3], -b[2],     //
      b[2], -b[3], b[0], b[1],     //
      b[3], b[2], -b[1], b[0];
  return m;
}

template <class S> Vec4<S> quat_conj(const Vec4<S>& q) { return Vec4<S>(q[0], -q[1], -q[2], -q[3]); }

/// Pure quaternion [0, v].
template <class S> Vec4<S> quat_pure(const Vec3<S>& v) { return Vec4<S>(S(0), v.x(), v.y(), v.z()); }

/// Rotation matrix of a unit quaternion (no normalisation: the caller keeps q unit).
template <class S> Mat3<S> quat_to_matrix(const Vec4<S>& q) {
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3<S> r;
  r << w * w + x * x - y * y - z * z, S(2) * (x * y - w * z), S(2) * (x * z + w * y),  //
      S(2) * (x * y + w * z), w * w - x * x + y * y - z * z, S(2) * (y * z - w * x),   //
      S(2) * (x * z - w * y), S(2) * (y * z + w * x), w * w - x * x - y * y + z * z;
  return r;
}

/// Third column of quat_to_matrix(q): the body z axis in the parent frame.
template <class S> Vec3<S> quat_z_axis(const Vec4<S>& q) {
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  return Vec3<S>(S(2) * (x * z + w * y), S(2) * (y * z - w * x), w * w - x * x - y * y + z * z);
}

inline Vec4<double> to_wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Eigen::Quaterniond from_wxyz(const Vec4<double>& q) { return {q[0], q[1], q[2], q[3]}; }

/// Intrinsic Z-Y-X (yaw, pitch, roll) Euler angles to a quaternion, angles in rad.
inline Eigen::Quaterniond quat_from_rpy(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

/// Rotation vector (axis * angle, rad) to a unit quaternion; exact for small angles too.
inline Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * rotvec.x(), 0.5 * rotvec.y(), 0.5 * rotvec.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotvec / angle));
}

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace conisim
