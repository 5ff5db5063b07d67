#pragma once
// The C/GMRES method (Ohtsuka, 2004; Sec. 3.2, Algorithm 1) for any ocp::Problem<Model, Bounds>.
//
// U = [u_0, mu_0, ..., u_{N-1}, mu_{N-1}] in the working-rotor layout (ocp/decision_layout.hpp),
// dim U = N * 3 nw. Each update solves (15) for U_dot by GMRES with forward differences, h =
// fd_step, x_dot = f(x(t), u_0(t)) (8), x1 = x + h x_dot, t1 = t + h, from the previous U_dot as
// GMRES's x0 and with U1 = U + h x0:
//   r0   = -zeta F(U, x, t) - [F(U1, x1, t1) - F(U, x, t)] / h     (b - A x0 of 15 in one difference)
//   A v  =  [F(U1 + h v, x1, t1) - F(U1, x1, t1)] / h              (dF/dU v)
// then U(t + dt) = U(t) + U_dot dt. Ohtsuka's standard form differences A v about F(U, x1, t1),
// which costs one more evaluation of F; the Jacobian at U1 differs from the one at U by O(h), the
// order of the differences themselves. That is kmax + 2 evaluations of F per update, each one
// forward (12a) and one backward (12b, 12c) sweep. With the stage_block preconditioner, kmax
// applications of M^-1 besides. With shooting = multiple (solver/shooting_sweeps.hpp), F also
// holds the defects of (12a)-(12c) at the unknowns X, Lambda; the products are the same
// differences of carried sweeps, and one more sweep gives X_dot and Lambda_dot after GMRES (kmax +
// 2 sweeps and one stage-wise residual per update). All buffers are allocated in the constructor;
// update() does not allocate.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "model/types.hpp"
#include "ocp/decision_layout.hpp"
#include "solver/gmres.hpp"
#include "solver/shooting_sweeps.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/stage_block_preconditioner.hpp"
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
        U_shifted_(dim_),
        F_(dim_),
        F_shifted_(dim_),
        residual_(dim_),
        multiple_(settings.shooting == Shooting::multiple),
        sweeps_(settings.N, m_, multiple_),
        parameters_(settings.N + 1),
        parameters_shifted_(settings.N + 1),
        gmres_(dim_, settings.kmax, settings.preconditioner == Preconditioner::stage_block),
        corrections_enabled_(settings.method == Method::converged || settings.safeguard_corrections > 0),
        step_(corrections_enabled_ ? dim_ : 0),
        U_line_(corrections_enabled_ ? dim_ : 0),
        F_line_(corrections_enabled_ ? dim_ : 0),
        minus_F_(corrections_enabled_ ? dim_ : 0),
        correction_gmres_(corrections_enabled_ ? dim_ : 1, corrections_enabled_ ? settings.correction_kmax : 1,
                          corrections_enabled_ && settings.preconditioner == Preconditioner::stage_block),
        dX_(multiple_ ? settings.N + 1 : 0),
        dLambda_(multiple_ ? settings.N + 1 : 0),
        X_try_(multiple_ && corrections_enabled_ ? settings.N + 1 : 0),
        Lambda_try_(X_try_.size()),
        defect_X_try_(X_try_.size()),
        defect_Lambda_try_(X_try_.size()),
        preconditioner_(settings.preconditioner == Preconditioner::stage_block ? settings.N : 0,
                        problem.working_count()) {
    // Index 0 of these is never computed; zero, it stays finite when a swap moves it into X.
    for (auto* v : {&dX_, &dLambda_, &X_try_, &Lambda_try_, &defect_X_try_, &defect_Lambda_try_}) {
      for (State& x : *v) x.setZero();
    }
  }

  /// Algorithm 1, step 1: Newton on (17) at T = 0, u_0(0) and mu_0(0) replicated over the
  /// horizon, U_dot = 0. T(t) of (16) counts from t0.
  InitialResult initialize(double t0, const State& x0) {
    InitialResult result;
    t0_ = t0;
    ocp::StageVector stage = problem_.initial_stage_guess();
    const ZeroHorizonNewtonResult newton =
        solve_zero_horizon(problem_, x0, problem_.parameter(t0), settings_.newton_tolerance,
                           settings_.newton_max_iterations, stage);
    result.converged = newton.converged;
    result.iterations = newton.iterations;
    result.residual_norm = newton.residual_norm;
    for (int i = 0; i < settings_.N; ++i) U_.segment(i * m_, m_) = stage;
    U_dot_.setZero();
    fill_parameters(t0, parameters_);
    // Multiple shooting starts from the single-shooting X, Lambda of this U: no defects.
    const ModelStatus s = sweep(t0, x0, U_, parameters_, 0.0, F_);
    if (multiple_) sweeps_.adopt_sweep();
    resync_ = false;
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
    if (residual_at(t, x, F_) != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      return result;
    }
    opt_error_ = result.optimality_error = norm_with_defects(F_);
    result.defect_norm = defect_norm();
    if (settings_.restart_threshold > 0.0 && !(opt_error_ <= settings_.restart_threshold)) {
      // The restart: the start-up (17) at x(t), T(t) = 0 from here (initialize() leaves
      // parameters_ and F_ = F(U, x, t) for the new t0 = t). result.optimality_error keeps the
      // residual the continuation had reached (the summary's max_opt_error shows it); the
      // residual limit then judges the restarted U, not the lost one.
      result.restarted = true;
      const InitialResult r = initialize(t, x);
      if (r.status != UpdateStatus::ok) {
        result.status = r.status;
        return result;
      }
    }
    if (!std::isfinite(result.optimality_error) && !result.restarted) return locate_non_finite(result);
    if (result.optimality_error > settings_.residual_limit && !result.restarted) {
      result.status = UpdateStatus::residual_limit;
      return result;
    }
    if (settings_.safeguard_corrections > 0 && !result.restarted && opt_error_ > settings_.safeguard_threshold) {
      // The residual safeguard: damped Newton-GMRES on F(U, x, t) = 0 before the continuation
      // step, which then starts from the corrected U (and F_ = F(U, x, t) of it).
      result.safeguard_fired = true;
      result.correction = correct_at(t, x, settings_.safeguard_corrections, settings_.safeguard_threshold);
      if (!std::isfinite(result.correction.final_norm)) return locate_non_finite(result);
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
    // Multiple shooting: the defects decay as exp(-zeta t) too, a carry of 1 - h zeta per sweep.
    const double carry = multiple_ ? 1.0 - h * settings_.zeta : 0.0;
    // The base point of the products: U1 = U + h U_dot with the previous U_dot, GMRES's x0.
    U_shifted_ = U_ + h * U_dot_;
    ModelStatus status = sweep(t1, x1, U_shifted_, parameters_shifted_, carry, F_shifted_);
    const double inv_h = 1.0 / h;
    // r0 = b - A x0 = -zeta F - [F(U1, x1, t1) - F(U, x, t)] / h, (15) with A x0 folded in.
    residual_ = -settings_.zeta * F_ - (F_shifted_ - F_) * inv_h;
    auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      U_trial_ = U_shifted_ + h * v;
      if (sweep(t1, x1, U_trial_, parameters_shifted_, carry, out) != ModelStatus::ok) status = ModelStatus::singular;
      out = (out - F_shifted_) * inv_h;
    };
    result.gmres = solve_linear(gmres_, product, residual_, U_dot_);
    if (multiple_ && status == ModelStatus::ok && U_dot_.allFinite()) {
      // X_dot, Lambda_dot of the condensed state and costate blocks: the carried sweep to
      // (U + h U_dot) from x1 at t1 is (X + h X_dot, Lambda + h Lambda_dot).
      U_trial_ = U_ + h * U_dot_;
      if (sweep(t1, x1, U_trial_, parameters_shifted_, carry, residual_) != ModelStatus::ok) {
        status = ModelStatus::singular;
      }
      sweeps_.difference_from_sweep(inv_h, dX_, dLambda_);
    }
    if (status != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      U_dot_.setZero();
      return result;
    }
    if (!U_dot_.allFinite() || (multiple_ && !rates_finite())) {
      U_dot_.setZero();
      return non_finite(result, NonFiniteSource::update_direction, -1);
    }
    double step_scale = settings_.dt;
    if (settings_.step_limit > 0.0) {
      const double largest = settings_.dt * U_dot_.lpNorm<Eigen::Infinity>();
      if (largest > settings_.step_limit) {
        step_scale *= settings_.step_limit / largest;
        result.step_limited = true;
      }
    }
    U_ += step_scale * U_dot_;  // U(t + dt) = U(t) + U_dot dt
    if (multiple_) sweeps_.advance(step_scale, dX_, dLambda_);
    return result;
  }

  /// Damped Newton-GMRES on F(U, x, t) = 0 at the fixed (x, t), from the current U: at most
  /// max_steps steps, stopping once ||F||_2 <= tolerance. Each step solves (dF/dU) dU = -F by
  /// correction_kmax GMRES iterations with forward-difference products about U (h = fd_step) and
  /// the solver's preconditioner, then halves the step until ||F|| falls (Armijo, at most 10
  /// halvings); a step that does not make ||F|| fall is not taken and ends the corrections. U_dot
  /// is kept (the next continuation update starts GMRES from it). With multiple shooting the
  /// step is in (U, X, Lambda), condensed as the continuation's, and ||F|| includes the defects.
  /// Throws std::logic_error unless corrections_enabled().
  CorrectionResult correct(double t, const State& x, int max_steps, double tolerance) {
    if (!corrections_enabled_) {
      throw std::logic_error("CgmresSolver::correct needs method converged or safeguard_corrections > 0");
    }
    fill_parameters(t, parameters_);
    CorrectionResult r;
    if (residual_at(t, x, F_) != ModelStatus::ok) {
      r.initial_norm = r.final_norm = std::numeric_limits<double>::quiet_NaN();
      return r;
    }
    return correct_at(t, x, max_steps, tolerance);
  }

  /// Whether correct() may be called: the converged method, or the safeguard on.
  bool corrections_enabled() const { return corrections_enabled_; }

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
  /// Replaces U (a warm start, or a test's chosen point); U_dot is reset to 0. With multiple
  /// shooting, X and Lambda are simulated afresh from U (no defects) at the next update or correct().
  void set_decision(const Eigen::VectorXd& U) {
    U_ = U;
    U_dot_.setZero();
    resync_ = multiple_;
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
  /// With multiple shooting: F_U at (U, X, Lambda), and defect_norm() is that of its defects.
  ModelStatus evaluate_optimality_residual(double t, const State& x, Eigen::VectorXd& F) {
    fill_parameters(t, parameters_);
    return residual_at(t, x, F);
  }

  /// Multiple shooting: sqrt(sum ||F_X,i||^2 + ||F_Lambda,i||^2) at the last residual (0 for single
  /// shooting). optimality_error() includes it.
  double defect_norm() const { return multiple_ ? std::sqrt(sweeps_.defect_squared_norm()) : 0.0; }
  /// Multiple shooting's unknowns x_1..x_N, lambda_1..lambda_N (index 0 unused); empty otherwise.
  const std::vector<State>& shooting_states() const { return sweeps_.X(); }
  const std::vector<State>& shooting_costates() const { return sweeps_.Lambda(); }
  /// Multiple shooting: F_X,i (i = 0..N-1) and F_Lambda,i (i = 1..N) at the last residual.
  const std::vector<State>& shooting_state_defects() const { return sweeps_.defect_X(); }
  const std::vector<State>& shooting_costate_defects() const { return sweeps_.defect_Lambda(); }
  /// Multiple shooting: replaces X and Lambda (N + 1 entries each, index 0 unused), a warm start
  /// from a known trajectory or a test's chosen point; their defects count from the next residual.
  /// Throws std::invalid_argument for single shooting or the wrong length.
  void set_shooting_trajectories(const std::vector<State>& X, const std::vector<State>& Lambda) {
    const std::size_t n = static_cast<std::size_t>(settings_.N) + 1;
    if (!multiple_ || X.size() != n || Lambda.size() != n) {
      throw std::invalid_argument("set_shooting_trajectories needs shooting = multiple and N + 1 states each");
    }
    sweeps_.set_trajectories(X, Lambda);
    resync_ = false;
  }

 private:
  /// correct() once parameters_ hold p(t + i dtau) and F_ = F(U_, x, t).
  CorrectionResult correct_at(double t, const State& x, int max_steps, double tolerance) {
    CorrectionResult r;
    double norm = r.initial_norm = norm_with_defects(F_);
    const double h = settings_.fd_step, inv_h = 1.0 / h;
    // Multiple shooting: the Newton step dz = (dU, dX, dLambda) takes the defects D to 0,
    // F_X(z + s dz) = (1 - s) F_X to first order, so a sweep from x with U + s dU that carries
    // 1 - s of D is (X + s dX, Lambda + s dLambda). GMRES solves for dU the condensed
    //   (dF_U/dU) dU = -F_U - J_D D,
    // J_D D the response of F_U to the defects. Its products difference sweeps that carry all of
    // D (they reproduce X, Lambda at dU = 0: F_line_ is their base). J_D D and (dX, dLambda) are
    // differences of sizes far from h: over steps scaled to the defects and to dU
    // (kShootingStep / size, at most 1), so that rounding in the sweeps does not bound the
    // residual Newton can reach, as a step h would at about 1e-6.
    const Eigen::VectorXd& base = multiple_ ? F_line_ : F_;
    const double carry = multiple_ ? 1.0 : 0.0;
    while (std::isfinite(norm) && norm > tolerance && r.steps < max_steps) {
      ModelStatus status = ModelStatus::ok;
      if (multiple_) {
        const double s = scaled_step(defect_norm());
        if (sweep(t, x, U_, parameters_, 1.0 - s, F_shifted_) != ModelStatus::ok ||
            sweep(t, x, U_, parameters_, 1.0, F_line_) != ModelStatus::ok) {
          break;
        }
        minus_F_ = -F_ - (F_shifted_ - F_) / s;
      } else {
        minus_F_ = -F_;
      }
      auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
        U_trial_ = U_ + h * v;
        if (sweep(t, x, U_trial_, parameters_, carry, out) != ModelStatus::ok) status = ModelStatus::singular;
        out = (out - base) * inv_h;
      };
      step_.setZero();
      const GmresResult g = solve_linear(correction_gmres_, product, minus_F_, step_);
      r.gmres_iterations += g.iterations;
      if (status != ModelStatus::ok || !step_.allFinite()) break;
      if (multiple_) {  // the step's X and Lambda parts
        const double s = scaled_step(std::max(step_.norm(), defect_norm()));
        U_trial_ = U_ + s * step_;
        if (sweep(t, x, U_trial_, parameters_, 1.0 - s, F_line_) != ModelStatus::ok) break;
        sweeps_.difference_from_sweep(1.0 / s, dX_, dLambda_);
        if (!rates_finite()) break;
      }
      double a = 1.0, trial_norm = norm;
      bool accepted = false;
      for (int halving = 0; halving <= 10; ++halving, a *= 0.5) {
        U_line_ = U_ + a * step_;
        if (multiple_) {
          sweeps_.offset(a, dX_, dLambda_, X_try_, Lambda_try_);
          if (sweeps_.residual(problem_, horizon_length(t) / settings_.N, x, U_line_, parameters_, X_try_,
                               Lambda_try_, F_line_, defect_X_try_, defect_Lambda_try_) != ModelStatus::ok) {
            continue;
          }
          trial_norm = std::sqrt(F_line_.squaredNorm() +
                                 sweeps_.defect_squared_norm(defect_X_try_, defect_Lambda_try_));
        } else {
          if (sweep(t, x, U_line_, parameters_, 0.0, F_line_) != ModelStatus::ok) continue;
          trial_norm = F_line_.norm();
        }
        if (trial_norm < (1.0 - 1e-4 * a) * norm) {
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
      U_.swap(U_line_);
      F_.swap(F_line_);
      if (multiple_) sweeps_.swap_in(X_try_, Lambda_try_, defect_X_try_, defect_Lambda_try_);
      norm = trial_norm;
      ++r.steps;
    }
    // F_ = F(U_, x, t) throughout (with its defects): only accepted steps replace it (the sweeps'
    // x_i, lambda_i may be those of a rejected trial).
    r.final_norm = norm;
    r.converged = norm <= tolerance;
    return r;
  }

  /// p_i = p(t + i dtau), dtau = T(t) / N.
  void fill_parameters(double t, std::vector<typename Problem::Parameter>& out) const {
    const double dtau = horizon_length(t) / settings_.N;
    for (int i = 0; i <= settings_.N; ++i) out[i] = problem_.parameter(t + i * dtau);
  }

  /// (12a)-(12e) and (13) for U from x at t: one forward sweep (12a) of
  /// Problem::prediction_stage and one backward sweep of Problem::optimality_stage_and_costate,
  /// which gives F_i (12d, 12e) and H_x^T (12b) together; carry != 0 subtracts that much of the
  /// defects in each step (multiple shooting, shooting_sweeps.hpp).
  ModelStatus sweep(double t, const State& x, const Eigen::VectorXd& U,
                    const std::vector<typename Problem::Parameter>& p, double carry, Eigen::Ref<Eigen::VectorXd> F) {
    return sweeps_.carried_sweep(problem_, horizon_length(t) / settings_.N, x, U, p, carry, F);
  }

  /// F at the current unknowns, parameters_ = p(t + i dtau): single shooting's F(U, x, t), or
  /// multiple shooting's F_U at (U, X, Lambda) and its defects (simulated afresh after
  /// set_decision()).
  ModelStatus residual_at(double t, const State& x, Eigen::Ref<Eigen::VectorXd> F) {
    if (!multiple_) return sweep(t, x, U_, parameters_, 0.0, F);
    if (resync_) {
      if (sweep(t, x, U_, parameters_, 0.0, F) != ModelStatus::ok) return ModelStatus::singular;
      sweeps_.adopt_sweep();
      resync_ = false;
    }
    return sweeps_.residual(problem_, horizon_length(t) / settings_.N, x, U_, parameters_, F);
  }

  /// ||F||_2 with multiple shooting's defects.
  double norm_with_defects(const Eigen::VectorXd& F) const {
    return multiple_ ? std::sqrt(F.squaredNorm() + sweeps_.defect_squared_norm()) : F.norm();
  }

  /// The step of a difference along a direction of this size: kShootingStep / size, at most 1.
  static double scaled_step(double size) {
    return size > kShootingStep ? kShootingStep / size : 1.0;
  }
  static constexpr double kShootingStep = 1e-6;

  bool rates_finite() const {
    for (int i = 1; i <= settings_.N; ++i) {
      if (!dX_[i].allFinite() || !dLambda_[i].allFinite()) return false;
    }
    return true;
  }

  /// GMRES on A s = rhs from s (the initial guess, overwritten by the solution), right-
  /// preconditioned by the stage blocks at U (A M^-1 y = rhs, s = M^-1 y) with stage_block.
  template <class Product>
  GmresResult solve_linear(MatrixFreeGmres& gmres, const Product& product, const Eigen::VectorXd& rhs,
                           Eigen::VectorXd& s) {
    if (settings_.preconditioner != Preconditioner::stage_block) return gmres.solve_from_residual(product, rhs, s);
    preconditioner_.factor(problem_, U_);
    auto apply_inverse = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      preconditioner_.apply_inverse(v, out);
    };
    return gmres.solve_right_preconditioned_from_residual(product, apply_inverse, rhs, s);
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
    // Multiple shooting: its unknowns x_1..x_N, lambda_1..lambda_N (x_0 is the measured state).
    const std::vector<State>& xs = multiple_ ? sweeps_.X() : sweeps_.xs();
    const std::vector<State>& lambdas = multiple_ ? sweeps_.Lambda() : sweeps_.lambdas();
    for (int i = multiple_ ? 1 : 0; i <= N; ++i) {
      if (!xs[i].allFinite()) return non_finite(r, NonFiniteSource::state_prediction, i);
    }
    for (int i = N; i >= 1; --i) {
      if (!lambdas[i].allFinite()) return non_finite(r, NonFiniteSource::costate, i);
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
  Eigen::VectorXd U_, U_dot_, U_trial_, U_shifted_, F_, F_shifted_;
  Eigen::VectorXd residual_;  // r0 of GMRES
  bool multiple_;             // shooting = multiple
  bool resync_ = false;       // multiple shooting: X, Lambda to simulate afresh (set_decision())
  ShootingSweeps<Problem> sweeps_;
  std::vector<typename Problem::Parameter> parameters_, parameters_shifted_;
  MatrixFreeGmres gmres_;
  bool corrections_enabled_;
  Eigen::VectorXd step_, U_line_, F_line_, minus_F_;  // Newton-GMRES corrections (correct())
  MatrixFreeGmres correction_gmres_;
  // Multiple shooting: X_dot, Lambda_dot (or a Newton step's parts), and a line-search trial.
  std::vector<State> dX_, dLambda_, X_try_, Lambda_try_, defect_X_try_, defect_Lambda_try_;
  StageBlockPreconditioner preconditioner_;  // sized for N stages with stage_block, else empty
};

}  // namespace hexmpc::solver
