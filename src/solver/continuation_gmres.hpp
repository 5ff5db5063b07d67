#pragma once
// The C/GMRES method (Ohtsuka, 2004; Sec. 3.2, Algorithm 1) on one shooting type Nlp
// (SingleShootingNlp or MultipleShootingNlp), for any ocp::Problem<Model, Bounds>.
//
// U = [u_0, mu_0, ..., u_{N-1}, mu_{N-1}] in the working-rotor layout (ocp/decision_layout.hpp),
// dim U = N * 3 nw. Each update solves (15) for U_dot by GMRES with forward differences, h =
// fd_step, x_dot = f(x(t), u_0(t)) (8), x1 = x + h x_dot, t1 = t + h, from the previous U_dot as
// GMRES's x0 and with U1 = U + h x0:
//   r0   = -zeta F(U, x, t) - [F(U1, x1, t1) - F(U, x, t)] / h     (b - A x0 of 15 in one difference)
//   A v  =  [F(U1 + h v, x1, t1) - F(U1, x1, t1)] / h              (dF/dU v)
// then U(t + dt) = U(t) + U_dot dt. Ohtsuka's standard form differences A v about F(U, x1, t1),
// which costs one more evaluation of F; the Jacobian at U1 differs from the one at U by O(h), the
// order of the differences themselves. That is k + 2 evaluations of F per update, k <= kmax the
// GMRES iterations (kmax, or fewer with gmres_tolerance), each one forward (12a) and one backward
// (12b, 12c) sweep. With the stage_block preconditioner, k applications of M^-1 besides. With
// multiple shooting, F also holds the defects of (12a)-(12c) at the unknowns X, Lambda; the
// products are the same differences of carried sweeps, and one more sweep gives X_dot and
// Lambda_dot after GMRES (k + 2 sweeps and one stage-wise residual per update). The AcceptancePolicy judges
// each update's start and scales its step. All buffers are allocated in the constructor; update() does not
// allocate.
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "model/types.hpp"
#include "ocp/decision_layout.hpp"
#include "solver/acceptance_policy.hpp"
#include "solver/gmres.hpp"
#include "solver/newton_corrections.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/stage_block_preconditioner.hpp"
#include "solver/zero_horizon_newton.hpp"

namespace hexmpc::solver {

using model::ModelStatus;

template <class Problem, class Nlp>
class ContinuationGmres {
 public:
  using State = typename Problem::State;
  using Parameters = typename Nlp::Parameters;

  /// The settings are validate()d by the caller (CgmresSolver).
  ContinuationGmres(const Problem& problem, const SolverSettings& settings)
      : problem_(problem),
        settings_(settings),
        stage_dimension_(problem.stage_dimension()),
        dimension_(settings.N * stage_dimension_),
        policy_(settings),
        U_(Eigen::VectorXd::Zero(dimension_)),
        U_dot_(Eigen::VectorXd::Zero(dimension_)),
        U_trial_(dimension_),
        U_shifted_(dimension_),
        F_(dimension_),
        F_shifted_(dimension_),
        residual_(dimension_),
        nlp_(settings.N, stage_dimension_, solver::corrections_enabled(settings)),
        parameters_(settings.N + 1),
        parameters_shifted_(settings.N + 1),
        gmres_(dimension_, settings.kmax, preconditioned(), settings.gmres_tolerance),
        preconditioner_(preconditioned() ? settings.N : 0, problem.working_count()) {
    if (solver::corrections_enabled(settings)) corrections_.emplace(dimension_, settings);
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
    for (int i = 0; i < settings_.N; ++i) U_.segment(i * stage_dimension_, stage_dimension_) = stage;
    U_dot_.setZero();
    fill_parameters(t0, parameters_);
    const ModelStatus status = nlp_.start(problem_, dtau_at(t0), x0, U_, parameters_, F_);
    opt_error_ = result.optimality_error = F_.norm();
    if (status != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
    } else if (!std::isfinite(opt_error_) || !std::isfinite(newton.residual_norm)) {
      result.status = UpdateStatus::non_finite;
    }
    return result;
  }

  /// Algorithm 1, steps 3-4 at time t with the measured x(t): U(t) -> U(t + dt). When the status
  /// is not ok, U and U_dot are left unchanged.
  UpdateResult update(double t, const State& x) {
    const long evaluations_before = nlp_.evaluations();
    UpdateResult result;
    run_update(t, x, result);
    result.evaluations = nlp_.evaluations() - evaluations_before;
    result.path = result.restarted         ? UpdatePath::restart
                  : result.safeguard_fired ? UpdatePath::safeguard
                                           : UpdatePath::continuation;
    return result;
  }

