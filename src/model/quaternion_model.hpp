#pragma once
// The quaternion model f(x, u) of Eq. (8), 13 states, with the adjoint products the C/GMRES
// method needs: (df/dx)^T lambda and (df/du)^T lambda, fused in adjoint_products. Fixed sizes, no
// allocation.
#include <string_view>

#include "model/adjoint_products.hpp"
#include "model/airframe.hpp"
#include "model/attitude.hpp"
#include "model/rotational_dynamics.hpp"

namespace hexmpc::model {

class QuaternionModel : public SeparateAdjointProducts<QuaternionModel, 13> {
 public:
  static constexpr int nx = 13;
  static constexpr std::string_view name = "quaternion";
  using State = Eigen::Matrix<double, nx, 1>;
  // State layout (Eq. 1): position 0..2, velocity 3..5, body rates 6..8, quaternion 9..12.
  static constexpr int kPosition = 0, kVelocity = 3, kRates = 6, kAttitude = 9;
  /// The attitude is a unit quaternion (|q| = 1 is an invariant the prediction can lose).
  static constexpr bool kUnitQuaternionAttitude = true;

  /// The plant's state is this model's state.
  static const State& from_plant_state(const PlantState& x) { return x; }

  explicit QuaternionModel(const Airframe& airframe, const ModelSettings& settings = {})
      : inverse_mass_(1.0 / airframe.mass()),
        gravity_(airframe.gravity()),
        kappa_(settings.quaternion_stabilisation),
        rotation_(airframe) {}
  double quaternion_stabilisation() const { return kappa_; }

  /// x_dot = f(x, u), Eq. (8).
  EIGEN_ALWAYS_INLINE ModelStatus f(const State& x, const Thrusts& u, State& dx) const {
    const double q0 = x[kAttitude], q1 = x[kAttitude + 1], q2 = x[kAttitude + 2], q3 = x[kAttitude + 3];
    const Vec3 w = x.segment<3>(kRates);
    const double a = u.sum() * inverse_mass_;  // f_all / m
    dx.segment<3>(kPosition) = x.segment<3>(kVelocity);
    // Q(q) e3 f_all / m - g e3: the third column of Eq. (5).
    dx[kVelocity + 0] = a * (2.0 * (q0 * q2 + q1 * q3));
    dx[kVelocity + 1] = a * (2.0 * (q2 * q3 - q0 * q1));
    dx[kVelocity + 2] = a * (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) - gravity_;
    dx.segment<3>(kRates) = rotation_.rate_derivative(w, u);  // Euler's equation (6)
    // 1/2 q (x) [0, w], Eq. (7).
    dx[kAttitude + 0] = 0.5 * (-q1 * w[0] - q2 * w[1] - q3 * w[2]);
    dx[kAttitude + 1] = 0.5 * (q0 * w[0] + q2 * w[2] - q3 * w[1]);
    dx[kAttitude + 2] = 0.5 * (q0 * w[1] - q1 * w[2] + q3 * w[0]);
    dx[kAttitude + 3] = 0.5 * (q0 * w[2] + q1 * w[1] - q2 * w[0]);
    if (kappa_ != 0.0) {  // the norm-restoring term kappa (1 - |q|^2) q (ModelSettings)
      const double e = kappa_ * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3));
      dx[kAttitude + 0] += e * q0;
      dx[kAttitude + 1] += e * q1;
      dx[kAttitude + 2] += e * q2;
      dx[kAttitude + 3] += e * q3;
    }
    return ModelStatus::ok;
  }

  /// The adjoint products of the costate equation (12b) and of H_u (12d) in one pass, sharing
  /// every common term: fx = (df/dx)^T lambda, fu = (df/du)^T lambda.
  EIGEN_ALWAYS_INLINE ModelStatus adjoint_products(const State& x, const Thrusts& u, const State& lambda,
                                                   State& fx, Thrusts& fu) const {
    const double w0 = x[kRates], w1 = x[kRates + 1], w2 = x[kRates + 2];
    const double q0 = x[kAttitude], q1 = x[kAttitude + 1], q2 = x[kAttitude + 2], q3 = x[kAttitude + 3];
    const double lv0 = lambda[kVelocity], lv1 = lambda[kVelocity + 1], lv2 = lambda[kVelocity + 2];
    const double lq0 = lambda[kAttitude], lq1 = lambda[kAttitude + 1], lq2 = lambda[kAttitude + 2],
                 lq3 = lambda[kAttitude + 3];
    const Vec3 l_w = lambda.segment<3>(kRates);
    // (df_v/du)^T lambda: every rotor lifts along Q(q) e3 (third column of Eq. 5).
    const double lift = (2.0 * (q0 * q2 + q1 * q3) * lv0 + 2.0 * (q2 * q3 - q0 * q1) * lv1 +
                         (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * lv2) *
                        inverse_mass_;
    fu = rotation_.thrust_adjoint(l_w);
    fu.array() += lift;
    fx.segment<3>(kPosition).setZero();
    fx.segment<3>(kVelocity) = lambda.segment<3>(kPosition);
    // (d w_dot/dw)^T l_w (6) + 1/2 Xi(q)^T l_q, since q_dot = 1/2 Xi(q) w (Eq. 7).
    const Vec3 rates = rotation_.rate_adjoint(Vec3(w0, w1, w2), l_w);
    fx[kRates + 0] = rates[0] + 0.5 * (-q1 * lq0 + q0 * lq1 + q3 * lq2 - q2 * lq3);
    fx[kRates + 1] = rates[1] + 0.5 * (-q2 * lq0 - q3 * lq1 + q0 * lq2 + q1 * lq3);
    fx[kRates + 2] = rates[2] + 0.5 * (-q3 * lq0 + q2 * lq1 - q1 * lq2 + q0 * lq3);
    // d(Q e3)/dq, scaled by f_all / m, and d(1/2 Omega(w) q)/dq = 1/2 Omega(w) (skew, so ^T = -).
    const double c = 2.0 * u.sum() * inverse_mass_;
    fx[kAttitude + 0] = c * (q2 * lv0 - q1 * lv1 + q0 * lv2) + 0.5 * (w0 * lq1 + w1 * lq2 + w2 * lq3);
    fx[kAttitude + 1] = c * (q3 * lv0 - q0 * lv1 - q1 * lv2) - 0.5 * (w0 * lq0 + w2 * lq2 - w1 * lq3);
    fx[kAttitude + 2] = c * (q0 * lv0 + q3 * lv1 - q2 * lv2) - 0.5 * (w1 * lq0 - w2 * lq1 + w0 * lq3);
    fx[kAttitude + 3] = c * (q1 * lv0 + q2 * lv1 + q3 * lv2) - 0.5 * (w2 * lq0 + w1 * lq1 - w0 * lq2);
    if (kappa_ != 0.0) {
      // d/dq [kappa (1 - |q|^2) q] = kappa ((1 - |q|^2) I - 2 q q^T), symmetric.
      const double e = kappa_ * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3));
      const double d = 2.0 * kappa_ * (q0 * lq0 + q1 * lq1 + q2 * lq2 + q3 * lq3);
      fx[kAttitude + 0] += e * lq0 - d * q0;
      fx[kAttitude + 1] += e * lq1 - d * q1;
      fx[kAttitude + 2] += e * lq2 - d * q2;
      fx[kAttitude + 3] += e * lq3 - d * q3;
    }
    return ModelStatus::ok;
  }

 private:
  double inverse_mass_, gravity_;
  double kappa_;  // ModelSettings::quaternion_stabilisation
  RotationalDynamics rotation_;
};

}  // namespace hexmpc::model
