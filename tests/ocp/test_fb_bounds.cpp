// The Fischer-Burmeister bound formulation (FischerBurmeisterBounds): its analytic
// H_u and stage Jacobian against central finite differences, and its start-up guess on phi = 0.
#include <gtest/gtest.h>

#include <random>

#include "model/quaternion_model.hpp"
#include "ocp/problem.hpp"
#include "support/finite_difference.hpp"
#include "support/random_ocp.hpp"
#include "support/stage_jacobian_check.hpp"

namespace hexmpc::ocp {
namespace {

using model::Airframe;
using model::QuaternionModel;
using model::RotorFailure;
using State = QuaternionModel::State;

constexpr double kTolerance = 1e-6;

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
  return FbProblem(QuaternionModel(a), ThrustBounds(a.u_min(), 12.0), failure, c, r, FischerBurmeisterBounds(eps));
}

State random_state(std::mt19937& rng) { return test::random_state<QuaternionModel>(rng); }

Eigen::VectorXd random_stage(int nw, std::mt19937& rng) { return test::random_fb_stage(nw, rng); }

/// H = L + lambda^T f + nu_lo^T (u_min - u) + nu_hi^T (u - u_max).
double hamiltonian(const FbProblem& P, const State& x, const State& lambda, const Eigen::VectorXd& s,
                   const StageReference& p) {
  State dx;
  P.dynamics(x, s, dx);
  const int nw = P.working_count();
  double h = P.stage_cost(x, s, p) + lambda.dot(dx);
  for (int j = 0; j < nw; ++j) {
    h += s[nw + j] * (P.thrust_bounds().u_min() - s[j]) + s[2 * nw + j] * (s[j] - P.thrust_bounds().u_max());
  }
  return h;
}

const RotorFailure kFailures[] = {RotorFailure(), RotorFailure::paper_case(1), RotorFailure::paper_case(4),
                                  RotorFailure::paper_case(7)};

TEST(OcpFischerBurmeister, HamiltonianUMatchesFiniteDifferences) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> l(-2.0, 2.0);
  for (int n = 0; n < 200; ++n) {
    const auto P = fb_problem(rng, kFailures[n % 4], 0.01 + 0.1 * (n % 5));
    const int nw = P.working_count();
    const State x = random_state(rng);
    State lambda;
    for (int i = 0; i < 13; ++i) lambda[i] = l(rng);
    const Eigen::VectorXd stage = random_stage(nw, rng);
    const StageReference p = P.parameter(0.5);
    Eigen::VectorXd hu(2 * nw);
    P.hamiltonian_u(x, lambda, stage, p, hu);
    const Eigen::VectorXd fd = test::central_gradient_n(
        [&](const Eigen::VectorXd& v) {
          Eigen::VectorXd s = stage;
          s.head(2 * nw) = v;
          return hamiltonian(P, x, lambda, s, p);
        },
        Eigen::VectorXd(stage.head(2 * nw)));
    EXPECT_LT(test::relative_error(hu, fd), kTolerance) << "sample " << n;
    // F's first block is dH/du; its last block is dH/dnu_hi's complementarity partner.
    Eigen::VectorXd F(3 * nw);
    P.optimality_stage(x, lambda, stage, p, F);
    EXPECT_LT(test::relative_error(Eigen::VectorXd(F.head(nw)), Eigen::VectorXd(fd.head(nw))), kTolerance);
  }
}

TEST(OcpFischerBurmeister, StageJacobianMatchesFiniteDifferencesOfTheResidual) {
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> l(-2.0, 2.0);
  for (int n = 0; n < 100; ++n) {
    const auto P = fb_problem(rng, kFailures[n % 4], 0.01 + 0.1 * (n % 5));
    const State x = random_state(rng);
    State lambda;
    for (int i = 0; i < 13; ++i) lambda[i] = l(rng);
    const Eigen::VectorXd stage = random_stage(P.working_count(), rng);
    const StageReference p = P.parameter(0.0);
    test::expect_stage_jacobian_matches_finite_differences(P, x, lambda, stage, p, kTolerance, n);
  }
}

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
      EXPECT_NEAR(FischerBurmeister::at(g[2 * nw + j], P.thrust_bounds().u_max() - g[j], 0.01).value, 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace hexmpc::ocp
