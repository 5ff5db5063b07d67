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

// The scenario's /controller settings; each is documented once, on its field in
// io/method_cgmres.hpp (configs/README.md's table is generated from there).
struct SolverSettings {
  int N = 50;                       // grid points on the horizon (Table 5)
  double Tf = 1.0;                  // final horizon length T_f of (16) [s]
  double alpha = 0.5;               // alpha of (16) [1/s]
  double zeta = 1000.0;             // stabilisation of the continuation (14) [1/s]
  int kmax = 5;                     // GMRES iterations per update (Table 5); with gmres_tolerance, the cap
  double gmres_tolerance = 0.0;     // GMRES stops once its residual is this fraction of r0's (0: kmax always)
  double dt = 0.001;                // sampling period: U(t + dt) = U(t) + U_dot dt [s]
  double fd_step = 1e-8;            // h of the forward-difference products (not given by the paper)
  double newton_tolerance = 1e-10;  // ||residual of (17)||_2 at which the start-up stops
  int newton_max_iterations = 50;
  double residual_limit = 1e3;  // ||F||_2 above this: the update reports residual_limit
  Preconditioner preconditioner = Preconditioner::none;
  Method method = Method::continuation;
  Shooting shooting = Shooting::single;
  int correction_kmax = 30;             // GMRES iterations of one Newton-GMRES correction (correct())
  double solve_tolerance = 1e-6;        // converged reference: ||F||_2 to reach per sample ...
  int solve_max_iterations = 20;        // ... in at most this many Newton-GMRES steps
  double safeguard_threshold = 1.0;     // residual safeguard: ||F||_2 above which it corrects ...
  int safeguard_corrections = 0;        // ... with up to this many corrections (0: off)
  double step_limit = 0.0;              // trust region: largest |dt U_dot| entry per update (0: off)
  double restart_threshold = 0.0;       // ||F||_2 above which U restarts from (17), T from 0 (0: off)
  bool prediction_diagnostics = false;  // trace T(t) and the predicted |q_i| range (diagnostics only)
};

/// Throws hexmpc::ParameterError naming the field ("/N", "/kmax", ...), checked in this order:
/// N >= 1; Tf, alpha, zeta, dt, fd_step, newton_tolerance, residual_limit positive and finite;
/// newton_max_iterations >= 1; solve_tolerance and safeguard_threshold positive and finite;
/// step_limit and restart_threshold finite and >= 0 (0: off); gmres_tolerance 0 (off) or in (0, 1);
/// solve_max_iterations >= 1;
/// safeguard_corrections >= 0; 1 <= correction_kmax <= dim U; 1 <= kmax <= decision_dimension
/// (= dim U).
void validate(const SolverSettings& settings, int decision_dimension);

/// Whether the solver keeps the Newton-GMRES corrections (CgmresSolver::correct): the converged
/// method, or the residual safeguard on.
inline bool corrections_enabled(const SolverSettings& settings) {
  return settings.method == Method::converged || settings.safeguard_corrections > 0;
}

}  // namespace hexmpc::solver
