// Multiple-shooting C/GMRES (shooting = multiple; Shimizu, Ohtsuka and Diehl, 2009): the predicted
// states X and costates Lambda are unknowns beside U, and the state and costate equations
// (12a)-(12c) residuals. On the paper's case 1, with both bound formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solver/cgmres_solver.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using State = QuaternionModel::State;

template <class Bounds>
ocp::Problem<QuaternionModel, Bounds> case1_problem(const model::Airframe& a) {
  return ocp::Problem<QuaternionModel, Bounds>(QuaternionModel(a), ocp::ThrustBounds(a),
                                               model::RotorFailure::paper_case(1), test::paper_case1_weights(),
                                               test::paper_case1_references(a), Bounds());
}

SolverSettings settings(Shooting shooting) {
  SolverSettings s;
  s.preconditioner = Preconditioner::stage_block;
  s.shooting = shooting;
  return s;
}

/// Flies `steps` samples of the closed loop (forward Euler plant) from the paper's start; returns
/// the state reached at t = steps dt, with the solver at that sample.
template <class Solver>
State fly(Solver& solver, const model::Airframe& a, int steps) {
  State x = test::paper_initial_state();
  solver.initialize(0.0, x);
  const QuaternionModel plant(a);
  const double dt = solver.settings().dt;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(solver.update(k * dt, x).status, UpdateStatus::ok);
    State dx;
    plant.f(x, solver.control(), dx);
    x += dt * dx;
  }
  return x;
}

/// X and Lambda moved off their consistent values by up to `size` in every entry.
template <class Solver>
void perturb_trajectories(Solver& solver, double size, unsigned seed) {
  std::vector<State> X = solver.shooting_states(), L = solver.shooting_costates();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-size, size);
  for (std::size_t i = 1; i < X.size(); ++i) {
    for (int k = 0; k < State::RowsAtCompileTime; ++k) {
      X[i][k] += d(rng);
      L[i][k] += d(rng);
    }
  }
  solver.set_shooting_trajectories(X, L);
}

template <class Bounds>
class MultipleShooting : public ::testing::Test {};
using BoundPolicies = ::testing::Types<ocp::DummyInputBounds, ocp::FischerBurmeisterBounds>;
TYPED_TEST_SUITE(MultipleShooting, BoundPolicies);

// With X and Lambda simulated from U (no defects), multiple shooting's F_U is single shooting's F.
TYPED_TEST(MultipleShooting, ConsistentTrajectoriesGiveTheSingleShootingResidual) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver single(case1_problem<TypeParam>(a), settings(Shooting::single));
  Solver multiple(case1_problem<TypeParam>(a), settings(Shooting::multiple));
  const State x = fly(single, a, 200);
  const double t = 0.2;
  multiple.initialize(0.0, test::paper_initial_state());
  multiple.set_decision(single.decision());
  Eigen::VectorXd F_single(single.decision_dimension()), F_multiple(single.decision_dimension());
  ASSERT_EQ(single.evaluate_optimality_residual(t, x, F_single), model::ModelStatus::ok);
  ASSERT_EQ(multiple.evaluate_optimality_residual(t, x, F_multiple), model::ModelStatus::ok);
  ASSERT_GT(F_single.norm(), 0.0);
  EXPECT_LE((F_multiple - F_single).norm(), 1e-12 * (1.0 + F_single.norm()));
  EXPECT_EQ(multiple.defect_norm(), 0.0);
  EXPECT_EQ(single.defect_norm(), 0.0);
  ASSERT_EQ(multiple.shooting_states().size(), 51u);
  EXPECT_TRUE(single.shooting_states().empty());
}

// The condensing: one update from defects F_X, F_Lambda lets them decay as dF/dt = -zeta F asks,
// F(t + dt) = (1 - zeta dt) F(t) to first order, whatever GMRES reaches for U_dot, because X_dot
// and Lambda_dot follow from U_dot stage by stage. The plant is the solver's forward Euler over
// dt with u_0(t), the x_dot the update assumed. Without the carried defects (carry 1 instead of
// 1 - h zeta) they would not decay at all.
TYPED_TEST(MultipleShooting, UpdateLetsTheDefectsDecayAtTheRateZeta) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  SolverSettings s = settings(Shooting::multiple);
  Solver solver(case1_problem<TypeParam>(a), s);
  State x = fly(solver, a, 200);
  const double t = 0.2;
  perturb_trajectories(solver, 1e-3, 5);
  // A short step: zeta dt = 0.01, so the second-order terms are small beside the decay.
  SolverSettings fine = s;
  fine.dt = 1e-5;
  Solver stepper(case1_problem<TypeParam>(a), fine);
  stepper.initialize(0.0, test::paper_initial_state());  // t0 = 0, as the solver flown
  stepper.set_decision(solver.decision());
  stepper.set_shooting_trajectories(solver.shooting_states(), solver.shooting_costates());
  Eigen::VectorXd F(solver.decision_dimension());
  ASSERT_EQ(stepper.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  const double before = stepper.defect_norm();
  ASSERT_GT(before, 1e-3);
  const Thrusts u0 = stepper.control();
  ASSERT_EQ(stepper.update(t, x).status, UpdateStatus::ok);
  State dx;
  ASSERT_EQ(QuaternionModel(a).f(x, u0, dx), model::ModelStatus::ok);
  x += fine.dt * dx;
  ASSERT_EQ(stepper.evaluate_optimality_residual(t + fine.dt, x, F), model::ModelStatus::ok);
  const double after = stepper.defect_norm(), expected = (1.0 - s.zeta * fine.dt) * before;
  // The decay is 1% of the defects; it must be met to 2% of itself.
  EXPECT_NEAR(after, expected, 0.02 * (before - expected)) << "before " << before << " after " << after;
}

