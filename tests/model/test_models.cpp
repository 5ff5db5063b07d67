#include <gtest/gtest.h>

#include <random>

#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "model/state_conversion.hpp"
#include "support/finite_difference.hpp"

namespace hexmpc::model {
namespace {

QuaternionModel::State random_quaternion_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  QuaternionModel::State x;
  for (int i = 0; i < 9; ++i) x[i] = u(rng);
  std::normal_distribution<double> n(0.0, 1.0);
  x.segment<4>(9) = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  return x;
}

Thrusts random_thrusts(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 12.0);
  Thrusts t;
  for (int i = 0; i < 6; ++i) t[i] = u(rng);
  return t;
}

TEST(QuaternionModel, HoverIsAnEquilibrium) {
  const Airframe a;
  const QuaternionModel m(a);
  QuaternionModel::State x = QuaternionModel::State::Zero(), dx;
  x[9] = 1.0;
  m.f(x, Thrusts::Constant(a.hover_thrust_six()), dx);
  EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-14);  // a few ulps of g
}

TEST(QuaternionModel, StateDerivativeMatchesEquation8) {
  const Airframe a;
  const QuaternionModel m(a);
  std::mt19937 rng(10);
  for (int n = 0; n < 20; ++n) {
    const auto x = random_quaternion_state(rng);
    const Thrusts u = random_thrusts(rng);
    QuaternionModel::State dx;
    m.f(x, u, dx);
    const Vec3 w = x.segment<3>(6);
    const Vec4 q = x.segment<4>(9);
    const Vec3 acc = rotation_matrix(q) * Vec3(0, 0, u.sum()) / a.mass() - Vec3(0, 0, a.gravity());
    const Vec3 wdot =
        -a.inertia_inverse() * (w.cross(a.inertia() * w) - a.thrust_to_torque() * u + a.drag() * w);
    const Vec4 qdot = 0.5 * omega_matrix(w) * q;
    EXPECT_LT((dx.segment<3>(0) - x.segment<3>(3)).norm(), 1e-15);
    EXPECT_LT((dx.segment<3>(3) - acc).norm(), 1e-12);
    EXPECT_LT((dx.segment<3>(6) - wdot).norm(), 1e-10);
    EXPECT_LT((dx.segment<4>(9) - qdot).norm(), 1e-13);
  }
}

// The norm-restoring term kappa (1 - |q|^2) q (ModelSettings::quaternion_stabilisation): its
// adjoint matches finite differences off the unit sphere, where it acts; on |q| = 1 it adds
// nothing to f; and it pulls |q| back towards 1 from either side.
TEST(QuaternionModel, NormStabilisationAdjointMatchesFiniteDifferencesAndVanishesOnTheSphere) {
  const Airframe a;
  ModelSettings settings;
  settings.quaternion_stabilisation = 20.0;
  const QuaternionModel m(a, settings), plain(a);
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> scale(0.5, 1.6);
  for (int trial = 0; trial < 50; ++trial) {
    auto x = random_quaternion_state(rng);
    const Thrusts u = random_thrusts(rng);
    QuaternionModel::State dx_unit, dx_plain;
    m.f(x, u, dx_unit);
    plain.f(x, u, dx_plain);
    EXPECT_LT((dx_unit - dx_plain).norm(), 1e-12) << "trial " << trial;  // |q| = 1: no change
    const double s = scale(rng);
    x.segment<4>(9) *= s;  // off the sphere
    QuaternionModel::State dx;
    m.f(x, u, dx);
    // d|q|^2/dt = 2 q . q_dot = 2 kappa (1 - |q|^2) |q|^2: towards 1
    const double rate = 2.0 * x.segment<4>(9).dot(dx.segment<4>(9));
    EXPECT_NEAR(rate, 2.0 * 20.0 * (1.0 - s * s) * s * s, 1e-9 * (1.0 + std::abs(rate)));
    QuaternionModel::State lambda;
    for (int i = 0; i < 13; ++i) lambda[i] = n(rng);
    auto g_x = [&](const QuaternionModel::State& xx) {
      QuaternionModel::State d;
      m.f(xx, u, d);
      return lambda.dot(d);
    };
    QuaternionModel::State fx;
    m.f_x_transpose(x, u, lambda, fx);
    EXPECT_LT(test::relative_error(fx, test::central_gradient<13>(g_x, x)), 1e-6) << "trial " << trial;
  }
}

TEST(EulerModel, AgreesWithQuaternionModelThroughConversion) {
  // At any regular attitude the two models describe the same motion: the Euler state's
  // derivative equals the derivative of the converted quaternion state's Euler angles.
  const Airframe a;
  const QuaternionModel mq(a);
  const EulerModel me(a);
  std::mt19937 rng(13);
  for (int n = 0; n < 50; ++n) {
    auto xq = random_quaternion_state(rng);
    const Vec3 eta = quaternion_to_euler(xq.segment<4>(9));
    if (std::abs(std::cos(eta[1])) < 0.1) continue;
    const Thrusts u = random_thrusts(rng);
    QuaternionModel::State dq = QuaternionModel::State::Zero();
    EulerModel::State de = EulerModel::State::Zero();
    mq.f(xq, u, dq);
    ASSERT_EQ(me.f(to_euler_state(xq), u, de), ModelStatus::ok);
    const double h = 1e-6;
    const Vec3 eta_dot = (quaternion_to_euler((xq.segment<4>(9) + h * dq.segment<4>(9)).normalized()) -
                          quaternion_to_euler((xq.segment<4>(9) - h * dq.segment<4>(9)).normalized())) /
                         (2 * h);
    EXPECT_LT((de.head<9>() - dq.head<9>()).norm(), 1e-10);
    EXPECT_LT((de.tail<3>() - eta_dot).norm(), 1e-6);
  }
}

TEST(EulerModel, ReportsSingularityAtNinetyDegreesPitch) {
  const Airframe a;
  const EulerModel m(a);
  EulerModel::State x = EulerModel::State::Zero(), dx = x, out = x;
  x[10] = 3.14159265358979323846 / 2;
  const Thrusts u = Thrusts::Constant(2.0);
  EXPECT_EQ(m.f(x, u, dx), ModelStatus::singular);
  EXPECT_EQ(m.f_x_transpose(x, u, x, out), ModelStatus::singular);
  Thrusts fu = Thrusts::Zero();
  EXPECT_EQ(m.f_u_transpose(x, u, x, fu), ModelStatus::singular);
  x[10] = 1.5;
  EXPECT_EQ(m.f(x, u, dx), ModelStatus::ok);
  EXPECT_TRUE(dx.allFinite());
}

}  // namespace
}  // namespace hexmpc::model
