#pragma once
// Euler's equation (6) with the rotor torques and the yaw drag of (3) and (8),
//   I w_dot = T u - w x (I w) - D w,   D = diag(0, 0, gamma),
// solved for w_dot, and its adjoint products, shared by both attitude models (the rotational
// dynamics do not depend on how the attitude is described). Every constant matrix is formed once:
//   w_dot = T' u - g(w) - gamma w3 d,   T' = I^-1 T,  d = I^-1 e3,
// where g(w) = I^-1 (w x I w) is a quadratic form per component, written with the six products
// w_a w_b; its Jacobian is linear in w. Scalar code on fixed sizes, no allocation.
#include <array>

#include "model/airframe.hpp"
#include "model/types.hpp"

namespace hexmpc::model {

class RotationalDynamics {
 public:
  explicit RotationalDynamics(const Airframe& airframe)
      : torque_per_thrust_(airframe.inertia_inverse() * airframe.thrust_to_torque()),
        torque_per_thrust_transpose_(torque_per_thrust_.transpose()),
        gamma_(airframe.drag_coefficient()),
        drag_direction_(airframe.inertia_inverse().col(2)) {
    // H_k(a, b) = sum_m Iinv(k, m) sum_c eps(m, a, c) I(c, b), so g_k(w) = sum_ab H_k(a, b) w_a w_b.
    const Mat3& I = airframe.inertia();
    const Mat3& Iinv = airframe.inertia_inverse();
    auto eps = [](int m, int a, int c) -> double {
      if (m == a || a == c || m == c) return 0.0;
      return ((a - m + 3) % 3 == 1) ? 1.0 : -1.0;  // +1 for cyclic (m, a, c)
    };
    for (int k = 0; k < 3; ++k) {
      Mat3 H = Mat3::Zero();
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          for (int m = 0; m < 3; ++m) {
            for (int c = 0; c < 3; ++c) H(a, b) += Iinv(k, m) * eps(m, a, c) * I(c, b);
          }
        }
      }
      // With S = H + H^T, g_k = 1/2 w^T S w and dg_k/dw = S w. Stored: the coefficients of
      // [w0^2, w1^2, w2^2, w0 w1, w0 w2, w1 w2] in g_k, i.e. [S00/2, S11/2, S22/2, S01, S02, S12].
      const Mat3 S = H + H.transpose();
      gyro_[k] = {0.5 * S(0, 0), 0.5 * S(1, 1), 0.5 * S(2, 2), S(0, 1), S(0, 2), S(1, 2)};
    }
  }

  /// w_dot of Euler's equation (6).
  EIGEN_ALWAYS_INLINE Vec3 rate_derivative(const Vec3& w, const Thrusts& u) const {
    Vec3 w_dot;
    w_dot.noalias() = torque_per_thrust_ * u;
    const double p00 = w[0] * w[0], p11 = w[1] * w[1], p22 = w[2] * w[2];
    const double p01 = w[0] * w[1], p02 = w[0] * w[2], p12 = w[1] * w[2];
    const double drag = gamma_ * w[2];
    for (int k = 0; k < 3; ++k) {
      const auto& c = gyro_[k];
      // g_k(w), summed as a tree: the costate and state sweeps wait on this chain.
      const double g = ((c[0] * p00 + c[1] * p11) + (c[2] * p22 + c[3] * p01)) + (c[4] * p02 + c[5] * p12);
      w_dot[k] -= g + drag * drag_direction_[k];
    }
    return w_dot;
  }

  /// (d w_dot / d w)^T l = -(sum_k l_k S_k) w - gamma (d . l) e3, with S_k symmetric.
  EIGEN_ALWAYS_INLINE Vec3 rate_adjoint(const Vec3& w, const Vec3& l) const {
    // M = sum_k l_k S_k in the stored form [M00/2, M11/2, M22/2, M01, M02, M12].
    double m[6];
    for (int e = 0; e < 6; ++e) m[e] = (l[0] * gyro_[0][e] + l[1] * gyro_[1][e]) + l[2] * gyro_[2][e];
    const double m00 = 2.0 * m[0], m11 = 2.0 * m[1], m22 = 2.0 * m[2];
    Vec3 out;
    out[0] = -((m00 * w[0] + m[3] * w[1]) + m[4] * w[2]);
    out[1] = -((m[3] * w[0] + m11 * w[1]) + m[5] * w[2]);
    out[2] = -((m[4] * w[0] + m[5] * w[1]) + m22 * w[2]) - gamma_ * drag_direction_.dot(l);
    return out;
  }

  /// (d w_dot / d u)^T l = (I^-1 T)^T l.
  EIGEN_ALWAYS_INLINE Thrusts thrust_adjoint(const Vec3& l) const {
    // T'^T l, summed in the order Eigen's product sums it (the traces are bit-identical): GCC 12
    // kept the product's kernel out of line in the sweeps (2% of a residual in perf).
    Thrusts out;
    for (int i = 0; i < kRotorCount; ++i) {
      out[i] = torque_per_thrust_transpose_(i, 0) * l[0] + torque_per_thrust_transpose_(i, 1) * l[1] +
               torque_per_thrust_transpose_(i, 2) * l[2];
    }
    return out;
  }

 private:
  ThrustToTorque torque_per_thrust_;  // T' = I^-1 T
  Eigen::Matrix<double, kRotorCount, 3> torque_per_thrust_transpose_;
  double gamma_;                                 // D = diag(0, 0, gamma) of (3)
  Vec3 drag_direction_;                          // d = I^-1 e3
  std::array<std::array<double, 6>, 3> gyro_{};  // g_k's coefficients, see the constructor
};

}  // namespace hexmpc::model
