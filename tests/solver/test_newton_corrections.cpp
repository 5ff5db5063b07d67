// Issue 15's additions to the solver: the damped Newton-GMRES corrections of F(U, x, t) = 0
// (CgmresSolver::correct), which the converged reference and the residual safeguard use, and the
// trust region on the continuation step (step_limit). On the paper's case 1, with both bound
// formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/cgmres_solver.hpp"
#include "support/paper_case1_flight.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using State = QuaternionModel::State;

SolverSettings preconditioned() {
  SolverSettings s;
  s.preconditioner = Preconditioner::stage_block;
  return s;
}

template <class Bounds>
class NewtonCorrection : public ::testing::Test {};
using BoundPolicies = ::testing::Types<ocp::DummyInputBounds, ocp::FischerBurmeisterBounds>;
TYPED_TEST_SUITE(NewtonCorrection, BoundPolicies);

// From U perturbed off the solution, correct() reaches the tolerance, and F(U) evaluated afresh
// at the returned U agrees with what it reports.
TYPED_TEST(NewtonCorrection, ReachesTheToleranceFromAPerturbedDecision) {
  const model::Airframe a;
  SolverSettings s = preconditioned();
  s.method = Method::converged;
  CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>> solver(test::paper_case1_problem<TypeParam>(a), s);
  const State x = test::fly_paper_case1(solver, a, 200);
  const double t = 0.2;
  // The continuation's U first, to tolerance: then a perturbation of every entry by up to 1e-3.
  ASSERT_TRUE(solver.correct(t, x, 20, 1e-9).converged);
  Eigen::VectorXd U = solver.decision();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1e-3, 1e-3);
  for (int i = 0; i < U.size(); ++i) U[i] += d(rng);
  solver.set_decision(U);
  Eigen::VectorXd F(U.size());
  ASSERT_EQ(solver.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  const double perturbed = F.norm();
  ASSERT_GT(perturbed, 1e-4);
  const CorrectionResult r = solver.correct(t, x, 20, 1e-9);
  EXPECT_TRUE(r.converged) << r.final_norm;
  EXPECT_NEAR(r.initial_norm, perturbed, 1e-12 * perturbed);
  EXPECT_LE(r.final_norm, 1e-9);
  EXPECT_GE(r.steps, 1);
  EXPECT_LE(r.steps, 8);  // Newton converges fast this close to the solution
  EXPECT_GE(r.gmres_iterations, r.steps);
  ASSERT_EQ(solver.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  EXPECT_NEAR(F.norm(), r.final_norm, 1e-12);
}

// A correction never makes ||F|| larger, even from far off, and stops at its step cap.
TYPED_TEST(NewtonCorrection, NeverRaisesTheResidualAndRespectsTheStepCap) {
  const model::Airframe a;
  SolverSettings s = preconditioned();
  s.safeguard_corrections = 1;
  CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>> solver(test::paper_case1_problem<TypeParam>(a), s);
  const State x = test::fly_paper_case1(solver, a, 100);
  Eigen::VectorXd U = solver.decision();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-0.5, 0.5);
  for (int i = 0; i < U.size(); ++i) U[i] += d(rng);
  solver.set_decision(U);
  const CorrectionResult r = solver.correct(0.1, x, 2, 1e-12);
  EXPECT_LE(r.steps, 2);
  EXPECT_LE(r.final_norm, r.initial_norm);
  EXPECT_FALSE(r.converged);
}

// The safeguard leaves the continuation bit for bit alone while ||F|| stays below its threshold,
// and fires (lowering the residual it starts from) once ||F|| is above it.
TYPED_TEST(NewtonCorrection, SafeguardFiresOnlyAboveItsThreshold) {
  const model::Airframe a;
  const SolverSettings plain = preconditioned();
  SolverSettings quiet = plain, eager = plain;
  quiet.safeguard_corrections = eager.safeguard_corrections = 2;
  quiet.safeguard_threshold = 1e6;
  eager.safeguard_threshold = 1e-14;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver s0(test::paper_case1_problem<TypeParam>(a), plain),
      s1(test::paper_case1_problem<TypeParam>(a), quiet), s2(test::paper_case1_problem<TypeParam>(a), eager);
  const State x = test::paper_initial_state();
  s0.initialize(0.0, x);
  s1.initialize(0.0, x);
  s2.initialize(0.0, x);
  for (int k = 1; k <= 30; ++k) {
    const double t = k * plain.dt;
    const UpdateResult r0 = s0.update(t, x), r1 = s1.update(t, x), r2 = s2.update(t, x);
    EXPECT_FALSE(r0.safeguard_fired);
    EXPECT_FALSE(r1.safeguard_fired);
    EXPECT_EQ(s0.decision(), s1.decision()) << "at update " << k;
    EXPECT_TRUE(r2.safeguard_fired);
    EXPECT_LE(r2.correction.final_norm, r2.correction.initial_norm);
    EXPECT_DOUBLE_EQ(r2.correction.initial_norm, r2.optimality_error);
  }
}

