#pragma once
// The ZYX Euler-angle model, 12 states [position, velocity, body rates, roll, pitch, yaw]:
// translation by R(eta) of Eq. (B.13), Euler's equation (6) with drag -D w, and the kinematics
// eta_dot = W(eta)^-1 w from Eq. (B.14). Singular at pitch = +-90 degrees.
#include <cmath>
#include <limits>
#include <string_view>

#include "model/adjoint_products.hpp"
#include "model/airframe.hpp"
#include "model/attitude.hpp"
#include "model/rotational_dynamics.hpp"

namespace hexmpc::model {

class EulerModel : public SeparateAdjointProducts<EulerModel, 12> {
 public:
  static constexpr int nx = 12;
  static constexpr std::string_view name = "euler";
  using State = Eigen::Matrix<double, nx, 1>;
  static constexpr int kPosition = 0, kVelocity = 3, kRates = 6, kAttitude = 9;
  static constexpr bool kUnitQuaternionAttitude = false;  // ZYX angles (B.13)
  /// |cos(pitch)| below this is reported as singular.
  static constexpr double kSingularCosPitch = 1e-6;
  /// W(eta) of (B.14) loses rank at pitch +-90 degrees: a controller on this model names that
  /// cause when it fails near there (sim/cgmres_controller.hpp).
  static constexpr bool kSingularAtPitch90 = true;

  /// The plant's state (Eq. 1) as this model's: the same position, velocity and body rates, and
  /// the ZYX Euler angles of the quaternion (A.3).
  static State from_plant_state(const PlantState& xq) {
    State xe;
    xe.head<9>() = xq.head<9>();
    xe.segment<3>(kAttitude) = quaternion_to_euler(xq.segment<4>(9));
    return xe;
  }

  /// ModelSettings has nothing for this model: the Euler angles have no norm to restore, so
  /// quaternion_stabilisation is ignored (a recommended config flies either model unchanged).
  explicit EulerModel(const Airframe& airframe, const ModelSettings& = {})
      : inverse_mass_(1.0 / airframe.mass()), gravity_(airframe.gravity()), rotation_(airframe) {}

  /// The sines and cosines of the three angles: what f and the adjoint products both need at a
  /// state. The sweeps of C/GMRES form them once per grid point in the forward sweep (12a) and
  /// hand them to the backward one (ocp::Problem), since they are most of this model's cost.
  struct Kinematics {
    double cf, sf, ct, st, cp, sp;  // cos/sin of roll phi, pitch theta, yaw psi
    bool singular;                  // |cos(pitch)| < kSingularCosPitch
  };
  static Kinematics kinematics(const State& x) {
    Kinematics k;
    k.cf = std::cos(x[kAttitude]), k.sf = std::sin(x[kAttitude]);
    k.ct = std::cos(x[kAttitude + 1]), k.st = std::sin(x[kAttitude + 1]);
    k.cp = std::cos(x[kAttitude + 2]), k.sp = std::sin(x[kAttitude + 2]);
    k.singular = std::abs(k.ct) < kSingularCosPitch;
    return k;
  }

  // At a singular attitude each function fills its output with NaN and returns singular, so a
  // caller that ignores the status still cannot use a number that means nothing.
  ModelStatus f(const State& x, const Thrusts& u, State& dx) const { return f(x, u, kinematics(x), dx); }