  /// Damped Newton-GMRES on F(U, x, t) = 0 at the fixed (x, t), from the current U
  /// (newton_corrections.hpp): at most max_steps steps, stopping once ||F||_2 <= tolerance. U_dot
  /// is kept (the next continuation update starts GMRES from it). Throws std::logic_error unless
  /// corrections_enabled().
  CorrectionResult correct(double t, const State& x, int max_steps, double tolerance) {
    if (!corrections_) {
      throw std::logic_error("CgmresSolver::correct needs method converged or safeguard_corrections > 0");
    }
    fill_parameters(t, parameters_);
    const long evaluations_before = nlp_.evaluations();
    CorrectionResult result;
    if (nlp_.residual(problem_, dtau_at(t), x, U_, parameters_, F_) != ModelStatus::ok) {
      result.initial_norm = result.final_norm = std::numeric_limits<double>::quiet_NaN();
    } else {
      result = correct_from_residual(t, x, max_steps, tolerance);
    }
    result.evaluations = nlp_.evaluations() - evaluations_before;
    return result;
  }

  bool corrections_enabled() const { return corrections_.has_value(); }

  double optimality_error() const { return opt_error_; }
  int decision_dimension() const { return dimension_; }
  const Eigen::VectorXd& decision() const { return U_; }
  void set_decision(const Eigen::VectorXd& U) {
    U_ = U;
    U_dot_.setZero();
    nlp_.mark_stale();
  }
  const Eigen::VectorXd& decision_rate() const { return U_dot_; }
  const Problem& problem() const { return problem_; }
  const SolverSettings& settings() const { return settings_; }
  Nlp& shooting() { return nlp_; }
  const Nlp& shooting() const { return nlp_; }

  /// T(t) = Tf (1 - exp(-alpha (t - t0))) of (16), 0 before t0.
  double horizon_length(double t) const {
    const double elapsed = t - t0_;
    return elapsed > 0.0 ? settings_.Tf * (1.0 - std::exp(-settings_.alpha * elapsed)) : 0.0;
  }

  /// F at the current unknowns and x at t into F (an extra evaluation for tests and diagnostics).
  ModelStatus evaluate_optimality_residual(double t, const State& x, Eigen::VectorXd& F) {
    fill_parameters(t, parameters_);
    return nlp_.residual(problem_, dtau_at(t), x, U_, parameters_, F);
  }

  /// The heap bytes of its buffers, each owner's own: U and its companions, the parameters, the
  /// GMRES, the preconditioner, the shooting type's and the corrections'.
  std::size_t allocated_bytes() const {
    const Eigen::Index doubles = U_.size() + U_dot_.size() + U_trial_.size() + U_shifted_.size() + F_.size() +
                                 F_shifted_.size() + residual_.size();
    const std::size_t parameters = parameters_.capacity() + parameters_shifted_.capacity();
    return sizeof(double) * static_cast<std::size_t>(doubles) +
           sizeof(typename Problem::Parameter) * parameters + gmres_.allocated_bytes() +
           preconditioner_.allocated_bytes() + nlp_.allocated_bytes() +
           (corrections_ ? corrections_->allocated_bytes() : 0);
  }
  /// The same for ContinuationGmres(problem, settings) with this stage dimension and number of
  /// working rotors, without building one.
  static std::size_t required_bytes(const SolverSettings& settings, int stage_dimension, int working_rotors) {
    const int dimension = settings.N * stage_dimension;
    const bool preconditioned = settings.preconditioner == Preconditioner::stage_block;
    const std::size_t points = static_cast<std::size_t>(settings.N) + 1;
    return sizeof(double) * 7 * static_cast<std::size_t>(dimension) +
           sizeof(typename Problem::Parameter) * 2 * points +
           MatrixFreeGmres::required_bytes(dimension, settings.kmax, preconditioned) +
           StageBlockPreconditioner::required_bytes(preconditioned ? settings.N : 0, working_rotors) +
           Nlp::required_bytes(settings.N, solver::corrections_enabled(settings)) +
           (solver::corrections_enabled(settings)
                ? NewtonCorrections<Problem, Nlp>::required_bytes(dimension, settings)
                : 0);
  }

 private:
  /// The point the products of (15) difference about.
  struct Prediction {
    State x1;
    double t1 = 0.0, dtau = 0.0, carry = 0.0;
    ModelStatus status = ModelStatus::ok;  // of F(U1, x1, t1)
  };

