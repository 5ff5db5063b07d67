// The solver's sweeps (CgmresSolver's F, built from Problem::prediction_stage and the fused
// Problem::optimality_stage_and_costate) against F assembled from the separately tested pieces:
// (12a) with Problem::dynamics, (12c) with terminal_cost_x, (12b) with hamiltonian_x and
// (12d, 12e) with optimality_stage, for both attitude models and both bound formulations.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "ocp/problem.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/random_ocp.hpp"

namespace hexmpc::solver {
namespace {

using model::Airframe;
using model::EulerModel;
using model::QuaternionModel;
using model::RotorFailure;

template <class Problem>
Eigen::VectorXd reference_residual(const Problem& P, const SolverSettings& s, double T,
                                   const typename Problem::State& x0, const Eigen::VectorXd& U, double t) {
  using State = typename Problem::State;
  const int N = s.N, m = P.stage_dimension();
  const double dtau = T / N;
  std::vector<State> xs(N + 1);
  xs[0] = x0;
  for (int i = 0; i < N; ++i) {  // (12a)
    State dx;
    P.dynamics(xs[i], U.segment(i * m, m), dx);
    xs[i + 1] = xs[i] + dtau * dx;
  }
  Eigen::VectorXd F(N * m);
  State lambda;
  P.terminal_cost_x(xs[N], P.parameter(t + N * dtau), lambda);  // (12c)
  for (int i = N - 1; i >= 0; --i) {
    const auto p = P.parameter(t + i * dtau);
    Eigen::VectorXd Fi(m);
    P.optimality_stage(xs[i], lambda, U.segment(i * m, m), p, Fi);  // (12d, 12e)
    F.segment(i * m, m) = Fi;
    State hx;
    P.hamiltonian_x(xs[i], lambda, U.segment(i * m, m), p, hx);
    lambda += dtau * hx;  // (12b)
  }
  return F;
}

template <class Model, class Bounds>
void expect_sweeps_match(const Bounds& bounds, int seed) {
  std::mt19937 rng(seed);
  const Airframe a;
  const RotorFailure failures[] = {RotorFailure(), RotorFailure::paper_case(1), RotorFailure::paper_case(4),
                                   RotorFailure::paper_case(7)};
  for (int n = 0; n < 8; ++n) {
    using Problem = ocp::Problem<Model, Bounds>;
    const Problem P(Model(a), ocp::ThrustBounds(a.u_min(), 12.0), failures[n % 4], test::random_weights(rng),
                    test::random_references(rng), bounds);
    SolverSettings s;
    s.N = 20;
    CgmresSolver<Problem> solver(P, s);
    const int m = P.stage_dimension();
    Eigen::VectorXd U(s.N * m);
    for (int i = 0; i < s.N; ++i)
      U.segment(i * m, m) = test::random_stage(P.layout(), P.thrust_bounds(), rng);
    solver.set_decision(U);
    // Small random states, so that the 20-stage prediction stays regular for the Euler model.
    typename Problem::State x0 = 0.1 * test::random_state<Model>(rng);
    if constexpr (std::is_same_v<Model, QuaternionModel>)
      x0.template tail<4>() = Vec4(1, 0.1, -0.2, 0.05).normalized();
    // T(t) from 0.1 s to 0.45 s: long enough to couple every stage, short enough that the random
    // thrusts keep the prediction regular, so that rounding (fused multiply-adds in one path and
    // not the other, with -march) is not amplified beyond the tolerance.
    const double t = 0.2 + 0.1 * n;
    Eigen::VectorXd F(s.N * m);
    ASSERT_EQ(solver.evaluate_optimality_residual(t, x0, F), model::ModelStatus::ok);
    const Eigen::VectorXd F_ref = reference_residual(P, s, solver.horizon_length(t), x0, U, t);
    EXPECT_LT((F - F_ref).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, F_ref.cwiseAbs().maxCoeff()))
        << "sample " << n;
  }
}

TEST(CgmresSweep, QuaternionDummyMatchesTheSeparateStageFunctions) {
  expect_sweeps_match<QuaternionModel>(ocp::DummyInputBounds{}, 71);
}
TEST(CgmresSweep, QuaternionFischerBurmeisterMatchesTheSeparateStageFunctions) {
  expect_sweeps_match<QuaternionModel>(ocp::FischerBurmeisterBounds(0.05), 72);
}
TEST(CgmresSweep, EulerDummyMatchesTheSeparateStageFunctions) {
  expect_sweeps_match<EulerModel>(ocp::DummyInputBounds{}, 73);
}
TEST(CgmresSweep, EulerFischerBurmeisterMatchesTheSeparateStageFunctions) {
  expect_sweeps_match<EulerModel>(ocp::FischerBurmeisterBounds(0.05), 74);
}

}  // namespace
}  // namespace hexmpc::solver