// Newton-GMRES on the whole multiple-shooting system (U, X, Lambda) from perturbed trajectories
// reaches the tolerance with the defects, and its U is the single-shooting solution: both
// formulations have the same optimum.
TYPED_TEST(MultipleShooting, CorrectionReachesTheSingleShootingSolution) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  SolverSettings ss = settings(Shooting::single), sm = settings(Shooting::multiple);
  ss.method = sm.method = Method::converged;
  Solver single(case1_problem<TypeParam>(a), ss), multiple(case1_problem<TypeParam>(a), sm);
  const State x = fly(single, a, 200);
  const double t = 0.2;
  ASSERT_TRUE(single.correct(t, x, 20, 1e-10).converged);
  multiple.initialize(0.0, test::paper_initial_state());
  Eigen::VectorXd U = single.decision();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1e-3, 1e-3);
  for (int i = 0; i < U.size(); ++i) U[i] += d(rng);
  multiple.set_decision(U);
  Eigen::VectorXd F(U.size());
  ASSERT_EQ(multiple.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  perturb_trajectories(multiple, 1e-3, 9);
  const CorrectionResult r = multiple.correct(t, x, 20, 1e-10);
  ASSERT_TRUE(r.converged) << r.final_norm;
  EXPECT_GT(r.initial_norm, 1e-3);
  EXPECT_LE(r.steps, 8);
  ASSERT_EQ(multiple.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  EXPECT_LE(std::sqrt(F.squaredNorm() + std::pow(multiple.defect_norm(), 2)), 1e-10);
  const Eigen::VectorXd difference = multiple.decision() - single.decision();
  EXPECT_LE(difference.lpNorm<Eigen::Infinity>(), 1e-8);
}

// In closed loop from the paper's start the continuation keeps the whole residual, defects
// included, as small as single shooting keeps F: the first 0.3 s (the start-up transient).
TYPED_TEST(MultipleShooting, ClosedLoopTracksTheSolution) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver solver(case1_problem<TypeParam>(a), settings(Shooting::multiple));
  State x = test::paper_initial_state();
  solver.initialize(0.0, x);
  const QuaternionModel plant(a);
  double largest = 0.0, largest_defect = 0.0;
  for (int k = 0; k < 300; ++k) {
    const UpdateResult r = solver.update(k * 1e-3, x);
    ASSERT_EQ(r.status, UpdateStatus::ok) << "k = " << k;
    largest = std::max(largest, r.optimality_error);
    largest_defect = std::max(largest_defect, r.defect_norm);
    EXPECT_LE(r.defect_norm, r.optimality_error);
    State dx;
    plant.f(x, solver.control(), dx);
    x += 1e-3 * dx;
  }
  EXPECT_LT(largest, 1.0);
  EXPECT_GT(largest_defect, 0.0);  // the defects are live: the continuation does not keep them at 0
  EXPECT_LT(largest_defect, 0.1);
}

TEST(MultipleShootingSettings, TrajectoriesNeedMultipleShootingAndTheirLength) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, ocp::DummyInputBounds>>;
  Solver single(case1_problem<ocp::DummyInputBounds>(a), settings(Shooting::single));
  Solver multiple(case1_problem<ocp::DummyInputBounds>(a), settings(Shooting::multiple));
  const std::vector<State> right(51, State::Zero()), wrong(50, State::Zero());
  EXPECT_THROW(single.set_shooting_trajectories(right, right), std::invalid_argument);
  EXPECT_THROW(multiple.set_shooting_trajectories(wrong, right), std::invalid_argument);
  EXPECT_NO_THROW(multiple.set_shooting_trajectories(right, right));
  // correct() without corrections enabled has no buffers: it refuses.
  EXPECT_THROW(single.correct(0.0, test::paper_initial_state(), 1, 1e-6), std::logic_error);
}

}  // namespace
}  // namespace hexmpc::solver