  /// update()'s steps (predict, solve (15), accept, advance), into result.
  void run_update(double t, const State& x, UpdateResult& result) {
    // F(U(t), x(t), t) of (13), judged by the policy: restart, corrections or a stop.
    if (!start_update(t, x, result)) return;
    // Predict: x1 = x + h f(x, u_0) (8), t1 = t + h, the products' base U1 = U + h U_dot.
    Prediction prediction;
    if (!predict(t, x, prediction)) {
      result.status = UpdateStatus::model_singular;
      return;
    }
    // Solve (15) for U_dot by GMRES, kmax iterations or to gmres_tolerance (and X_dot, Lambda_dot
    // with multiple shooting).
    if (solve_rates(prediction, result.gmres) != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      U_dot_.setZero();
      return;
    }
    if (!U_dot_.allFinite() || !nlp_.rates_finite()) {
      U_dot_.setZero();
      non_finite(result, NonFiniteSource::update_direction, -1);
      return;
    }
    // Accept dt U_dot, or less of it (the step limit); advance U(t + dt) = U(t) + U_dot dt.
    const double step = policy_.step_scale(U_dot_, result.step_limited);
    U_ += step * U_dot_;
    nlp_.advance(step);
  }

  bool preconditioned() const { return settings_.preconditioner == Preconditioner::stage_block; }
  double dtau_at(double t) const { return horizon_length(t) / settings_.N; }

  /// Algorithm 1, step 3: F(U, x, t) and the policy's verdict on it. False when the update
  /// stops here (result.status says why).
  bool start_update(double t, const State& x, UpdateResult& result) {
    if (!x.allFinite()) {
      non_finite(result, NonFiniteSource::measured_state, -1);
      return false;
    }
    fill_parameters(t, parameters_);
    if (nlp_.residual(problem_, dtau_at(t), x, U_, parameters_, F_) != ModelStatus::ok) {
      result.status = UpdateStatus::model_singular;
      return false;
    }
    opt_error_ = result.optimality_error = nlp_.norm(F_);
    result.defect_norm = nlp_.defect_norm();
    switch (policy_.judge(opt_error_)) {
      case AcceptancePolicy::Verdict::restart: {
        // The start-up (17) at x(t), T(t) = 0 from here (initialize() leaves parameters_ and F_ =
        // F(U, x, t) for the new t0 = t). result.optimality_error keeps the residual the
        // continuation had reached (the summary's max_opt_error shows it); the residual limit
        // then judges the restarted U, not the lost one.
        result.restarted = true;
        result.status = initialize(t, x).status;
        return result.status == UpdateStatus::ok;
      }
      case AcceptancePolicy::Verdict::non_finite:
        locate_non_finite(result);
        return false;
      case AcceptancePolicy::Verdict::over_limit:
        result.status = UpdateStatus::residual_limit;
        return false;
      case AcceptancePolicy::Verdict::correct_first:
        // The residual safeguard: damped Newton-GMRES on F(U, x, t) = 0 before the continuation
        // step, which then starts from the corrected U (and F_ = F(U, x, t) of it).
        result.safeguard_fired = true;
        result.correction =
            correct_from_residual(t, x, policy_.safeguard_corrections(), policy_.safeguard_threshold());
        if (std::isfinite(result.correction.final_norm)) return true;
        locate_non_finite(result);
        return false;
      case AcceptancePolicy::Verdict::proceed:
        break;
    }
    return true;
  }

  /// x1 = x + h x_dot (8) and t1 = t + h; U1 = U + h U_dot (the previous U_dot, GMRES's x0)
  /// and F(U1, x1, t1). False when f(x, u_0) is singular.
  bool predict(double t, const State& x, Prediction& prediction) {
    const double h = settings_.fd_step;
    State x_dot;
    if (problem_.dynamics(x, U_.head(stage_dimension_), x_dot) != ModelStatus::ok) return false;
    prediction.x1 = x + h * x_dot;
    prediction.t1 = t + h;
    prediction.dtau = dtau_at(prediction.t1);
    fill_parameters(prediction.t1, parameters_shifted_);
    // Multiple shooting: the defects decay as exp(-zeta t) too (Nlp::continuation_carry).
    prediction.carry = Nlp::continuation_carry(h, settings_.zeta);
    U_shifted_ = U_ + h * U_dot_;
    prediction.status = nlp_.sweep(problem_, prediction.dtau, prediction.x1, U_shifted_, parameters_shifted_,
                                   prediction.carry, F_shifted_);
    return true;
  }