// step_limit bounds every entry of the step U(t + dt) - U(t) and says when it did; 0 is the paper's
// step.
TYPED_TEST(NewtonCorrection, StepLimitBoundsTheContinuationStep) {
  const model::Airframe a;
  SolverSettings plain = preconditioned(), limited = plain;
  limited.step_limit = 1e-5;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver s0(test::paper_case1_problem<TypeParam>(a), plain),
      s1(test::paper_case1_problem<TypeParam>(a), limited);
  const State x = test::paper_initial_state();
  s0.initialize(0.0, x);
  s1.initialize(0.0, x);
  int limited_updates = 0;
  for (int k = 1; k <= 20; ++k) {
    const double t = k * plain.dt;
    const Eigen::VectorXd before0 = s0.decision(), before1 = s1.decision();
    const UpdateResult r0 = s0.update(t, x), r1 = s1.update(t, x);
    EXPECT_FALSE(r0.step_limited);
    const double step0 = (s0.decision() - before0).template lpNorm<Eigen::Infinity>();
    const double step1 = (s1.decision() - before1).template lpNorm<Eigen::Infinity>();
    EXPECT_LE(step1, limited.step_limit + 1e-12);  // up to the rounding of U + s U_dot - U
    if (r1.step_limited) {
      ++limited_updates;
      EXPECT_NEAR(step1, limited.step_limit, 1e-12);
    }
    if (k == 1) {
      EXPECT_GT(step0, limited.step_limit);  // the paper's step is larger: the limit acts
    }
  }
  EXPECT_GT(limited_updates, 0);
}

// restart_threshold: above it, U is solved afresh by the start-up (17) at x(t) and T(t) restarts
// from 0 at t; below it the run is bit for bit the paper's.
TYPED_TEST(NewtonCorrection, RestartSolvesTheStartUpAgainAndResetsTheHorizon) {
  const model::Airframe a;
  SolverSettings plain = preconditioned(), quiet = plain, eager = plain;
  quiet.restart_threshold = 1e6;
  eager.restart_threshold = 1e-300;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver s0(test::paper_case1_problem<TypeParam>(a), plain),
      s1(test::paper_case1_problem<TypeParam>(a), quiet), s2(test::paper_case1_problem<TypeParam>(a), eager),
      fresh(test::paper_case1_problem<TypeParam>(a), plain);
  State x = test::paper_initial_state();
  s0.initialize(0.0, x);
  s1.initialize(0.0, x);
  s2.initialize(0.0, x);
  const QuaternionModel plant(a);
  for (int k = 1; k <= 20; ++k) {
    const double t = k * plain.dt;
    State dx;
    plant.f(x, s0.control(), dx);
    x += plain.dt * dx;
    const UpdateResult r0 = s0.update(t, x), r1 = s1.update(t, x);
    EXPECT_FALSE(r0.restarted);
    EXPECT_FALSE(r1.restarted);
    EXPECT_EQ(s0.decision(), s1.decision()) << "at update " << k;
  }
  // Restarted at t: its U before the continuation step is the start-up's at (x, t).
  const double t = 0.021;
  const UpdateResult r2 = s2.update(t, x);
  EXPECT_TRUE(r2.restarted);
  EXPECT_EQ(r2.status, UpdateStatus::ok);
  EXPECT_EQ(s2.horizon_length(t), 0.0);
  EXPECT_GT(s2.horizon_length(t + 0.1), 0.0);
  const InitialResult start = fresh.initialize(t, x);
  ASSERT_TRUE(start.converged);
  const Eigen::VectorXd expected = fresh.decision() + plain.dt * s2.decision_rate();
  EXPECT_EQ(s2.decision(), expected);  // U(t + dt) = U_start(t) + dt U_dot
}

TEST(NewtonCorrectionSettings, AreValidated) {
  const auto throws_at = [](SolverSettings s, const char* field) {
    try {
      validate(s, 750);
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), field);
      return;
    }
    ADD_FAILURE() << "no error for " << field;
  };
  SolverSettings s;
  s.solve_tolerance = 0.0;
  throws_at(s, "/solve_tolerance");
  s = {};
  s.solve_max_iterations = 0;
  throws_at(s, "/solve_max_iterations");
  s = {};
  s.safeguard_threshold = std::numeric_limits<double>::infinity();
  throws_at(s, "/safeguard_threshold");
  s = {};
  s.safeguard_corrections = -1;
  throws_at(s, "/safeguard_corrections");
  s = {};
  s.correction_kmax = 751;
  throws_at(s, "/correction_kmax");
  s = {};
  s.step_limit = std::nan("");
  throws_at(s, "/step_limit");
  s = {};
  s.restart_threshold = -1.0;
  throws_at(s, "/restart_threshold");
  EXPECT_NO_THROW(validate(SolverSettings{}, 750));
}

}  // namespace
}  // namespace hexmpc::solver
