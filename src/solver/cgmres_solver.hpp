#pragma once
// The C/GMRES solver (Ohtsuka, 2004; Sec. 3.2, Algorithm 1) for any ocp::Problem<Model, Bounds>,
// as the controller, the bindings, the benchmarks and the tests use it. It is assembled from small
// types, the shape of autogenu-jupyter's solvers:
//  - the shooting type, which evaluates F of (13) and owns its unknowns: SingleShootingNlp (the
//    paper's, single_shooting.hpp) or its sibling MultipleShootingNlp (multiple_shooting.hpp),
//    both on the sweeps of shooting_sweeps.hpp;
//  - the continuation core on it, ContinuationGmres<Problem, Nlp> (continuation_gmres.hpp): the
//    update predict -> solve (15) by MatrixFreeGmres (gmres.hpp) -> accept -> advance;
//  - its AcceptancePolicy (acceptance_policy.hpp): the restart, the residual safeguard and the
//    step limit, chosen once from the settings; the safeguard's and the converged method's
//    NewtonCorrections (newton_corrections.hpp); the StageBlockPreconditioner.
// CgmresSolver holds one of the two cores, chosen by SolverSettings::shooting at construction,
// and passes each call to it (one test of the alternative per call). All buffers are allocated
// in the constructor; update() does not allocate. allocated_bytes() sums what each owner reports,
// and required_bytes() gives the same number from the settings alone.
#include <cstddef>
#include <variant>
#include <vector>

#include "model/types.hpp"
#include "solver/continuation_gmres.hpp"
#include "solver/multiple_shooting.hpp"
#include "solver/single_shooting.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"

namespace hexmpc::solver {

using model::ModelStatus;

template <class Problem>
class CgmresSolver {
 public:
  using State = typename Problem::State;
  static constexpr int nx = Problem::nx;
  using SingleShooting = ContinuationGmres<Problem, SingleShootingNlp<Problem>>;
  using MultipleShooting = ContinuationGmres<Problem, MultipleShootingNlp<Problem>>;

  /// Throws ParameterError when the settings are invalid for this problem (validate()).
  CgmresSolver(const Problem& problem, const SolverSettings& settings)
      : core_(make_core(problem, settings)) {}

  /// Algorithm 1, step 1: Newton on (17) at T = 0, u_0(0) and mu_0(0) replicated over the
  /// horizon, U_dot = 0. T(t) of (16) counts from t0. Multiple shooting starts from the
  /// single-shooting X, Lambda of this U: no defects.
  InitialResult initialize(double t0, const State& x0) {
    return visit([&](auto& core) { return core.initialize(t0, x0); });
  }

  /// Algorithm 1, steps 3-4 at time t with the measured x(t): U(t) -> U(t + dt). When the status
  /// is not ok, U and U_dot are left unchanged.
  UpdateResult update(double t, const State& x) {
    return visit([&](auto& core) { return core.update(t, x); });
  }

  /// Damped Newton-GMRES on F(U, x, t) = 0 at the fixed (x, t), from the current U: at most
  /// max_steps steps, stopping once ||F||_2 <= tolerance (newton_corrections.hpp). U_dot is kept
  /// (the next continuation update starts GMRES from it). With multiple shooting the step is in
  /// (U, X, Lambda), and ||F|| includes the defects. Throws std::logic_error unless
  /// corrections_enabled().
  CorrectionResult correct(double t, const State& x, int max_steps, double tolerance) {
    return visit([&](auto& core) { return core.correct(t, x, max_steps, tolerance); });
  }

  /// Whether correct() may be called: the converged method, or the safeguard on.
  bool corrections_enabled() const {
    return visit([](const auto& core) { return core.corrections_enabled(); });
  }

  /// u(t) = u_0(t), Algorithm 1 step 2: the six thrusts, stopped rotors 0.
  Thrusts control() const { return problem().layout().thrusts(first_stage()); }
  /// u'_0(t) of (19), stopped rotors 0.
  Thrusts dummy_inputs() const { return problem().layout().dummy_inputs(first_stage()); }
  /// mu_0(t), stopped rotors 0.
  Thrusts multipliers() const { return problem().layout().multipliers(first_stage()); }
  /// ||F(U(t), x(t), t)||_2 of the last update (its start) or of initialize().
  double optimality_error() const {
    return visit([](const auto& core) { return core.optimality_error(); });
  }
  int decision_dimension() const {
    return visit([](const auto& core) { return core.decision_dimension(); });
  }
  const Eigen::VectorXd& decision() const {
    return visit([](const auto& core) -> const Eigen::VectorXd& { return core.decision(); });
  }
  /// Replaces U (a warm start, or a test's chosen point); U_dot is reset to 0. With multiple
  /// shooting, X and Lambda are simulated afresh from U (no defects) at the next update or correct().
  void set_decision(const Eigen::VectorXd& U) {
    visit([&](auto& core) { core.set_decision(U); });
  }
  const Eigen::VectorXd& decision_rate() const {
    return visit([](const auto& core) -> const Eigen::VectorXd& { return core.decision_rate(); });
  }
  const Problem& problem() const {
    return visit([](const auto& core) -> const Problem& { return core.problem(); });
  }
  const SolverSettings& settings() const {
    return visit([](const auto& core) -> const SolverSettings& { return core.settings(); });
  }

