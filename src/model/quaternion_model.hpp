#pragma once
// The quaternion model f(x, u) of Eq. (8), 13 states, with the adjoint products the C/GMRES
// method needs: (df/dx)^T lambda and (df/du)^T lambda. Fixed sizes, no allocation.
#include <string_view>

#include "model/airframe.hpp"
#include "model/attitude.hpp"

namespace hexmpc::model {

class QuaternionModel {
 public:
  static constexpr int nx = 13;
  static constexpr std::string_view name = "quaternion";
  using State = Eigen::Matrix<double, nx, 1>;
  // State layout (Eq. 1): position 0..2, velocity 3..5, body rates 6..8, quaternion 9..12.
  static constexpr int kPosition = 0, kVelocity = 3, kRates = 6, kAttitude = 9;

  explicit QuaternionModel(const Airframe& airframe)
      : mass_(airframe.mass()),
        gravity_(airframe.gravity()),
        inertia_(airframe.inertia()),
        inertia_inverse_(airframe.inertia_inverse()),
        torque_per_thrust_(airframe.inertia_inverse() * airframe.thrust_to_torque()),
        drag_(airframe.drag()) {}

  /// x_dot = f(x, u), Eq. (8).
  ModelStatus f(const State& x, const Thrusts& u, State& dx) const {
    const Vec3 w = x.segment<3>(kRates);
    const Vec4 q = x.segment<4>(kAttitude);
    const double f_all = u.sum();
    dx.segment<3>(kPosition) = x.segment<3>(kVelocity);
    dx.segment<3>(kVelocity) = body_z_axis(q) * (f_all / mass_);
    dx[kVelocity + 2] -= gravity_;
    dx.segment<3>(kRates) =
        torque_per_thrust_ * u - inertia_inverse_ * (w.cross(inertia_ * w) + drag_ * w);
    dx.segment<4>(kAttitude) = 0.5 * quaternion_product(q, Vec4(0.0, w[0], w[1], w[2]));
    return ModelStatus::ok;
  }

  /// out = (df/dx)^T lambda.
  ModelStatus f_x_transpose(const State& x, const Thrusts& u, const State& lambda, State& out) const {
    const Vec3 w = x.segment<3>(kRates);
    const Vec4 q = x.segment<4>(kAttitude);
    const Vec3 l_v = lambda.segment<3>(kVelocity);
    const Vec3 l_w = lambda.segment<3>(kRates);
    const Vec4 l_q = lambda.segment<4>(kAttitude);
    const double c = 2.0 * u.sum() / mass_;
    out.segment<3>(kPosition).setZero();
    out.segment<3>(kVelocity) = lambda.segment<3>(kPosition);
    // d(w_dot)/dw = I^-1 (-D - [w]x I + [I w]x) from Euler's equation (6).
    const Mat3 J_w = inertia_inverse_ * (skew(inertia_ * w) - skew(w) * inertia_ - drag_);
    out.segment<3>(kRates) = J_w.transpose() * l_w + 0.5 * quaternion_rate_matrix(q).transpose() * l_q;
    // d(Q e3)/dq, scaled by f_all / m, and d(1/2 Omega(w) q)/dq = 1/2 Omega(w) (skew, so ^T = -).
    Vec4 dq;
    dq[0] = c * (q[2] * l_v[0] - q[1] * l_v[1] + q[0] * l_v[2]);
    dq[1] = c * (q[3] * l_v[0] - q[0] * l_v[1] - q[1] * l_v[2]);
    dq[2] = c * (q[0] * l_v[0] + q[3] * l_v[1] - q[2] * l_v[2]);
    dq[3] = c * (q[1] * l_v[0] + q[2] * l_v[1] + q[3] * l_v[2]);
    out.segment<4>(kAttitude) = dq - 0.5 * omega_matrix(w) * l_q;
    return ModelStatus::ok;
  }

  /// out = (df/du)^T lambda.
  ModelStatus f_u_transpose(const State& x, const Thrusts& /*u*/, const State& lambda, Thrusts& out) const {
    const Vec4 q = x.segment<4>(kAttitude);
    const double lift = body_z_axis(q).dot(lambda.segment<3>(kVelocity)) / mass_;
    out = torque_per_thrust_.transpose() * lambda.segment<3>(kRates);
    out.array() += lift;
    return ModelStatus::ok;
  }

 private:
  double mass_, gravity_;
  Mat3 inertia_, inertia_inverse_;
  ThrustToTorque torque_per_thrust_;  // I^-1 T
  Mat3 drag_;
};

}  // namespace hexmpc::model
