#pragma once
// The C/GMRES method (/controller/type = "cgmres", Algorithm 1): its settings section and their
// field lists, each setting documented here, once (configs/README.md's table is generated from
// these). Read, written, documented and built in io/method_cgmres.cpp.
#include <array>

#include "io/field_list.hpp"
#include "model/types.hpp"
#include "ocp/bound_formulations.hpp"
#include "sim/registry.hpp"
#include "solver/solver_settings.hpp"

namespace hexmpc::io {

struct ControllerMethod;

/// A C/GMRES controller's settings: the solver's own (defaults: solver::SolverSettings, Table 5),
/// the attitude model and the bound formulation with its settings. Names: sim/registry.hpp.
struct CgmresSection {
  sim::AttitudeModel model = sim::AttitudeModel::quaternion;
  solver::SolverSettings solver;  // N, T_f, alpha, zeta, kmax, fd_step, Newton start-up, residual_limit,
                                  // preconditioner; dt = /controller/dt
  ocp::BoundFormulation bounds =
      ocp::BoundFormulation::dummy;     // "dummy" (the paper's (19)) | "fischer_burmeister"
  ocp::BoundSettings bound_settings;    // fb_smoothing
  model::ModelSettings model_settings;  // quaternion_stabilisation
};

/// Its entry of the method table.
const ControllerMethod& cgmres_method();

namespace fields {

using solver::SolverSettings;

/// /controller with type cgmres: the attitude model and the bound formulation (sim/registry.hpp).
inline const std::array kCgmres{
    field<&CgmresSection::model, &sim::AttitudeModels::names>(
        "model",
        "C/GMRES: the controller's attitude model. `euler`: ZYX angles (B.13-B.14), angle errors weighted by "
        "s11/4, s12/4, s13/4 (q_e ~ [1, e/2] near level, so both costs agree to second order; s10 has no "
        "counterpart). The plant is always the quaternion model"),
    field<&CgmresSection::bounds, &sim::BoundPolicies::names>(
        "bounds",
        "C/GMRES: how the thrust bounds (18) enter. `dummy`: the paper's (19) with dummy inputs and the "
        "penalty -r' u' (stage [u, u', mu]). `fischer_burmeister`: multipliers nu_lo, nu_hi with the "
        "smoothed "
        "complementarity phi(nu, slack) = nu + slack - sqrt(nu^2 + slack^2 + 2 eps^2) = 0 (stage [u, nu_lo, "
        "nu_hi], same dim U; r' is unused; the trace's u_dummy columns then hold nu_lo). Its zero set is "
        "nu > 0, slack > 0, nu slack = eps^2 only: no mirror branch with u' < 0"),
};

/// /controller with type cgmres: the solver's settings (Table 5), beside kCgmres, kBoundSettings
/// and kModelSettings.
inline const std::array kSolver{
    field<&SolverSettings::N>("N", Range::integer, 1, 100000, "grid points on the horizon (Table 5)"),
    field<&SolverSettings::Tf>("T_f", Range::positive, 0, 0, "final horizon length T_f of (16) [s]"),
    field<&SolverSettings::alpha>("alpha", Range::positive, 0, 0, "horizon growth rate alpha of (16) [1/s]"),
    field<&SolverSettings::zeta>("zeta", Range::positive, 0, 0,
                                 "stabilisation zeta of the continuation (14) [1/s]"),
    field<&SolverSettings::kmax>("kmax", Range::integer, 1, 1000000, "GMRES iterations per update (Table 5)")
        .accepts("integer 1..dim U"),
    field<&SolverSettings::gmres_tolerance>(
        "gmres_tolerance", Range::any, 0, 0,
        "0: GMRES runs kmax iterations per update (the paper's). In (0, 1): it stops after the "
        "iteration whose residual ||b - A U_dot|| of (15) (the Givens recurrence's, no extra product) is at "
        "most this fraction of the initial one ||b - A U_dot_0|| (U_dot_0: the previous update's U_dot), "
        "kmax being the cap. The trace gains `gmres_iterations`; the summary's `/controller/gmres` gives the "
        "mean, least and most iterations and `not_reached`, the updates that stopped at kmax above it")
        .accepts("0 (off) or a number in (0, 1)"),
    field<&SolverSettings::fd_step>(
        "fd_step", Range::positive, 0, 0,
        "forward-difference step h of the continuation products (not given by the paper)"),
    field<&SolverSettings::newton_tolerance>(
        "newton_tolerance", Range::positive, 0, 0,
        "||residual of (17)||_2 at which the start-up Newton solve stops"),
    field<&SolverSettings::newton_max_iterations>("newton_max_iterations", Range::integer, 1, 100000,
                                                  "iterations of the start-up Newton solve of (17) at most"),
    field<&SolverSettings::residual_limit>(
        "residual_limit", Range::positive, 0, 0,
        "an update whose ||F(U(t), x(t), t)||_2 exceeds this ends the run as `diverged`. A run that tracks "
        "the "
        "optimum keeps ||F|| far below 1; 1e3 marks a run that has certainly left it"),
    field<&SolverSettings::correction_kmax>("correction_kmax", Range::integer, 1, 1000000,
                                            "GMRES iterations of one Newton-GMRES correction (the converged "
                                            "reference and the safeguard): (dF/dU) dU "
                                            "= -F with forward-difference products about U and the same "
                                            "preconditioner, then the step halved until "
                                            "||F|| falls (Armijo, at most 10 halvings)")
        .accepts("integer 1..dim U"),
    field<&SolverSettings::solve_tolerance>("solve_tolerance", Range::positive, 0, 0,
                                            "`converged`: ||F||_2 to reach at every sample"),
    field<&SolverSettings::solve_max_iterations>("solve_max_iterations", Range::integer, 1, 100000,
                                                 "`converged`: Newton steps per sample at most"),
    field<&SolverSettings::safeguard_threshold>("safeguard_threshold", Range::positive, 0, 0,
                                                "||F|| above which the safeguard corrects"),
    field<&SolverSettings::safeguard_corrections>(
        "safeguard_corrections", Range::integer, 0, 100000,
        "the residual safeguard (0: off, the paper's method): when ||F(U(t), x(t), t)|| exceeds "
        "`safeguard_threshold` at the start of an update, up to this many Newton-GMRES corrections of U(t) "
        "before the continuation step, within the update (so timed). The command of the sample is not "
        "changed "
        "(it was computed the sample before). The summary's `/controller/safeguard` says how often it fired "
        "and "
        "the largest residual it left; the trace gains `newton_steps` and `corrected_opt_error`"),
    field<&SolverSettings::step_limit>("step_limit", Range::non_negative, 0, 0,
                                       "a trust region on the continuation step (0: off, the paper's "
                                       "method): when an entry of dt U_dot exceeds "
                                       "this, the whole step is scaled down to it. Where dF/dU is nearly "
                                       "singular (a fold of the solution path, "
                                       "e.g. when the optimal roll direction flips) U_dot blows up and one "
                                       "step leaves the solution for good; "
                                       "the limit bounds that step. The summary's "
                                       "`/controller/step_limit/limited_updates` counts the updates "
                                       "it scaled"),
    field<&SolverSettings::restart_threshold>(
        "restart_threshold", Range::non_negative, 0, 0,
        "a restart of the method (0: off, the paper's method): when ||F(U(t), x(t), t)|| at the start of an "
        "update exceeds this, U is solved afresh by the start-up Newton solve of (17) at x(t) and the "
        "horizon "
        "(16) grows again from T = 0 at t (t0 = t), before the continuation step. The zero-horizon problem "
        "is "
        "solved in a few Newton steps, so the residual tracked stays bounded (below the threshold, apart "
        "from "
        "the one update that restarts) where the continuation has lost the solution; the vehicle then flies "
        "on "
        "a short horizon for a while. The residual limit judges the restarted U. The summary's "
        "`/controller/restart` counts the restarts and gives the first and last; `max_opt_error` still shows "
        "the residual reached before a restart"),
    field<&SolverSettings::prediction_diagnostics>(
        "prediction_diagnostics", Range::any, 0, 0,
        "diagnostics only, not part of the method: the trace gains `horizon_T` (T(t) of (16)) and, for the "
        "quaternion model, `pred_q_norm_max` / `pred_q_norm_min`, the range of |q_i| along the prediction "
        "(12a) of the applied U (an extra forward sweep per sample, outside the timed update)"),
    field<&SolverSettings::method, &solver::kMethodNames>(
        "method",
        "C/GMRES: `continuation` is Algorithm 1 (real time: one update of (15) per sample). `converged` is "
        "the "
        "converged reference of issue 15, not real time: at every sample it solves F(U, x(t), t) = 0 by "
        "damped "
        "Newton-GMRES to `solve_tolerance` (at most `solve_max_iterations` steps), applies u_0 of that U at "
        "once (no one-sample delay), then takes the continuation update as the next sample's predictor. It "
        "shows what the OCP itself (horizon, weights, bounds) recovers. The trace gains `newton_steps` and "
        "`corrected_opt_error`, the summary `/controller/solve` (samples, steps, `not_converged`, the "
        "largest "
        "residual left)"),
    field<&SolverSettings::shooting, &solver::kShootingNames>(
        "shooting",
        "C/GMRES: `single` is the paper's: the predicted states and costates follow from U by the sweeps "
        "(12a)-(12c). `multiple` is multiple-shooting C/GMRES (Shimizu, Ohtsuka and Diehl, 2009): x_1..x_N "
        "and "
        "lambda_1..lambda_N are unknowns beside U and (12a)-(12c) residuals (defects) that the continuation "
        "drives to 0 with the rest of F (dF/dt = -zeta F for every block). The state and costate blocks are "
        "condensed stage by stage, so GMRES still runs on U_dot alone (dim U unchanged); an update costs one "
        "more sweep and one residual evaluation (median 1.20-1.25x single shooting in `hexmpc bench` of the "
        "seven recommended configs, results/envelope/timing/bench_multiple_shooting.csv). ||F|| "
        "(`opt_error`, the thresholds, `residual_limit`) then includes the defects; the trace gains "
        "`shooting_defect` and the summary `/controller/max_defect`. The safeguard and the converged "
        "reference "
        "correct U, X and Lambda together. `prediction_diagnostics` and the Euler model's singularity "
        "message "
        "still simulate U from x(t)"),
    field<&SolverSettings::preconditioner, &solver::kPreconditionerNames>(
        "preconditioner",
        "C/GMRES: right preconditioner of GMRES. `stage_block`: M = blockdiag of the exact per-stage "
        "Jacobians "
        "dF_i/dU_i (x_i, lambda_{i+1} frozen), which are nw independent 3x3 rotor blocks, inverted in closed "
        "form once per update; same continuation equation (15), better-conditioned Krylov solve"),
};

/// /controller with type cgmres: the bound policies' settings (ocp::BoundSettings), beside bounds.
inline const std::array kBoundSettings{
    field<&ocp::BoundSettings::fb_smoothing>(
        "fb_smoothing", Range::positive, 0, 0,
        "eps of the smoothed Fischer-Burmeister function (`fischer_burmeister`)"),
};

/// /controller with type cgmres: the prediction model's settings (model::ModelSettings).
inline const std::array kModelSettings{
    field<&model::ModelSettings::quaternion_stabilisation>(
        "quaternion_stabilisation", Range::non_negative, 0, 0,
        "kappa [1/s] of a norm-restoring term kappa (1 - |q|^2) q added to q_dot (7) in the controller's "
        "quaternion model (0: off; the Euler model ignores it: its angles have no norm; the plant is "
        "unchanged). "
        "On |q| = 1 it vanishes, so the continuous model is the paper's; it damps the growth of the "
        "predicted "
        "|q| that forward Euler (12a) causes at yaw rate w, a factor sqrt(1 + (w dtau / 2)^2) per step "
        "(1.006 "
        "at 11 rad/s, 1.15 at 57 rad/s with dtau = 20 ms, compounding over N = 50 steps). Stable for "
        "kappa dtau < 1, i.e. kappa < N / T_f"),
};

}  // namespace fields

}  // namespace hexmpc::io
