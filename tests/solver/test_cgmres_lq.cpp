// C/GMRES on a problem with a known optimum: a vertical double integrator z'' = sum(u)/m - g with
// one working rotor, an LQ cost and thrust bounds that never bind (r' = 0, so the dummy input only
// keeps C = 0 and mu = 0: the problem is exactly LQ in u). The discretised problem (12a-e) at
// horizon T(t) is the discrete LQ problem
//   min (x_N - x_r)' S (x_N - x_r) + sum_i dtau [(x_i - x_r)' Q (x_i - x_r) + r (u_i - u_ref)^2],
//   x_{i+1} = x_i + dtau f(x_i, u_i),
// whose optimum we solve directly (batch least squares) and compare with the continuation.
#include <gtest/gtest.h>

#include "model/rotors.hpp"
#include "ocp/problem.hpp"
#include "solver/cgmres_solver.hpp"

namespace hexmpc {
namespace test_lq {

constexpr double kMass = 1.0, kGravity = 1.0;

/// The model interface of model/quaternion_model.hpp for x = [z, vz].
struct VerticalModel {
  static constexpr int nx = 2;
  using State = Eigen::Vector2d;
  model::ModelStatus f(const State& x, const Thrusts& u, State& dx) const {
    dx << x[1], u.sum() / kMass - kGravity;
    return model::ModelStatus::ok;
  }
  model::ModelStatus f_x_transpose(const State&, const Thrusts&, const State& l, State& out) const {
    out << 0.0, l[0];
    return model::ModelStatus::ok;
  }
  model::ModelStatus f_u_transpose(const State&, const Thrusts&, const State& l, Thrusts& out) const {
    out.setConstant(l[1] / kMass);
    return model::ModelStatus::ok;
  }
};

}  // namespace test_lq

namespace ocp {
/// Cost policy for the test model: s3 (z - x_ref3)^2 + s6 (vz - x_ref6)^2.
template <>
class StateCost<test_lq::VerticalModel> {
 public:
  using State = test_lq::VerticalModel::State;
  StateCost(const StateWeights& s, const References&) : s_(s[2], s[5]) {}
  double value(const State& x, const StageReference& p) const {
    const State e = x - State(p.x_ref[2], p.x_ref[5]);
    return s_.dot(e.cwiseProduct(e));
  }
  void gradient(const State& x, const StageReference& p, State& out) const {
    out = 2.0 * s_.cwiseProduct(x - State(p.x_ref[2], p.x_ref[5]));
  }

 private:
  Eigen::Vector2d s_;
};
}  // namespace ocp

namespace test_lq {
namespace {

using State = VerticalModel::State;

struct LqData {
  double q_z = 10.0, q_v = 1.0, s_z = 20.0, s_v = 2.0, r = 1.0, u_ref = 1.0;
};

ocp::Problem<VerticalModel> lq_problem(const LqData& d) {
  ocp::CostWeights w;
  w.state[2] = d.q_z;
  w.state[5] = d.q_v;
  ocp::StateWeights terminal = ocp::StateWeights::Zero();
  terminal[2] = d.s_z;
  terminal[5] = d.s_v;
  w.terminal_state = terminal;
  w.input[0] = d.r;  // r' = 0: no dummy penalty
  ocp::References refs;
  refs.u_ref[0] = d.u_ref;
  return ocp::Problem<VerticalModel>(VerticalModel{}, ocp::ThrustBounds(-10.0, 12.0),
                                     model::RotorFailure::stopped({2, 3, 4, 5, 6}), w, refs);
}

/// The optimal u_0..u_{N-1} of the discrete LQ problem by its normal equations (x_r = 0).
Eigen::VectorXd batch_optimum(const LqData& d, const State& x0, double T, int N) {
  const double dtau = T / N;
  Eigen::Matrix2d A;
  A << 1, dtau, 0, 1;
  const Eigen::Vector2d B(0, dtau / kMass), c(0, -kGravity * dtau);
  const Eigen::Matrix2d Q = Eigen::Vector2d(d.q_z, d.q_v).asDiagonal();
  const Eigen::Matrix2d S = Eigen::Vector2d(d.s_z, d.s_v).asDiagonal();
  // x_i = a_i + G_i u
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(N, N) * (dtau * d.r);
  Eigen::VectorXd g = Eigen::VectorXd::Constant(N, -dtau * d.r * d.u_ref);
  Eigen::Vector2d a = x0;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, N);
  for (int i = 1; i <= N; ++i) {
    a = A * a + c;
    G = A * G;
    G.col(i - 1) += B;
    const Eigen::Matrix2d W = i < N ? Eigen::Matrix2d(dtau * Q) : S;
    H += G.transpose() * W * G;
    g += G.transpose() * W * a;
  }
  return H.ldlt().solve(-g);
}

TEST(CgmresLq, ContinuationTracksTheDiscreteLqOptimum) {
  const LqData d;
  solver::SolverSettings s;
  s.N = 10;
  s.kmax = 30;  // = dim U: GMRES solves (15) exactly
  const auto problem = lq_problem(d);
  solver::CgmresSolver<ocp::Problem<VerticalModel>> solver(problem, s);
  ASSERT_EQ(solver.decision_dimension(), 30);
  State x(1.0, -0.5);
  const solver::InitialResult init = solver.initialize(0.0, x);
  ASSERT_TRUE(init.converged);
  EXPECT_LT(init.residual_norm, s.newton_tolerance);
  // At T = 0 the optimum is u = u_ref - (f_u^T phi_x) / (2 r).
  EXPECT_NEAR(solver.control()[0], d.u_ref - 2.0 * d.s_v * x[1] / kMass / (2.0 * d.r), 1e-9);

  double worst = 0.0;
  int checks = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * s.dt;
    const solver::UpdateResult r = solver.update(t, x);
    ASSERT_EQ(r.status, solver::UpdateStatus::ok) << "t = " << t;
    // After the update U is U(t + dt); compare the optimum at (x(t), T(t)) before stepping.
    if (k % 250 == 0 && k > 0) {
      const Eigen::VectorXd u_opt = batch_optimum(d, x, solver.horizon_length(t), s.N);
      Eigen::VectorXd u_now(s.N);
      for (int i = 0; i < s.N; ++i) u_now[i] = solver.decision()[3 * i];
      // U(t + dt) = U(t) + U_dot dt: compare with the optimum at t + dt, x(t + dt).
      State x_next = x;
      const double a = solver.control()[0] / kMass - kGravity;
      x_next += s.dt * State(x[1] + 0.5 * a * s.dt, a);
      const Eigen::VectorXd u_opt_next = batch_optimum(d, x_next, solver.horizon_length(t + s.dt), s.N);
      worst = std::max(worst, (u_now - u_opt_next).cwiseAbs().maxCoeff());
      EXPECT_LT((u_now - u_opt_next).cwiseAbs().maxCoeff(), 1e-4) << "t = " << t;
      EXPECT_LT((u_opt - u_opt_next).cwiseAbs().maxCoeff(), 0.1);  // the optimum does move
      ++checks;
    }
    // Plant: exact zero-order-hold step of the double integrator with u_0(t).
    const double acc = solver.control()[0] / kMass - kGravity;
    x = State(x[0] + s.dt * x[1] + 0.5 * acc * s.dt * s.dt, x[1] + acc * s.dt);
  }
  EXPECT_EQ(checks, 12);
  RecordProperty("worst_control_error", std::to_string(worst));
  EXPECT_LT(std::abs(x[0]), 0.05);  // and the closed loop regulates z to 0
}

}  // namespace
}  // namespace test_lq
}  // namespace hexmpc
