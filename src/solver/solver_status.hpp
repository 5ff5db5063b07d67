#pragma once
// What an update or the start-up of the C/GMRES solver reports.
#include "solver/gmres.hpp"
#include "solver/update_paths.hpp"

namespace hexmpc::solver {

enum class UpdateStatus {
  ok,
  non_finite,      // a NaN or Inf appeared; see NonFiniteSource
  residual_limit,  // ||F(U(t), x(t), t)|| above SolverSettings::residual_limit
  model_singular,  // the model reported ModelStatus::singular on the horizon
};

/// Where the first non-finite value was found.
enum class NonFiniteSource {
  none,
  measured_state,       // x(t) passed to update()
  decision,             // U(t) itself
  state_prediction,     // x_i of (12a)
  costate,              // lambda_i of (12b), (12c)
  optimality_residual,  // F of (13)
  update_direction,     // U_dot of (15), from GMRES
};

const char* to_string(UpdateStatus status);
const char* to_string(NonFiniteSource source);

/// Report of Newton-GMRES corrections of U at a fixed (x, t) (CgmresSolver::correct).
struct CorrectionResult {
  int steps = 0;              // Newton steps accepted
  int gmres_iterations = 0;   // over all steps
  double initial_norm = 0.0;  // ||F||_2 before
  double final_norm = 0.0;    // ||F||_2 after
  bool converged = false;     // final_norm <= the tolerance asked for
  long evaluations = 0;       // of F (13), by correct() (with its F(U, x, t)); 0 inside an update
};

/// Report of one update(t, x).
struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  /// ||F(U(t), x(t), t)||_2: the residual (13) at the start of the update, before U advances.
  double optimality_error = 0.0;
  /// Multiple shooting: ||(F_X, F_Lambda)||_2, the defects' part of optimality_error (0 otherwise).
  double defect_norm = 0.0;
  NonFiniteSource non_finite = NonFiniteSource::none;
  int non_finite_stage = -1;  // grid index i where it was found, -1 when not stage-wise
  GmresResult gmres;          // iterations and residual of (15) (kmax, or fewer at gmres_tolerance)
  /// The residual safeguard (SolverSettings::safeguard_corrections): whether it fired at this
  /// update and what its corrections did; `correction.final_norm` is ||F|| the continuation
  /// step then started from.
  bool safeguard_fired = false;
  bool step_limited = false;  // the continuation step was scaled down to step_limit
  bool restarted = false;     // restart_threshold: U was solved afresh by (17) and T(t) reset to 0
  CorrectionResult correction;
  /// The path it took (restart before safeguard before continuation) and its evaluations of F
  /// (13), at most path_cap(settings, path).evaluations (update_paths.hpp).
  UpdatePath path = UpdatePath::continuation;
  long evaluations = 0;
};

/// Report of the Newton start-up on (17).
struct InitialResult {
  UpdateStatus status = UpdateStatus::ok;
  bool converged = false;         // residual_norm <= newton_tolerance
  int iterations = 0;             // Newton steps taken
  double residual_norm = 0.0;     // ||[dH/du; C]||_2 of (17) at the returned u_0(0), mu_0(0)
  double optimality_error = 0.0;  // ||F(U(t0), x0, t0)||_2 of (13) after replicating over the horizon
};

}  // namespace hexmpc::solver
