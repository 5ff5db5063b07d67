#pragma once
// Quaternion and ZYX Euler-angle maths of Sec. 2.1 and Appendix A. Quaternions are scalar first,
// Hamilton product (ij = k, Eq. A.2), and map body to inertial vectors.
#include <algorithm>
#include <cmath>

#include "model/types.hpp"

namespace hexmpc::model {

/// Hamilton product a (x) b.
inline Vec4 quaternion_product(const Vec4& a, const Vec4& b) {
  return Vec4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

/// q* of Eq. (A.3).
inline Vec4 quaternion_conjugate(const Vec4& q) { return Vec4(q[0], -q[1], -q[2], -q[3]); }

/// Quaternion error q_e = q_ref* (x) q of Eq. (A.7).
inline Vec4 quaternion_error(const Vec4& q_ref, const Vec4& q) {
  return quaternion_product(quaternion_conjugate(q_ref), q);
}

/// Q(q) of Eq. (5): body-to-inertial rotation matrix of a unit quaternion.
inline Mat3 rotation_matrix(const Vec4& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  Mat3 Q;
  Q << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q0 * q2 + q1 * q3),
      2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
      2 * (q1 * q3 - q0 * q2), 2 * (q0 * q1 + q2 * q3), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  return Q;
}

/// Q(q) e3: the body z axis in the inertial frame (third column of Eq. 5).
inline Vec3 body_z_axis(const Vec4& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  return Vec3(2 * (q0 * q2 + q1 * q3), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3);
}

/// Omega(w) of Eq. (7), so that q_dot = 1/2 Omega(w) q = 1/2 q (x) [0, w].
inline Eigen::Matrix4d omega_matrix(const Vec3& w) {
  Eigen::Matrix4d O;
  O << 0, -w[0], -w[1], -w[2],  //
      w[0], 0, w[2], -w[1],     //
      w[1], -w[2], 0, w[0],     //
      w[2], w[1], -w[0], 0;
  return O;
}

/// Xi(q) with q (x) [0, w] = Xi(q) w, i.e. d(Omega(w) q)/dw.
inline Eigen::Matrix<double, 4, 3> quaternion_rate_matrix(const Vec4& q) {
  Eigen::Matrix<double, 4, 3> X;
  X << -q[1], -q[2], -q[3],  //
      q[0], -q[3], q[2],     //
      q[3], q[0], -q[1],     //
      -q[2], q[1], q[0];
  return X;
}

/// Skew matrix [a]x with [a]x b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return S;
}

/// ZYX Euler angles (roll phi, pitch theta, yaw psi) of a unit quaternion, Eqs. (A.8)-(A.10) with
/// atan2. The arcsine argument is clamped to [-1, 1] against rounding.
inline Vec3 quaternion_to_euler(const Vec4& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const double phi = std::atan2(2 * (q0 * q1 + q2 * q3), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3);
  const double s = std::clamp(-2 * (q1 * q3 - q0 * q2), -1.0, 1.0);
  const double theta = std::asin(s);
  const double psi = std::atan2(2 * (q1 * q2 + q0 * q3), q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3);
  return Vec3(phi, theta, psi);
}

/// Unit quaternion of ZYX Euler angles, q = q_z(psi) (x) q_y(theta) (x) q_x(phi), so that
/// rotation_matrix(q) equals R of Eq. (B.13).
inline Vec4 euler_to_quaternion(const Vec3& eta) {
  const double cr = std::cos(eta[0] / 2), sr = std::sin(eta[0] / 2);
  const double cp = std::cos(eta[1] / 2), sp = std::sin(eta[1] / 2);
  const double cy = std::cos(eta[2] / 2), sy = std::sin(eta[2] / 2);
  return Vec4(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
              cr * cp * sy - sr * sp * cy);
}

/// R of Eq. (B.13): the ZYX rotation matrix R_psi R_theta R_phi.
inline Mat3 euler_rotation_matrix(const Vec3& eta) {
  const double cf = std::cos(eta[0]), sf = std::sin(eta[0]);
  const double ct = std::cos(eta[1]), st = std::sin(eta[1]);
  const double cp = std::cos(eta[2]), sp = std::sin(eta[2]);
  Mat3 R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

/// W(eta) of Eq. (B.14): body rates w = W(eta) eta_dot.
inline Mat3 euler_rate_matrix(const Vec3& eta) {
  const double cf = std::cos(eta[0]), sf = std::sin(eta[0]);
  const double ct = std::cos(eta[1]), st = std::sin(eta[1]);
  Mat3 W;
  W << 1, 0, -st, 0, cf, ct * sf, 0, -sf, ct * cf;
  return W;
}

/// Angle of the body z axis from the inertial vertical [rad].
inline double tilt_angle(const Vec4& q) {
  return std::acos(std::clamp(body_z_axis(q)[2] / q.squaredNorm(), -1.0, 1.0));
}

}  // namespace hexmpc::model
