#include <gtest/gtest.h>

#include <cmath>

#include "model/euler_model.hpp"
#include "model/state_conversion.hpp"
#include "sim/closed_loop.hpp"
#include "sim/open_loop.hpp"
#include "sim/plant.hpp"
#include "support/plant_states.hpp"
#include "support/finite_difference.hpp"

namespace hexmpc::sim {
namespace {

using State = CvodePlant::State;

using test::level_at_rest;

/// Runs a constant command through CVODE, sample by sample, returning the final state.
State run_plant(const model::Airframe& a, const State& x0, const Thrusts& u, double duration, double dt,
                IntegratorSettings s = {}) {
  CvodePlant plant(a, s, 0.0, x0);
  const long n = std::lround(duration / dt);
  for (long k = 1; k <= n; ++k) plant.advance(k * dt, u);
  return plant.state();
}

TEST(Plant, HoverHoldsTheStateForTenSeconds) {
  const model::Airframe a;
  const State x = run_plant(a, level_at_rest(), Thrusts::Constant(a.hover_thrust_six()), 10.0, 1e-3);
  EXPECT_LT((x - level_at_rest()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Plant, FreeFallFollowsHalfGTSquared) {
  const model::Airframe a;
  CvodePlant plant(a, {}, 0.0, level_at_rest());
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * 1e-3;
    plant.advance(t, Thrusts::Zero());
    if (k % 500 == 0) {
      EXPECT_NEAR(plant.state()[2], -0.5 * a.gravity() * t * t, 1e-9) << "t = " << t;
      EXPECT_NEAR(plant.state()[5], -a.gravity() * t, 1e-9) << "t = " << t;
    }
  }
  EXPECT_LT(plant.state().head<2>().norm(), 1e-12);
}

TEST(Plant, YawSpinUpReachesTorqueOverGamma) {
  // Principal axes (no products of inertia), so a pure yaw torque spins only about body z:
  // Izz w3' = tau_z - gamma w3, w3(t) = tau_z / gamma (1 - exp(-gamma t / Izz)).
  model::AirframeParameters p;
  p.inertia = Eigen::Vector3d(0.0366, 0.0327, 0.0187).asDiagonal();
  const model::Airframe a(p);
  // Rotors 1, 3, 5 (120 degrees apart, same spin) carry the weight: no roll or pitch torque.
  const double f = a.mass() * a.gravity() / 3.0;
  Thrusts u;
  u << f, 0, f, 0, f, 0;
  const double tau_z = 3 * p.rotor_coefficient * f, gamma = p.drag_coefficient, Izz = 0.0187;
  CvodePlant plant(a, {}, 0.0, level_at_rest());
  for (int k = 1; k <= 30000; ++k) {
    const double t = k * 1e-3;
    plant.advance(t, u);
    if (k % 5000 == 0) {
      const double expected = tau_z / gamma * (1 - std::exp(-gamma * t / Izz));
      EXPECT_NEAR(plant.state()[8], expected, 1e-8) << "t = " << t;
    }
  }
  EXPECT_NEAR(plant.state()[8], tau_z / gamma, 1e-6 * tau_z / gamma);  // 30 s = 16 time constants
  EXPECT_LT(plant.state().segment<2>(6).norm(), 1e-9);
  EXPECT_LT(plant.state().segment<2>(3).norm(), 1e-12);  // no horizontal force at all
  // The weight is carried exactly while |q| = 1; at 25 rad/s for 30 s CVODE's rtol = 1e-10 lets
  // |q|^2 drift by ~1e-8, which tilts the lift balance by g (|q|^2 - 1): vz stays within that.
  const double norm_drift = std::abs(plant.state().segment<4>(9).squaredNorm() - 1.0);
  EXPECT_LT(std::abs(plant.state()[5]), a.gravity() * 30.0 * norm_drift + 1e-9);
  EXPECT_LT(norm_drift, 1e-7);
}

TEST(Plant, QuaternionNormStaysOneWhileTumbling) {
  // A torque-free tumble (hover thrusts, body rates [3, -2, 5] rad/s about non-principal axes).
  const model::Airframe a;
  State x0 = level_at_rest();
  x0.segment<3>(6) << 3.0, -2.0, 5.0;
  CvodePlant plant(a, {}, 0.0, x0);
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  double worst = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    plant.advance(k * 1e-3, u);
    worst = std::max(worst, std::abs(plant.state().segment<4>(9).norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT((plant.state().segment<3>(6) - x0.segment<3>(6)).norm(), 0.5);  // the rates precess: a real tumble
}

TEST(Plant, MatchesFineRk4UnderZeroOrderHold) {
  const model::Airframe a;
  const model::QuaternionModel m(a);
  State x0 = level_at_rest();
  x0.segment<3>(3) << 1, 0, -2;
  x0.segment<3>(6) << 0, 2, 0;
  x0.segment<4>(9) = Vec4(0.697, 0, 0.717, 0).normalized();
  // A different held input every sample, as a controller would give; RK4 with 20 substeps per
  // sample is exact to ~1e-15 here. CVODE restarts at every jump, so its local errors (relative,
  // rtol) add up over the 1000 samples: the bound is ~1000 rtol, and it shrinks with rtol.
  for (const double rtol : {1e-10, 1e-12}) {
    IntegratorSettings s;
    s.rtol = rtol;
    CvodePlant plant(a, s, 0.0, x0);
    State x_rk4 = x0;
    for (int k = 0; k < 1000; ++k) {
      Thrusts u;
      for (int i = 0; i < 6; ++i) u[i] = 2.5 + 2.0 * std::sin(0.01 * k * (i + 1) + i);
      plant.advance((k + 1) * 1e-3, u);
      x_rk4 = rk4_advance(m, x_rk4, u, 1e-3, 20);
    }
    EXPECT_LT(test::relative_error(plant.state(), x_rk4), 1000 * rtol) << "rtol " << rtol;
    EXPECT_GT(plant.reinitialisations(), 900);
    // steps() counts over the whole run: at least one step per sample (it counted only the steps
    // since the last reinitialisation, a handful, before issue 16's fix).
    EXPECT_GE(plant.steps(), 1000) << "rtol " << rtol;
  }
}

TEST(Plant, BdfAgreesWithAdams) {
  const model::Airframe a;
  State x0 = level_at_rest();
  x0.segment<3>(6) << 1.0, -0.5, 2.0;
  Thrusts u;
  u << 3, 2, 3, 2.5, 2, 3;
  IntegratorSettings bdf;
  bdf.method = IntegratorMethod::bdf;
  const State xa = run_plant(a, x0, u, 2.0, 1e-3);
  const State xb = run_plant(a, x0, u, 2.0, 1e-3, bdf);
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Plant, EulerModelGivesTheSameTrajectory) {
  // Far from pitch 90 degrees the two attitude models describe the same motion.
  const model::Airframe a;
  const model::EulerModel me(a);
  State x0 = level_at_rest();
  x0.segment<3>(3) << 0.5, -0.3, 1.0;
  x0.segment<3>(6) << 0.4, -0.6, 1.5;
  x0.segment<4>(9) = model::euler_to_quaternion(Vec3(0.3, -0.2, 0.5));
  Thrusts u;
  u << 3.0, 2.4, 2.9, 2.6, 2.7, 2.5;
  const State xq = run_plant(a, x0, u, 1.0, 1e-3);
  // RK4 on the Euler model, 1e-5 s steps.
  model::EulerModel::State xe = model::to_euler_state(x0), k1, k2, k3, k4;
  const double h = 1e-5;
  for (int i = 0; i < 100000; ++i) {
    ASSERT_EQ(me.f(xe, u, k1), model::ModelStatus::ok);
    me.f(xe + 0.5 * h * k1, u, k2);
    me.f(xe + 0.5 * h * k2, u, k3);
    me.f(xe + h * k3, u, k4);
    xe += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const model::EulerModel::State xq_as_euler = model::to_euler_state(xq);
  EXPECT_LT((xe.head<9>() - xq_as_euler.head<9>()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((xe.tail<3>() - xq_as_euler.tail<3>()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(std::abs(xe[11] - 0.5), 0.1);  // the attitude really moved
}

TEST(Plant, ReportsCvodeFailuresClearly) {
  const model::Airframe a;
  State x0 = level_at_rest();
  x0.segment<3>(6) << 3.0, -2.0, 5.0;
  IntegratorSettings s;
  s.max_steps = 2;
  CvodePlant plant(a, s, 0.0, x0);
  try {
    plant.advance(0.5, Thrusts::Constant(2.0));
    FAIL() << "expected an IntegratorError";
  } catch (const IntegratorError& e) {
    EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
}

TEST(Plant, NonFiniteStateIsAnIntegratorError) {
  const model::Airframe a;
  State x0 = level_at_rest();
  x0[3] = std::numeric_limits<double>::quiet_NaN();
  CvodePlant plant(a, {}, 0.0, x0);
  EXPECT_THROW(plant.advance(1e-3, Thrusts::Constant(2.0)), IntegratorError);
}

}  // namespace
}  // namespace hexmpc::sim
