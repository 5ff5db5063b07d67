// Multiple-shooting C/GMRES (shooting = multiple; Shimizu, Ohtsuka and Diehl, 2009): the predicted
// states X and costates Lambda are unknowns beside U, and the state and costate equations
// (12a)-(12c) residuals. On the paper's case 1, with both bound formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solver/cgmres_solver.hpp"
#include "support/paper_case1_flight.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using State = QuaternionModel::State;

SolverSettings settings(Shooting shooting) {
  SolverSettings s;
  s.preconditioner = Preconditioner::stage_block;
  s.shooting = shooting;
  return s;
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
  Solver single(test::paper_case1_problem<TypeParam>(a), settings(Shooting::single));
  Solver multiple(test::paper_case1_problem<TypeParam>(a), settings(Shooting::multiple));
  const State x = test::fly_paper_case1(single, a, 200);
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
// F(t + dt) = (1 - zeta dt) F(t) to first order, stage by stage, whatever GMRES reaches for U_dot,
// because X_dot and Lambda_dot follow from U_dot stage by stage. The plant is the solver's forward
// Euler over dt with u_0(t), the x_dot the update assumed. The update measured is the second of
// the solver, so U_dot (GMRES's start, and the base U + h U_dot of its products) is not 0. Without
// the carried defects (carry 1 instead of 1 - h zeta) they would not decay at all; a sweep from x
// instead of x + h x_dot, or at t instead of t + h, leaves an error of the size of the decay.
TYPED_TEST(MultipleShooting, UpdateLetsEveryDefectDecayAtTheRateZeta) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  SolverSettings s = settings(Shooting::multiple);
  Solver flown(test::paper_case1_problem<TypeParam>(a), s);
  State x = test::fly_paper_case1(flown, a, 200);
  double t = 0.2;
  // A short step: zeta dt = 0.01, so the second-order terms are small beside the decay.
  SolverSettings fine = s;
  fine.dt = 1e-5;
  Solver solver(test::paper_case1_problem<TypeParam>(a), fine);
  solver.initialize(0.0, test::paper_initial_state());  // t0 = 0, as the solver flown
  solver.set_decision(flown.decision());
  const QuaternionModel plant(a);
  const auto step = [&] {
    const Thrusts u0 = solver.control();
    ASSERT_EQ(solver.update(t, x).status, UpdateStatus::ok);
    State dx;
    ASSERT_EQ(plant.f(x, u0, dx), model::ModelStatus::ok);
    x += fine.dt * dx;
    t += fine.dt;
  };
  step();  // U_dot != 0 from here
  ASSERT_GT(solver.decision_rate().norm(), 0.0);
  perturb_trajectories(solver, 1e-3, 5);
  Eigen::VectorXd F(solver.decision_dimension());
  ASSERT_EQ(solver.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  const std::vector<State> DX0 = solver.shooting_state_defects(), DL0 = solver.shooting_costate_defects();
  step();
  ASSERT_EQ(solver.evaluate_optimality_residual(t, x, F), model::ModelStatus::ok);
  const std::vector<State>&DX1 = solver.shooting_state_defects(), &DL1 = solver.shooting_costate_defects();
  const double decay = 1.0 - s.zeta * fine.dt;
  // Each stage's decay (1% of its defect) met to 2% of itself.
  for (int i = 0; i < s.N; ++i) {
    ASSERT_GT(DX0[i].norm(), 1e-4);
    EXPECT_LE((DX1[i] - decay * DX0[i]).norm(), 0.02 * (1.0 - decay) * DX0[i].norm()) << "F_X stage " << i;
  }
  for (int i = 1; i <= s.N; ++i) {
    ASSERT_GT(DL0[i].norm(), 1e-4);
    EXPECT_LE((DL1[i] - decay * DL0[i]).norm(), 0.02 * (1.0 - decay) * DL0[i].norm())
        << "F_Lambda stage " << i;
  }
}

// Newton-GMRES on the whole multiple-shooting system (U, X, Lambda) from perturbed trajectories
// reaches the tolerance with the defects, and its U is the single-shooting solution: both
// formulations have the same optimum.
TYPED_TEST(MultipleShooting, CorrectionReachesTheSingleShootingSolution) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  SolverSettings ss = settings(Shooting::single), sm = settings(Shooting::multiple);
  ss.method = sm.method = Method::converged;
  Solver single(test::paper_case1_problem<TypeParam>(a), ss),
      multiple(test::paper_case1_problem<TypeParam>(a), sm);
  const State x = test::fly_paper_case1(single, a, 200);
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

// In closed loop from the paper's start, multiple and single shooting follow the same solution:
// from the same start-up (no defects), the F_U half of the continuation is single shooting's,
// and the defects it lets arise stay small, so the two U stay together over the first 0.3 s
// (the start-up transient, in which U changes by a few newtons), and its ||F|| is no larger.
TYPED_TEST(MultipleShooting, ClosedLoopFollowsTheSingleShootingSolution) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  Solver single(test::paper_case1_problem<TypeParam>(a), settings(Shooting::single));
  Solver multiple(test::paper_case1_problem<TypeParam>(a), settings(Shooting::multiple));
  State xs = test::paper_initial_state(), xm = xs;
  single.initialize(0.0, xs);
  multiple.initialize(0.0, xm);
  const Eigen::VectorXd U0 = single.decision();
  const QuaternionModel plant(a);
  double largest_gap = 0.0, largest_defect = 0.0;
  for (int k = 0; k < 300; ++k) {
    const UpdateResult rs = single.update(k * 1e-3, xs), rm = multiple.update(k * 1e-3, xm);
    ASSERT_EQ(rs.status, UpdateStatus::ok) << "k = " << k;
    ASSERT_EQ(rm.status, UpdateStatus::ok) << "k = " << k;
    largest_defect = std::max(largest_defect, rm.defect_norm);
    // Multiple shooting tracks at least as closely (here about a third lower after the start).
    EXPECT_LE(rm.optimality_error, 1.1 * rs.optimality_error + 1e-6) << "k = " << k;
    largest_gap = std::max(largest_gap, (multiple.decision() - single.decision()).norm());
    State dx;
    plant.f(xs, single.control(), dx);
    xs += 1e-3 * dx;
    plant.f(xm, multiple.control(), dx);
    xm += 1e-3 * dx;
  }
  const double travelled = (single.decision() - U0).norm();
  ASSERT_GT(travelled, 1.0);
  // Measured: U moves by 27-28 over the 0.3 s, the two U differ by at most 1.6e-5, the defects
  // reach 3.7e-4 and the two flights end 7e-7 apart.
  EXPECT_LT(largest_gap, 1e-5 * travelled) << "U moved " << travelled;
  EXPECT_LT(largest_defect, 1e-3);
  EXPECT_LT((xm - xs).norm(), 1e-5);
}