  /// (15) for U_dot by GMRES from the previous U_dot, then the shooting type's own rates. The
  /// status is singular when any sweep was.
  ModelStatus solve_rates(const Prediction& prediction, GmresResult& linear) {
    const double h = settings_.fd_step, inv_h = 1.0 / h;
    ModelStatus status = prediction.status;
    // r0 = b - A x0 = -zeta F - [F(U1, x1, t1) - F(U, x, t)] / h, (15) with A x0 folded in.
    residual_ = -settings_.zeta * F_ - (F_shifted_ - F_) * inv_h;
    auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      U_trial_ = U_shifted_ + h * v;
      if (nlp_.sweep(problem_, prediction.dtau, prediction.x1, U_trial_, parameters_shifted_,
                     prediction.carry, out) != ModelStatus::ok) {
        status = ModelStatus::singular;
      }
      out = (out - F_shifted_) * inv_h;
    };
    linear = solve_linear(gmres_, product, residual_, U_dot_);
    if (status == ModelStatus::ok) {
      status = nlp_.state_rates(problem_, prediction.dtau, prediction.x1, U_, U_dot_, h, parameters_shifted_,
                                prediction.carry, U_trial_, residual_);
    }
    return status;
  }

  /// correct() once parameters_ hold p(t + i dtau) and F_ = F(U_, x, t).
  CorrectionResult correct_from_residual(double t, const State& x, int max_steps, double tolerance) {
    auto solve = [this](MatrixFreeGmres& gmres, const auto& product, const Eigen::VectorXd& rhs,
                        Eigen::VectorXd& solution) {
      return this->solve_linear(gmres, product, rhs, solution);
    };
    return corrections_->run(problem_, nlp_, dtau_at(t), x, parameters_, settings_.fd_step, max_steps,
                             tolerance, U_, F_, U_trial_, F_shifted_, solve);
  }

  /// p_i = p(t + i dtau), dtau = T(t) / N.
  void fill_parameters(double t, Parameters& out) const {
    const double dtau = horizon_length(t) / settings_.N;
    for (int i = 0; i <= settings_.N; ++i) out[i] = problem_.parameter(t + i * dtau);
  }

  /// GMRES on A s = rhs from s = solution (the initial guess, overwritten by the solution),
  /// right-preconditioned by the stage blocks at U (A M^-1 y = rhs, s = M^-1 y) with stage_block.
  template <class Product>
  GmresResult solve_linear(MatrixFreeGmres& gmres, const Product& product, const Eigen::VectorXd& rhs,
                           Eigen::VectorXd& solution) {
    if (!preconditioned()) return gmres.solve_from_residual(product, rhs, solution);
    preconditioner_.factor(problem_, U_);
    auto apply_inverse = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      preconditioner_.apply_inverse(v, out);
    };
    return gmres.solve_right_preconditioned_from_residual(product, apply_inverse, rhs, solution);
  }

  static UpdateResult& non_finite(UpdateResult& result, NonFiniteSource where, int stage) {
    result.status = UpdateStatus::non_finite;
    result.non_finite = where;
    result.non_finite_stage = stage;
    return result;
  }

  /// After a non-finite F(U, x, t): the first place, in the order of the sweeps, that was not.
  UpdateResult& locate_non_finite(UpdateResult& result) const {
    const int N = settings_.N, m = stage_dimension_;
    for (int i = 0; i < N; ++i) {
      if (!U_.segment(i * m, m).allFinite()) return non_finite(result, NonFiniteSource::decision, i);
    }
    const std::vector<State>& xs = nlp_.predicted_states();
    const std::vector<State>& lambdas = nlp_.predicted_costates();
    for (int i = Nlp::kFirstUnknownPoint; i <= N; ++i) {
      if (!xs[i].allFinite()) return non_finite(result, NonFiniteSource::state_prediction, i);
    }
    for (int i = N; i >= 1; --i) {
      if (!lambdas[i].allFinite()) return non_finite(result, NonFiniteSource::costate, i);
    }
    for (int i = N - 1; i >= 0; --i) {
      if (!F_.segment(i * m, m).allFinite())
        return non_finite(result, NonFiniteSource::optimality_residual, i);
    }
    return non_finite(result, NonFiniteSource::optimality_residual, -1);
  }

  Problem problem_;
  SolverSettings settings_;
  int stage_dimension_, dimension_;
  AcceptancePolicy policy_;
  double t0_ = 0.0;
  double opt_error_ = 0.0;
  Eigen::VectorXd U_, U_dot_, U_trial_, U_shifted_, F_, F_shifted_;
  Eigen::VectorXd residual_;  // r0 of GMRES
  Nlp nlp_;
  Parameters parameters_, parameters_shifted_;
  MatrixFreeGmres gmres_;
  StageBlockPreconditioner preconditioner_;                     // sized for N stages with stage_block
  std::optional<NewtonCorrections<Problem, Nlp>> corrections_;  // method converged or the safeguard
};

}  // namespace hexmpc::solver
