#pragma once
// Settings of the C/GMRES method (Table 5 defaults) and of its Newton start-up (17).
#include "model/named_enum.hpp"

namespace hexmpc::solver {

/// Right preconditioner of the GMRES solve of (15).
///  - none: Ohtsuka's unpreconditioned form.
///  - stage_block: M = blockdiag(dF_i/dU_i) over the horizon stages, each block the exact stage
///    Jacobian for frozen x_i and lambda_{i+1}, which is nw independent 3x3 rotor blocks
///    (Problem::rotor_jacobian), inverted once per update (stage_block_preconditioner.hpp). GMRES
///    solves (A M^-1) y = b and U_dot = M^-1 y; the fixed point is the same.
enum class Preconditioner { none, stage_block };
/// Their scenario names (/controller/preconditioner).
inline constexpr NameTable<Preconditioner, 2> kPreconditionerNames{
    {{Preconditioner::none, "none"}, {Preconditioner::stage_block, "stage_block"}}};

/// What the controller does at each sample (/controller/method).
///  - continuation: C/GMRES (Algorithm 1), real time: one continuation update (15) per sample.
///  - converged: the converged reference, not real time. At each sample it solves
///    F(U, x(t), t) = 0 by damped Newton-GMRES (CgmresSolver::correct) to solve_tolerance, applies
///    u_0 of that U at once, then takes the continuation update as the next sample's predictor.
///    It shows what this OCP (horizon, weights, bounds) recovers, whatever the solver's speed.
enum class Method { continuation, converged };
inline constexpr NameTable<Method, 2> kMethodNames{
    {{Method::continuation, "continuation"}, {Method::converged, "converged"}}};

/// How F (13) treats the predicted states and costates (/controller/shooting).
///  - single: the paper's (Sec. 3.2): x_i and lambda_i follow from U by the sweeps (12a)-(12c).
///  - multiple: multiple-shooting C/GMRES (Shimizu, Ohtsuka and Diehl, 2009): x_1..x_N and
///    lambda_1..lambda_N are unknowns beside U, (12a)-(12c) residuals that the continuation drives
///    to 0 with the rest of F; GMRES still runs on U_dot alone (solver/shooting_sweeps.hpp).
enum class Shooting { single, multiple };
inline constexpr NameTable<Shooting, 2> kShootingNames{
    {{Shooting::single, "single"}, {Shooting::multiple, "multiple"}}};

struct SolverSettings {
  int N = 50;              // grid points on the horizon (Table 5)
  double Tf = 1.0;         // final horizon length T_f of (16) [s]
  double alpha = 0.5;      // alpha of (16) [1/s]
  double zeta = 1000.0;    // stabilisation of the continuation (14) [1/s]
  int kmax = 5;            // GMRES iterations per update (Table 5)
  double dt = 0.001;       // sampling period: U(t + dt) = U(t) + U_dot dt [s]
  double fd_step = 1e-8;   // h of the forward-difference products (not given by the paper)
  double newton_tolerance = 1e-10;  // ||residual of (17)||_2 at which the start-up stops
  int newton_max_iterations = 50;
  /// An update whose ||F(U(t), x(t), t)||_2 exceeds this reports residual_limit. A run that
  /// tracks the optimum keeps ||F|| far below 1; 1e3 marks a run that has certainly left it.
  double residual_limit = 1e3;
  Preconditioner preconditioner = Preconditioner::none;
  Method method = Method::continuation;
  Shooting shooting = Shooting::single;
  /// GMRES iterations of one Newton-GMRES correction (CgmresSolver::correct), which the converged
  /// reference and the residual safeguard share.
  int correction_kmax = 30;
  /// The converged reference: Newton-GMRES steps per sample until ||F||_2 <= solve_tolerance, at
  /// most solve_max_iterations.
  double solve_tolerance = 1e-6;
  int solve_max_iterations = 20;
  /// The residual safeguard of the continuation: when ||F(U(t), x(t), t)||_2 exceeds
  /// safeguard_threshold at the start of an update, up to safeguard_corrections damped
  /// Newton-GMRES corrections of U(t) before the continuation step (0: off, the paper's method).
  double safeguard_threshold = 1.0;
  int safeguard_corrections = 0;
  /// A trust region on the continuation step: when max_k |dt U_dot_k| exceeds step_limit, the
  /// step dt U_dot is scaled down to it (0: off, the paper's method). It bounds the damage of an
  /// update where dF/dU is nearly singular (a fold of the solution path), where U_dot blows up.
  double step_limit = 0.0;
  /// A restart of the method: when ||F(U(t), x(t), t)||_2 at the start of an update exceeds
  /// restart_threshold, U is solved afresh by the start-up (17) at x(t) and the horizon (16)
  /// grows again from T = 0 at t (t0 = t), before the continuation step (0: off, the paper's
  /// method). The zero-horizon problem is always solved in a few Newton steps, so the solution
  /// tracked stays bounded when the continuation has lost it; the vehicle flies on a short
  /// horizon for a while.
  double restart_threshold = 0.0;
  /// Diagnostics only, not part of the method: the controller writes the horizon length T(t) and,
  /// for the quaternion model, the largest and smallest |q_i| of its prediction (12a) along the
  /// horizon to the trace (an extra forward sweep per sample, outside the timed update).
  bool prediction_diagnostics = false;
};

/// Throws hexmpc::ParameterError naming the field ("/N", "/kmax", ...): N >= 1; Tf, alpha, zeta,
/// dt, fd_step, newton_tolerance, residual_limit positive and finite; newton_max_iterations >= 1;
/// 1 <= kmax <= decision_dimension (= dim U); 1 <= correction_kmax <= dim U, solve_tolerance
/// and safeguard_threshold positive and finite, solve_max_iterations >= 1, safeguard_corrections
/// >= 0.
void validate(const SolverSettings& settings, int decision_dimension);

/// Whether the solver keeps the Newton-GMRES corrections (CgmresSolver::correct): the converged
/// method, or the residual safeguard on.
inline bool corrections_enabled(const SolverSettings& settings) {
  return settings.method == Method::converged || settings.safeguard_corrections > 0;
}

}  // namespace hexmpc::solver
