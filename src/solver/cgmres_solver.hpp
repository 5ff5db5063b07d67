#pragma once
// The C/GMRES method (Ohtsuka, 2004; Sec. 3.2, Algorithm 1) for any ocp::Problem<Model>.
//
// U = [u_0, mu_0, ..., u_{N-1}, mu_{N-1}] in the working-rotor layout (ocp/decision_layout.hpp),
// dim U = N * 3 nw. Each update solves (15) for U_dot by GMRES with the forward-difference
// products of Ohtsuka's standard form, with h = fd_step, x_dot = f(x(t), u_0(t)) (8), and
// x1 = x + h x_dot, t1 = t + h:
//   b    = -zeta F(U, x, t) - [F(U, x1, t1) - F(U, x, t)] / h              (right side of 15)
//   A v  =  [F(U + h v, x1, t1) - F(U, x1, t1)] / h                      (dF/dU v)
// starting GMRES from the previous U_dot; then U(t + dt) = U(t) + U_dot dt. That is kmax + 3
// evaluations of F per update, each one forward (12a) and one backward (12b, 12c) sweep.
// All buffers are allocated in the constructor; update() does not allocate.
#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "model/types.hpp"
#include "ocp/decision_layout.hpp"
#include "solver/gmres.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/zero_horizon_newton.hpp"

namespace hexmpc::solver {

using model::ModelStatus;

template <class Problem>
class CgmresSolver {
 public:
  using State = typename Problem::State;
  static constexpr int nx = Problem::nx;

  /// Throws ParameterError when the settings are invalid for this problem (validate()).
  CgmresSolver(const Problem& problem, const SolverSettings& settings)
      : problem_(problem),
        settings_((validate(settings, settings.N * problem.stage_dimension()), settings)),
        m_(problem.stage_dimension()),
        dim_(settings.N * m_),
        U_(Eigen::VectorXd::Zero(dim_)),
        U_dot_(Eigen::VectorXd::Zero(dim_)),
        U_trial_(dim_),
        F_(dim_),
        F_shifted_(dim_),
        b_(dim_),
        xs_(nx, settings.N + 1),
        lambdas_(nx, settings.N + 1),
        parameters_(settings.N + 1),
        parameters_shifted_(settings.N + 1),
        gmres_(dim_, settings.kmax),
        y_(dim_),
        z_(dim_),
        blocks_(settings.preconditioner == Preconditioner::stage_block ? settings.N : 0, ocp::StageMatrix(m_, m_)),
        lus_(settings.preconditioner == Preconditioner::stage_block ? settings.N : 0,
             Eigen::PartialPivLU<ocp::StageMatrix>(m_)) {}

  /// Algorithm 1, step 1: Newton on (17) at T = 0, u_0(0) and mu_0(0) replicated over the
  /// horizon, U_dot = 0. T(t) of (16) counts from t0.
  InitialResult initialize(double t0, const State& x0) {
    InitialResult result;
    t0_ = t0;
    ocp::StageVector stage = problem_.initial_stage_guess();
    const ZeroHorizonNewtonResult newton = solve_zero_horizon(
        problem_, x0, problem_.parameter(t0), settings_.newton_tolerance, settings_.newton_max_iterations, stage);
    result.converged = newton.converged;
    result.iterations = newton.iterations;
    result.residual_norm = newton.residual_norm;
    for (int i = 0; i < settings_.N; ++i) U_.segment(i * m_, m_) = stage;
    U_dot_.setZero();
    fill_parameters(t0, parameters_);
    const ModelStatus s = optimality_residual(t0, x0, U_, parameters_, F_);
    opt_error_ = result.optimality_error = F_.norm();
    if (s != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
    } else if (!std::isfinite(opt_error_) || !std::isfinite(newton.residual_norm)) {
      result.status = UpdateStatus::non_finite;
    }
    return result;
  }

