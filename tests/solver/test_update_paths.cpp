// Issue 26, a bounded worst case: every update reports the path it took and its evaluations of
// F (13), and none evaluates F more often than its path's cap from the settings
// (solver/update_paths.hpp). On the paper's case 1, with single and multiple shooting, driven
// onto every path (the safeguard and the restart forced by thresholds every update exceeds).
#include <gtest/gtest.h>

#include <random>

#include "solver/cgmres_solver.hpp"
#include "solver/update_paths.hpp"
#include "support/paper_case1_flight.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using State = QuaternionModel::State;
using Solver = CgmresSolver<ocp::Problem<QuaternionModel, ocp::FischerBurmeisterBounds>>;

SolverSettings recommended_like(Shooting shooting) {
  SolverSettings s;
  s.preconditioner = Preconditioner::stage_block;
  s.shooting = shooting;
  s.correction_kmax = 20;
  return s;
}

class UpdatePaths : public ::testing::TestWithParam<Shooting> {};
INSTANTIATE_TEST_SUITE_P(Shootings, UpdatePaths, ::testing::Values(Shooting::single, Shooting::multiple),
                         [](const auto& info) { return std::string(name_of(kShootingNames, info.param)); });

/// Flies `updates` samples from the paper's start (the solver's own model as a forward-Euler
/// plant) and checks each update's path and evaluations against the cap; returns the most
/// evaluations one update took.
long fly_and_check(Solver& solver, UpdatePath expected, int updates) {
  const model::Airframe a;
  State x = test::paper_initial_state();
  EXPECT_EQ(solver.initialize(0.0, x).status, UpdateStatus::ok);
  const QuaternionModel plant(a);
  const SolverSettings& s = solver.settings();
  const long cap = path_cap(s, expected).evaluations;
  long most = 0;
  for (int k = 1; k <= updates; ++k) {
    const double t = k * s.dt;
    const UpdateResult r = solver.update(t, x);
    EXPECT_EQ(r.status, UpdateStatus::ok) << "update " << k;
    EXPECT_EQ(r.path, expected) << "update " << k;
    EXPECT_GE(r.evaluations, 2) << "update " << k;
    EXPECT_LE(r.evaluations, cap) << "update " << k;
    most = std::max(most, r.evaluations);
    State dx;
    plant.f(x, solver.control(), dx);
    x += s.dt * dx;
  }
  return most;
}