// A restart (restart_threshold) solves (17) afresh with X, Lambda simulated from it, no defects:
// with a restart at every update, multiple shooting's U is single shooting's.
TYPED_TEST(MultipleShooting, RestartStartsWithoutDefects) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, TypeParam>>;
  SolverSettings ss = settings(Shooting::single), sm = settings(Shooting::multiple);
  ss.restart_threshold = sm.restart_threshold = 1e-300;
  Solver single(test::paper_case1_problem<TypeParam>(a), ss),
      multiple(test::paper_case1_problem<TypeParam>(a), sm);
  State x = test::paper_initial_state();
  single.initialize(0.0, x);
  multiple.initialize(0.0, x);
  const QuaternionModel plant(a);
  for (int k = 0; k < 20; ++k) {
    const UpdateResult rs = single.update(k * 1e-3, x), rm = multiple.update(k * 1e-3, x);
    ASSERT_TRUE(rm.restarted);
    ASSERT_EQ(rm.status, UpdateStatus::ok);
    ASSERT_EQ(rs.status, UpdateStatus::ok);
    EXPECT_LE((multiple.decision() - single.decision()).norm(), 1e-9 * single.decision().norm())
        << "k = " << k;
    State dx;
    plant.f(x, single.control(), dx);
    x += 1e-3 * dx;
  }
}

TEST(MultipleShootingSettings, TrajectoriesNeedMultipleShootingAndTheirLength) {
  const model::Airframe a;
  using Solver = CgmresSolver<ocp::Problem<QuaternionModel, ocp::DummyInputBounds>>;
  Solver single(test::paper_case1_problem<ocp::DummyInputBounds>(a), settings(Shooting::single));
  Solver multiple(test::paper_case1_problem<ocp::DummyInputBounds>(a), settings(Shooting::multiple));
  const std::vector<State> right(51, State::Zero()), wrong(50, State::Zero());
  EXPECT_THROW(single.set_shooting_trajectories(right, right), std::invalid_argument);
  EXPECT_THROW(multiple.set_shooting_trajectories(wrong, right), std::invalid_argument);
  EXPECT_NO_THROW(multiple.set_shooting_trajectories(right, right));
  // correct() without corrections enabled has no buffers: it refuses.
  EXPECT_THROW(single.correct(0.0, test::paper_initial_state(), 1, 1e-6), std::logic_error);
}

}  // namespace
}  // namespace hexmpc::solver