  /// Algorithm 1, steps 3-4 at time t with the measured x(t): U(t) -> U(t + dt). When the status
  /// is not ok, U and U_dot are left unchanged.
  UpdateResult update(double t, const State& x) {
    UpdateResult result;
    if (!x.allFinite()) return non_finite(result, NonFiniteSource::measured_state, -1);
    fill_parameters(t, parameters_);
    if (optimality_residual(t, x, U_, parameters_, F_) != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      return result;
    }
    opt_error_ = result.optimality_error = F_.norm();
    if (!std::isfinite(opt_error_)) return locate_non_finite(result);
    if (opt_error_ > settings_.residual_limit) {
      result.status = UpdateStatus::residual_limit;
      return result;
    }
    const double h = settings_.fd_step;
    State x_dot;
    if (problem_.dynamics(x, U_.head(m_), x_dot) != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      return result;
    }
    const State x1 = x + h * x_dot;
    const double t1 = t + h;
    fill_parameters(t1, parameters_shifted_);
    ModelStatus status = optimality_residual(t1, x1, U_, parameters_shifted_, F_shifted_);
    b_ = -settings_.zeta * F_ - (F_shifted_ - F_) / h;  // right side of (15)
    auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      U_trial_ = U_ + h * v;
      if (optimality_residual(t1, x1, U_trial_, parameters_shifted_, out) != ModelStatus::ok) {
        status = ModelStatus::singular;
      }
      out = (out - F_shifted_) / h;
    };
    if (settings_.preconditioner == Preconditioner::stage_block) {
      factor_stage_blocks();
      // Right preconditioning: y = M U_dot (warm start), solve (A M^-1) y = b, U_dot = M^-1 y.
      for (int i = 0; i < settings_.N; ++i) y_.segment(i * m_, m_).noalias() = blocks_[i] * U_dot_.segment(i * m_, m_);
      auto preconditioned = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
        apply_inverse(v, z_);
        product(z_, out);
      };
      result.gmres = gmres_.solve(preconditioned, b_, y_);
      apply_inverse(y_, U_dot_);
    } else {
      result.gmres = gmres_.solve(product, b_, U_dot_);
    }
    if (status != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      U_dot_.setZero();
      return result;
    }
    if (!U_dot_.allFinite()) {
      U_dot_.setZero();
      return non_finite(result, NonFiniteSource::update_direction, -1);
    }
    U_ += settings_.dt * U_dot_;  // U(t + dt) = U(t) + U_dot dt
    return result;
  }

  /// u(t) = u_0(t), Algorithm 1 step 2: the six thrusts, stopped rotors 0.
  Thrusts control() const { return problem_.layout().thrusts(U_.head(m_)); }
  /// u'_0(t) of (19), stopped rotors 0.
  Thrusts dummy_inputs() const { return problem_.layout().dummy_inputs(U_.head(m_)); }
  /// mu_0(t), stopped rotors 0.
  Thrusts multipliers() const { return problem_.layout().multipliers(U_.head(m_)); }
  /// ||F(U(t), x(t), t)||_2 of the last update (its start) or of initialize().
  double optimality_error() const { return opt_error_; }
  int decision_dimension() const { return dim_; }
  const Eigen::VectorXd& decision() const { return U_; }
  /// Replaces U (a warm start, or a test's chosen point); U_dot is reset to 0.
  void set_decision(const Eigen::VectorXd& U) {
    U_ = U;
    U_dot_.setZero();
  }
  const Eigen::VectorXd& decision_rate() const { return U_dot_; }
  const Problem& problem() const { return problem_; }
  const SolverSettings& settings() const { return settings_; }

  /// T(t) = Tf (1 - exp(-alpha (t - t0))) of (16), 0 before t0.
  double horizon_length(double t) const {
    const double elapsed = t - t0_;
    return elapsed > 0.0 ? settings_.Tf * (1.0 - std::exp(-settings_.alpha * elapsed)) : 0.0;
  }

  /// F(U, x, t) of (13) into F by one forward (12a) and one backward (12b, 12c) sweep, for the
  /// current U. An extra evaluation for tests and diagnostics; update() does not call it.
  ModelStatus evaluate_optimality_residual(double t, const State& x, Eigen::VectorXd& F) {
    fill_parameters(t, parameters_);
    return optimality_residual(t, x, U_, parameters_, F);
  }

 private:
  /// p_i = p(t + i dtau), dtau = T(t) / N.
  void fill_parameters(double t, std::vector<typename Problem::Parameter>& out) const {
    const double dtau = horizon_length(t) / settings_.N;
    for (int i = 0; i <= settings_.N; ++i) out[i] = problem_.parameter(t + i * dtau);
  }

  /// (12a)-(12e) and (13): the predicted states and costates for U, and F into `F`.
  ModelStatus optimality_residual(double t, const State& x, const Eigen::VectorXd& U,
                                  const std::vector<typename Problem::Parameter>& p, Eigen::Ref<Eigen::VectorXd> F) {
    const int N = settings_.N;
    const double dtau = horizon_length(t) / N;
    bool ok = true;
    State xi = x, dx;
    xs_.col(0) = xi;
    for (int i = 0; i < N; ++i) {  // (12a)
      ok &= problem_.dynamics(xi, U.segment(i * m_, m_), dx) == ModelStatus::ok;
      xi += dtau * dx;
      xs_.col(i + 1) = xi;
    }
    State lambda, hx;
    problem_.terminal_cost_x(xi, p[N], lambda);  // (12c)
    lambdas_.col(N) = lambda;
    for (int i = N - 1; i >= 0; --i) {
      xi = xs_.col(i);
      const auto Ui = U.segment(i * m_, m_);
      ok &= problem_.optimality_stage(xi, lambda, Ui, p[i], F.segment(i * m_, m_)) == ModelStatus::ok;  // (12d, e)
      if (i == 0) break;  // lambda_0 is not needed
      ok &= problem_.hamiltonian_x(xi, lambda, Ui, p[i], hx) == ModelStatus::ok;
      lambda += dtau * hx;  // (12b): lambda_i = lambda_{i+1} + H_x^T dtau
      lambdas_.col(i) = lambda;
    }
    return ok ? ModelStatus::ok : ModelStatus::singular;
  }

  /// The stage blocks dF_i/dU_i at the current U and their LU factors (stage_block).
  void factor_stage_blocks() {
    for (int i = 0; i < settings_.N; ++i) {
      problem_.optimality_stage_jacobian(U_.segment(i * m_, m_), blocks_[i]);
      lus_[i].compute(blocks_[i]);
    }
  }

  /// out = M^-1 v, stage by stage.
  void apply_inverse(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd& out) {
    for (int i = 0; i < settings_.N; ++i) {
      stage_rhs_ = v.segment(i * m_, m_);
      stage_sol_ = lus_[i].solve(stage_rhs_);
      out.segment(i * m_, m_) = stage_sol_;
    }
  }

  UpdateResult& non_finite(UpdateResult& r, NonFiniteSource where, int stage) const {
    r.status = UpdateStatus::non_finite;
    r.non_finite = where;
    r.non_finite_stage = stage;
    return r;
  }

  /// After a non-finite F(U, x, t): the first place, in the order of the sweeps, that was not.
  UpdateResult& locate_non_finite(UpdateResult& r) const {
    const int N = settings_.N;
    for (int i = 0; i < N; ++i) {
      if (!U_.segment(i * m_, m_).allFinite()) return non_finite(r, NonFiniteSource::decision, i);
    }
    for (int i = 0; i <= N; ++i) {
      if (!xs_.col(i).allFinite()) return non_finite(r, NonFiniteSource::state_prediction, i);
    }
    for (int i = N; i >= 1; --i) {
      if (!lambdas_.col(i).allFinite()) return non_finite(r, NonFiniteSource::costate, i);
    }
    for (int i = N - 1; i >= 0; --i) {
      if (!F_.segment(i * m_, m_).allFinite()) return non_finite(r, NonFiniteSource::optimality_residual, i);
    }
    return non_finite(r, NonFiniteSource::optimality_residual, -1);
  }

  Problem problem_;
  SolverSettings settings_;
  int m_, dim_;
  double t0_ = 0.0;
  double opt_error_ = 0.0;
  Eigen::VectorXd U_, U_dot_, U_trial_, F_, F_shifted_, b_;
  Eigen::Matrix<double, nx, Eigen::Dynamic> xs_, lambdas_;  // x_i, lambda_i of (12a)-(12c)
  std::vector<typename Problem::Parameter> parameters_, parameters_shifted_;
  MatrixFreeGmres gmres_;
  Eigen::VectorXd y_, z_;                            // preconditioned unknown, M^-1 v
  std::vector<ocp::StageMatrix> blocks_;             // dF_i/dU_i (stage_block only)
  std::vector<Eigen::PartialPivLU<ocp::StageMatrix>> lus_;
  ocp::StageVector stage_rhs_, stage_sol_;
};

}  // namespace hexmpc::solver