// The paper's continuation: without gmres_tolerance every update takes kmax products, so single
// shooting evaluates F exactly kmax + 2 times (F(U, x, t), F(U1, x1, t1) and the products).
TEST_P(UpdatePaths, ContinuationStaysWithinItsCap) {
  const model::Airframe a;
  const SolverSettings s = recommended_like(GetParam());
  Solver solver(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  const long most = fly_and_check(solver, UpdatePath::continuation, 30);
  if (GetParam() == Shooting::single) {
    EXPECT_EQ(most, s.kmax + 2);
  }
  EXPECT_LE(most, path_cap(s, UpdatePath::continuation).evaluations);
}

// The safeguard at every update (threshold 1e-14): more evaluations than the continuation, within
// its cap of safeguard_corrections Newton-GMRES steps.
TEST_P(UpdatePaths, SafeguardStaysWithinItsCap) {
  const model::Airframe a;
  SolverSettings s = recommended_like(GetParam());
  s.safeguard_corrections = 2;
  s.safeguard_threshold = 1e-14;
  Solver solver(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  const long most = fly_and_check(solver, UpdatePath::safeguard, 20);
  EXPECT_GT(most, path_cap(s, UpdatePath::continuation).evaluations);
}

// The restart at every update (threshold 1e-300): the start-up (17) and its sweep, within the cap.
TEST_P(UpdatePaths, RestartStaysWithinItsCap) {
  const model::Airframe a;
  SolverSettings s = recommended_like(GetParam());
  s.restart_threshold = 1e-300;
  Solver solver(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  const long most = fly_and_check(solver, UpdatePath::restart, 10);
  // Single shooting: the continuation's kmax + 2 and the sweep of the restarted U.
  if (GetParam() == Shooting::single) {
    EXPECT_EQ(most, s.kmax + 3);
  }
}

// The safeguard's worst case: from a U far off the solution its line searches run out of trials,
// the most expensive way through a correction; still within the cap. correct() counts its own
// F(U, x, t) too.
TEST_P(UpdatePaths, CorrectionsFromFarOffStayWithinTheirCap) {
  const model::Airframe a;
  SolverSettings s = recommended_like(GetParam());
  s.safeguard_corrections = 3;
  Solver solver(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  const State x = test::fly_paper_case1(solver, a, 50);
  Eigen::VectorXd U = solver.decision();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (int i = 0; i < U.size(); ++i) U[i] += d(rng);
  solver.set_decision(U);
  const CorrectionResult c = solver.correct(0.05, x, s.safeguard_corrections, 1e-12);
  EXPECT_GE(c.evaluations, 1 + c.steps);
  EXPECT_LE(c.evaluations, 1 + s.safeguard_corrections * correction_step_evaluations(s));
  s.safeguard_threshold = 1e-14;
  Solver eager(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  test::fly_paper_case1(eager, a, 50);
  eager.set_decision(U);
  const UpdateResult r = eager.update(0.05, x);
  EXPECT_EQ(r.path, UpdatePath::safeguard);
  EXPECT_LE(r.evaluations, path_cap(s, UpdatePath::safeguard).evaluations);
}

// The caps' arithmetic for the recommended settings (configs/recommended/: kmax 5, 2 corrections
// of 20 GMRES iterations, restart on), and which paths each method can take.
TEST(UpdatePathCaps, FollowFromTheSettings) {
  SolverSettings s = recommended_like(Shooting::single);
  s.safeguard_corrections = 2;
  s.restart_threshold = 100.0;
  EXPECT_EQ(path_cap(s, UpdatePath::continuation).evaluations, 7);
  EXPECT_EQ(path_cap(s, UpdatePath::safeguard).evaluations, 7 + 2 * (20 + kLineSearchTrials));
  EXPECT_EQ(path_cap(s, UpdatePath::restart).evaluations, 8);
  EXPECT_EQ(path_cap(s, UpdatePath::restart).stage_newton_iterations, s.newton_max_iterations);
  EXPECT_TRUE(path_possible(s, UpdatePath::safeguard));
  EXPECT_TRUE(path_possible(s, UpdatePath::restart));
  EXPECT_FALSE(path_possible(s, UpdatePath::converged));
  s.method = Method::converged;
  EXPECT_EQ(path_cap(s, UpdatePath::converged).evaluations,
            7 + 2 * (20 + kLineSearchTrials) + 1 + s.solve_max_iterations * (20 + kLineSearchTrials));
  EXPECT_TRUE(path_possible(s, UpdatePath::converged));
  EXPECT_FALSE(path_possible(s, UpdatePath::continuation));
  const SolverSettings paper;  // no safeguard, no restart
  EXPECT_FALSE(path_possible(paper, UpdatePath::safeguard));
  EXPECT_FALSE(path_possible(paper, UpdatePath::restart));
  EXPECT_EQ(path_cap(paper, UpdatePath::continuation).evaluations, paper.kmax + 2);
}

// The converged reference: its corrections and its update together within the converged cap.
TEST(UpdatePathCaps, ConvergedReferenceStaysWithinItsCap) {
  const model::Airframe a;
  SolverSettings s = recommended_like(Shooting::single);
  s.method = Method::converged;
  s.solve_max_iterations = 5;
  Solver solver(test::paper_case1_problem<ocp::FischerBurmeisterBounds>(a), s);
  State x = test::paper_initial_state();
  ASSERT_EQ(solver.initialize(0.0, x).status, UpdateStatus::ok);
  for (int k = 1; k <= 10; ++k) {
    const double t = k * s.dt;
    const CorrectionResult c = solver.correct(t, x, s.solve_max_iterations, s.solve_tolerance);
    const UpdateResult r = solver.update(t, x);
    EXPECT_LE(c.evaluations + r.evaluations, path_cap(s, UpdatePath::converged).evaluations)
        << "update " << k;
  }
}

}  // namespace
}  // namespace hexmpc::solver