  /// f with the kinematics of x given.
  EIGEN_ALWAYS_INLINE ModelStatus f(const State& x, const Thrusts& u, const Kinematics& k, State& dx) const {
    if (k.singular) return fill_nan(dx);
    const Vec3 w = x.segment<3>(kRates);
    const double cf = k.cf, sf = k.sf, ct = k.ct, st = k.st, cp = k.cp, sp = k.sp;
    const double a = u.sum() * inverse_mass_;
    dx.segment<3>(kPosition) = x.segment<3>(kVelocity);
    dx[kVelocity + 0] = a * (cf * st * cp + sf * sp);
    dx[kVelocity + 1] = a * (cf * st * sp - sf * cp);
    dx[kVelocity + 2] = a * cf * ct - gravity_;
    dx.segment<3>(kRates) = rotation_.rate_derivative(w, u);  // Euler's equation (6)
    const double s = sf * w[1] + cf * w[2];                   // W^-1 w, Eq. (B.14) inverted
    dx[kAttitude + 0] = w[0] + st / ct * s;
    dx[kAttitude + 1] = cf * w[1] - sf * w[2];
    dx[kAttitude + 2] = s / ct;
    return ModelStatus::ok;
  }

  /// fx = (df/dx)^T lambda and fu = (df/du)^T lambda in one pass.
  ModelStatus adjoint_products(const State& x, const Thrusts& u, const State& lambda, State& fx,
                               Thrusts& fu) const {
    return adjoint_products(x, u, kinematics(x), lambda, fx, fu);
  }

  /// The same with the kinematics of x given.
  EIGEN_ALWAYS_INLINE ModelStatus adjoint_products(const State& x, const Thrusts& u, const Kinematics& k,
                                                   const State& lambda, State& fx, Thrusts& fu) const {
    if (k.singular) {
      fill_nan(fu);
      return fill_nan(fx);
    }
    const Vec3 w = x.segment<3>(kRates);
    const double cf = k.cf, sf = k.sf, ct = k.ct, st = k.st, cp = k.cp, sp = k.sp;
    const double a = u.sum() * inverse_mass_;
    const Vec3 l_v = lambda.segment<3>(kVelocity);
    const Vec3 l_w = lambda.segment<3>(kRates);
    const Vec3 l_e = lambda.segment<3>(kAttitude);
    // (df/du)^T lambda: every rotor lifts along R(eta) e3 (B.13).
    const Vec3 b(cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct);
    fu = rotation_.thrust_adjoint(l_w);
    fu.array() += b.dot(l_v) * inverse_mass_;
    fx.segment<3>(kPosition).setZero();
    fx.segment<3>(kVelocity) = lambda.segment<3>(kPosition);
    // (d w_dot/dw)^T l_w (6) plus (W^-1)^T l_e from the kinematics (B.14).
    const double tt = st / ct, sec = 1.0 / ct;
    Vec3 rates = rotation_.rate_adjoint(w, l_w);
    rates[0] += l_e[0];
    rates[1] += sf * tt * l_e[0] + cf * l_e[1] + sf * sec * l_e[2];
    rates[2] += cf * tt * l_e[0] - sf * l_e[1] + cf * sec * l_e[2];
    fx.segment<3>(kRates) = rates;
    // Columns d(R e3)/d(phi, theta, psi) and d(W^-1 w)/d(phi, theta).
    const Vec3 b_phi(-sf * st * cp + cf * sp, -sf * st * sp - cf * cp, -sf * ct);
    const Vec3 b_theta(cf * ct * cp, cf * ct * sp, -cf * st);
    const Vec3 b_psi(-cf * st * sp + sf * cp, cf * st * cp + sf * sp, 0.0);
    const double s = sf * w[1] + cf * w[2];
    const double c = cf * w[1] - sf * w[2];
    const Vec3 e_phi(tt * c, -s, c * sec);
    const Vec3 e_theta(s * sec * sec, 0.0, s * tt * sec);
    fx[kAttitude + 0] = a * b_phi.dot(l_v) + e_phi.dot(l_e);
    fx[kAttitude + 1] = a * b_theta.dot(l_v) + e_theta.dot(l_e);
    fx[kAttitude + 2] = a * b_psi.dot(l_v);
    return ModelStatus::ok;
  }

 private:
  template <class V>
  static ModelStatus fill_nan(V& v) {
    v.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ModelStatus::singular;
  }
  double inverse_mass_, gravity_;
  RotationalDynamics rotation_;
};

}  // namespace hexmpc::model