  /// T(t) = Tf (1 - exp(-alpha (t - t0))) of (16), 0 before t0.
  double horizon_length(double t) const {
    return visit([&](const auto& core) { return core.horizon_length(t); });
  }

  /// F(U, x, t) of (13) into F by one forward (12a) and one backward (12b, 12c) sweep, for the
  /// current U. An extra evaluation for tests and diagnostics; update() does not call it.
  /// With multiple shooting: F_U at (U, X, Lambda), and defect_norm() is that of its defects.
  ModelStatus evaluate_optimality_residual(double t, const State& x, Eigen::VectorXd& F) {
    return visit([&](auto& core) { return core.evaluate_optimality_residual(t, x, F); });
  }

  /// Multiple shooting: sqrt(sum ||F_X,i||^2 + ||F_Lambda,i||^2) at the last residual (0 for single
  /// shooting). optimality_error() includes it.
  double defect_norm() const {
    return visit([](const auto& core) { return core.shooting().defect_norm(); });
  }
  /// Multiple shooting's unknowns x_1..x_N, lambda_1..lambda_N (index 0 unused); empty otherwise.
  const std::vector<State>& shooting_states() const {
    return visit([](const auto& core) -> const std::vector<State>& { return core.shooting().states(); });
  }
  const std::vector<State>& shooting_costates() const {
    return visit([](const auto& core) -> const std::vector<State>& { return core.shooting().costates(); });
  }
  /// Multiple shooting: F_X,i (i = 0..N-1) and F_Lambda,i (i = 1..N) at the last residual.
  const std::vector<State>& shooting_state_defects() const {
    return visit(
        [](const auto& core) -> const std::vector<State>& { return core.shooting().state_defects(); });
  }
  const std::vector<State>& shooting_costate_defects() const {
    return visit(
        [](const auto& core) -> const std::vector<State>& { return core.shooting().costate_defects(); });
  }
  /// Multiple shooting: replaces X and Lambda (N + 1 entries each, index 0 unused), a warm start
  /// from a known trajectory or a test's chosen point; their defects count from the next residual.
  /// Throws std::invalid_argument for single shooting or the wrong length.
  void set_shooting_trajectories(const std::vector<State>& X, const std::vector<State>& Lambda) {
    visit([&](auto& core) { core.shooting().set_trajectories(X, Lambda); });
  }

  /// The heap bytes the solver's buffers hold, summed from their owners (the core's vectors, the
  /// GMRES, the preconditioner, the shooting type, the corrections).
  std::size_t allocated_bytes() const {
    return visit([](const auto& core) { return core.allocated_bytes(); });
  }
  /// allocated_bytes() of a CgmresSolver<Problem> with these settings, for a problem of this
  /// stage dimension (3 nw) and nw working rotors, without building one.
  static std::size_t required_bytes(const SolverSettings& settings, int stage_dimension, int working_rotors) {
    return settings.shooting == Shooting::multiple
               ? MultipleShooting::required_bytes(settings, stage_dimension, working_rotors)
               : SingleShooting::required_bytes(settings, stage_dimension, working_rotors);
  }

 private:
  using Core = std::variant<SingleShooting, MultipleShooting>;

  static Core make_core(const Problem& problem, const SolverSettings& settings) {
    validate(settings, settings.N * problem.stage_dimension());
    if (settings.shooting == Shooting::multiple) return Core(std::in_place_index<1>, problem, settings);
    return Core(std::in_place_index<0>, problem, settings);
  }

  /// visitor(core) on the core this solver holds.
  template <class Visitor>
  decltype(auto) visit(Visitor&& visitor) {
    if (auto* multiple = std::get_if<MultipleShooting>(&core_)) return visitor(*multiple);
    return visitor(*std::get_if<SingleShooting>(&core_));
  }
  template <class Visitor>
  decltype(auto) visit(Visitor&& visitor) const {
    if (const auto* multiple = std::get_if<MultipleShooting>(&core_)) return visitor(*multiple);
    return visitor(*std::get_if<SingleShooting>(&core_));
  }

  auto first_stage() const { return decision().head(problem().stage_dimension()); }

  Core core_;
};

}  // namespace hexmpc::solver
