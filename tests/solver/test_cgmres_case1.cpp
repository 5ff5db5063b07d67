// The C/GMRES solver on the paper's case 1 (Tables 1-3, u_max = 6 N, initial state of Sec. 4.2).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "model/errors.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/finite_difference.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using Solver = CgmresSolver<ocp::Problem<QuaternionModel>>;

TEST(CgmresCase1, DecisionVectorHoldsTheFiveWorkingRotors) {
  const model::Airframe a;
  const Solver solver(test::paper_case1_problem(a), SolverSettings{});
  EXPECT_EQ(solver.decision_dimension(), 50 * 3 * 5);
}

TEST(CgmresCase1, NewtonStartUpSolvesEquation17) {
  const model::Airframe a;
  const auto problem = test::paper_case1_problem(a);
  Solver solver(problem, SolverSettings{});
  const QuaternionModel::State x0 = test::paper_initial_state();
  const InitialResult r = solver.initialize(0.0, x0);
  EXPECT_EQ(r.status, UpdateStatus::ok);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual_norm, 1e-10);
  EXPECT_LE(r.iterations, 20);
  // T(0) = 0: all N stages are (17), so ||F|| = sqrt(N) ||(17)||.
  EXPECT_NEAR(r.optimality_error, std::sqrt(50.0) * r.residual_norm, 1e-12);
  EXPECT_DOUBLE_EQ(solver.optimality_error(), r.optimality_error);
  const Thrusts u = solver.control(), ud = solver.dummy_inputs();
  EXPECT_EQ(u[5], 0.0);
  EXPECT_EQ(ud[5], 0.0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_GE(u[i], a.u_min() - 1e-9);
    EXPECT_LE(u[i], a.u_max() + 1e-9);
    // Check (17) independently: dH/du'_i = -r'_i + 2 mu_i u'_i = 0 and (19).
    EXPECT_NEAR(2.0 * solver.multipliers()[i] * ud[i], 0.01, 1e-10);
    EXPECT_NEAR(problem.thrust_bounds().constraint(u[i], ud[i]), 0.0, 1e-10);
  }
}

TEST(CgmresCase1, UpdatesReduceTheResidualAndKeepUnchangedOnFailure) {
  const model::Airframe a;
  SolverSettings s;
  s.kmax = 10;
  Solver solver(test::paper_case1_problem(a), s);
  QuaternionModel::State x = test::paper_initial_state();
  solver.initialize(0.0, x);
  const QuaternionModel model(a);
  double last = 0.0;
  for (int k = 0; k < 50; ++k) {
    const UpdateResult r = solver.update(k * s.dt, x);
    ASSERT_EQ(r.status, UpdateStatus::ok);
    EXPECT_TRUE(std::isfinite(r.optimality_error));
    EXPECT_EQ(r.gmres.iterations, s.kmax);
    last = r.optimality_error;
    QuaternionModel::State dx;
    model.f(x, solver.control(), dx);
    x += s.dt * dx;
  }
  EXPECT_LT(last, 1e-2);
  // A non-finite measurement is reported and leaves U alone.
  const Eigen::VectorXd U = solver.decision();
  QuaternionModel::State bad = x;
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  const UpdateResult r = solver.update(0.05, bad);
  EXPECT_EQ(r.status, UpdateStatus::non_finite);
  EXPECT_EQ(r.non_finite, NonFiniteSource::measured_state);
  EXPECT_EQ(solver.decision(), U);
}

TEST(CgmresCase1, ResidualLimitIsReported) {
  const model::Airframe a;
  SolverSettings s;
  s.residual_limit = 1e-30;
  Solver solver(test::paper_case1_problem(a), s);
  const QuaternionModel::State x = test::paper_initial_state();
  solver.initialize(0.0, x);
  const UpdateResult r = solver.update(0.0, x);
  EXPECT_EQ(r.status, UpdateStatus::residual_limit);
  EXPECT_GT(r.optimality_error, 1e-30);
}

// (12a)-(12e) are the exact optimality conditions of the discretised problem: with
// J_d(U) = phi(x_N) + sum_i dtau [L(x_i, u_i) + mu_i^T C(u_i)], x_{i+1} = x_i + dtau f(x_i, u_i),
// each stage block of F (13) is dJ_d/d(u_i, u'_i, mu_i) / dtau. Checked by central differences.
TEST(CgmresCase1, OptimalityResidualIsTheGradientOfTheDiscreteLagrangian) {
  const model::Airframe a;
  ocp::CostWeights w = test::paper_case1_weights();
  ocp::StateWeights terminal = w.state * 2.0;
  terminal[12] = 1.0;
  w.terminal_state = terminal;
  ocp::References refs = test::paper_case1_references(a);
  refs.yaw_rate.enabled = true;
  refs.yaw_rate.w3bar = -3.0;
  const ocp::Problem<QuaternionModel> problem(QuaternionModel{a}, ocp::ThrustBounds{a}, model::RotorFailure::paper_case(1),
                                              w, refs);
  SolverSettings s;
  s.N = 8;
  Solver solver(problem, s);
  const QuaternionModel::State x0 = test::paper_initial_state();
  solver.initialize(0.0, x0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  Eigen::VectorXd U = solver.decision();
  for (int i = 0; i < U.size(); ++i) U[i] += noise(rng);
  solver.set_decision(U);
  const double t = 1.7, T = solver.horizon_length(t), dtau = T / s.N;
  const int m = problem.stage_dimension(), nw = problem.working_count();
  auto discrete_lagrangian = [&](const Eigen::VectorXd& V) {
    QuaternionModel::State x = x0, dx;
    double J = 0.0;
    Eigen::VectorXd c(nw);
    for (int i = 0; i < s.N; ++i) {
      const Eigen::VectorXd stage = V.segment(i * m, m);
      const ocp::StageReference p = problem.parameter(t + i * dtau);
      problem.constraints(stage, c);
      J += dtau * (problem.stage_cost(x, stage, p) + stage.tail(nw).dot(c));
      problem.dynamics(x, stage, dx);
      x += dtau * dx;
    }
    return J + problem.terminal_cost(x, problem.parameter(t + T));
  };
  Eigen::VectorXd F(U.size());
  ASSERT_EQ(solver.evaluate_optimality_residual(t, x0, F), model::ModelStatus::ok);
  const Eigen::VectorXd grad = test::central_gradient_n(discrete_lagrangian, U, 1e-6);
  EXPECT_LT(test::relative_error(F, grad / dtau), 1e-6);
}

TEST(CgmresCase1, SettingsAreValidatedAgainstDimU) {
  const model::Airframe a;
  SolverSettings s;
  s.kmax = 751;
  try {
    Solver solver(test::paper_case1_problem(a), s);
    FAIL() << "no ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "/kmax");
  }
}

}  // namespace
}  // namespace hexmpc::solver
