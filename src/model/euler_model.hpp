#pragma once
// The ZYX Euler-angle model, 12 states [position, velocity, body rates, roll, pitch, yaw]:
// translation by R(eta) of Eq. (B.13), Euler's equation (6) with drag -D w, and the kinematics
// eta_dot = W(eta)^-1 w from Eq. (B.14). Singular at pitch = +-90 degrees.
#include <cmath>
#include <limits>
#include <string_view>

#include "model/airframe.hpp"
#include "model/attitude.hpp"

namespace hexmpc::model {

class EulerModel {
 public:
  static constexpr int nx = 12;
  static constexpr std::string_view name = "euler";
  using State = Eigen::Matrix<double, nx, 1>;
  static constexpr int kPosition = 0, kVelocity = 3, kRates = 6, kAttitude = 9;
  /// |cos(pitch)| below this is reported as singular.
  static constexpr double kSingularCosPitch = 1e-6;

  explicit EulerModel(const Airframe& airframe)
      : mass_(airframe.mass()),
        gravity_(airframe.gravity()),
        inertia_(airframe.inertia()),
        inertia_inverse_(airframe.inertia_inverse()),
        torque_per_thrust_(airframe.inertia_inverse() * airframe.thrust_to_torque()),
        drag_(airframe.drag()) {}

  static bool is_singular(const State& x) { return std::abs(std::cos(x[kAttitude + 1])) < kSingularCosPitch; }

  // At a singular attitude each function fills its output with NaN and returns singular, so a
  // caller that ignores the status still cannot use a number that means nothing.
  ModelStatus f(const State& x, const Thrusts& u, State& dx) const {
    if (is_singular(x)) return fill_nan(dx);
    const Vec3 w = x.segment<3>(kRates);
    const double cf = std::cos(x[kAttitude]), sf = std::sin(x[kAttitude]);
    const double ct = std::cos(x[kAttitude + 1]), st = std::sin(x[kAttitude + 1]);
    const double cp = std::cos(x[kAttitude + 2]), sp = std::sin(x[kAttitude + 2]);
    const double a = u.sum() / mass_;
    dx.segment<3>(kPosition) = x.segment<3>(kVelocity);
    dx[kVelocity + 0] = a * (cf * st * cp + sf * sp);
    dx[kVelocity + 1] = a * (cf * st * sp - sf * cp);
    dx[kVelocity + 2] = a * cf * ct - gravity_;
    dx.segment<3>(kRates) =
        torque_per_thrust_ * u - inertia_inverse_ * (w.cross(inertia_ * w) + drag_ * w);
    const double s = sf * w[1] + cf * w[2];  // W^-1 w, Eq. (B.14) inverted
    dx[kAttitude + 0] = w[0] + st / ct * s;
    dx[kAttitude + 1] = cf * w[1] - sf * w[2];
    dx[kAttitude + 2] = s / ct;
    return ModelStatus::ok;
  }

  ModelStatus f_x_transpose(const State& x, const Thrusts& u, const State& lambda, State& out) const {
    if (is_singular(x)) return fill_nan(out);
    const Vec3 w = x.segment<3>(kRates);
    const double cf = std::cos(x[kAttitude]), sf = std::sin(x[kAttitude]);
    const double ct = std::cos(x[kAttitude + 1]), st = std::sin(x[kAttitude + 1]);
    const double cp = std::cos(x[kAttitude + 2]), sp = std::sin(x[kAttitude + 2]);
    const double a = u.sum() / mass_;
    const Vec3 l_v = lambda.segment<3>(kVelocity);
    const Vec3 l_w = lambda.segment<3>(kRates);
    const Vec3 l_e = lambda.segment<3>(kAttitude);
    out.segment<3>(kPosition).setZero();
    out.segment<3>(kVelocity) = lambda.segment<3>(kPosition);
    Mat3 W_inv;
    W_inv << 1, sf * st / ct, cf * st / ct, 0, cf, -sf, 0, sf / ct, cf / ct;
    const Mat3 J_w = inertia_inverse_ * (skew(inertia_ * w) - skew(w) * inertia_ - drag_);
    out.segment<3>(kRates) = J_w.transpose() * l_w + W_inv.transpose() * l_e;
    // Columns d(R e3)/d(phi, theta, psi) and d(W^-1 w)/d(phi, theta).
    const Vec3 b_phi(-sf * st * cp + cf * sp, -sf * st * sp - cf * cp, -sf * ct);
    const Vec3 b_theta(cf * ct * cp, cf * ct * sp, -cf * st);
    const Vec3 b_psi(-cf * st * sp + sf * cp, cf * st * cp + sf * sp, 0.0);
    const double s = sf * w[1] + cf * w[2];
    const double c = cf * w[1] - sf * w[2];
    const Vec3 e_phi(st / ct * c, -s, c / ct);
    const Vec3 e_theta(s / (ct * ct), 0.0, s * st / (ct * ct));
    out[kAttitude + 0] = a * b_phi.dot(l_v) + e_phi.dot(l_e);
    out[kAttitude + 1] = a * b_theta.dot(l_v) + e_theta.dot(l_e);
    out[kAttitude + 2] = a * b_psi.dot(l_v);
    return ModelStatus::ok;
  }

  ModelStatus f_u_transpose(const State& x, const Thrusts& /*u*/, const State& lambda, Thrusts& out) const {
    if (is_singular(x)) return fill_nan(out);
    const double cf = std::cos(x[kAttitude]), sf = std::sin(x[kAttitude]);
    const double ct = std::cos(x[kAttitude + 1]), st = std::sin(x[kAttitude + 1]);
    const double cp = std::cos(x[kAttitude + 2]), sp = std::sin(x[kAttitude + 2]);
    const Vec3 b(cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct);
    out = torque_per_thrust_.transpose() * lambda.segment<3>(kRates);
    out.array() += b.dot(lambda.segment<3>(kVelocity)) / mass_;
    return ModelStatus::ok;
  }

 private:
  template <class V>
  static ModelStatus fill_nan(V& v) {
    v.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ModelStatus::singular;
  }
  double mass_, gravity_;
  Mat3 inertia_, inertia_inverse_;
  ThrustToTorque torque_per_thrust_;
  Mat3 drag_;
};

}  // namespace hexmpc::model
