// The Fischer-Burmeister bound formulation (FischerBurmeisterBounds): the zero set of phi and its
// start-up guess on phi = 0. Its H_u and stage Jacobian against central finite differences are
// checked with every model by the derivative harness (tests/ocp/test_derivative_harness.cpp).
#include <gtest/gtest.h>

#include <random>

#include "model/quaternion_model.hpp"
#include "ocp/problem.hpp"

namespace hexmpc::ocp {
namespace {

using model::Airframe;
using model::QuaternionModel;
using model::RotorFailure;

using FbProblem = Problem<QuaternionModel, FischerBurmeisterBounds>;

FbProblem fb_problem(std::mt19937& rng, const RotorFailure& failure, double eps) {
  std::uniform_real_distribution<double> w(0.0, 30.0), u(-2.0, 2.0);
  CostWeights c;
  for (int i = 0; i < 13; ++i) c.state[i] = w(rng);
  for (int i = 0; i < 6; ++i) c.input[i] = w(rng) / 10;
  for (int i = 0; i < 6; ++i) c.dummy[i] = w(rng) / 1000;
  References r;
  for (int i = 0; i < 6; ++i) r.u_ref[i] = 3.0 + u(rng);
  const Airframe a;
  return FbProblem(QuaternionModel(a), ThrustBounds(a.u_min(), 12.0), failure, c, r,
                   FischerBurmeisterBounds(eps));
}

const RotorFailure kFailures[] = {RotorFailure(), RotorFailure::paper_case(1), RotorFailure::paper_case(4),
                                  RotorFailure::paper_case(7)};

TEST(OcpFischerBurmeister, ZeroSetIsThePositiveCentralPathOnly) {
  const double eps = 0.05;
  for (double a : {-3.0, -0.1, 1e-4, 0.05, 2.0}) {
    for (double b : {-3.0, -0.1, 1e-4, 0.05, 2.0}) {
      const double v = FischerBurmeister::at(a, b, eps).value;
      if (a <= 0.0 || b <= 0.0) {
        EXPECT_LT(v, 0.0) << a << " " << b;  // no mirror branch
      }
    }
  }
  EXPECT_NEAR(FischerBurmeister::at(0.5, eps * eps / 0.5, eps).value, 0.0, 1e-14);
}

TEST(OcpFischerBurmeister, InitialGuessIsInsideTheBoundsAndOnPhiZero) {
  std::mt19937 rng(53);
  for (int n = 0; n < 20; ++n) {
    const auto P = fb_problem(rng, kFailures[n % 4], 0.01);
    const int nw = P.working_count();
    const StageVector g = P.initial_stage_guess();
    for (int j = 0; j < nw; ++j) {
      EXPECT_GT(g[j], P.thrust_bounds().u_min());
      EXPECT_LT(g[j], P.thrust_bounds().u_max());
      EXPECT_NEAR(FischerBurmeister::at(g[nw + j], g[j] - P.thrust_bounds().u_min(), 0.01).value, 0.0, 1e-12);
      EXPECT_NEAR(FischerBurmeister::at(g[2 * nw + j], P.thrust_bounds().u_max() - g[j], 0.01).value, 0.0,
                  1e-12);
    }
  }
}

}  // namespace
}  // namespace hexmpc::ocp
