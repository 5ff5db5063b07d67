#pragma once
// What a C/GMRES controller reports of a run: its per-sample trace columns and its summary
// figures, as named values (sim/controller.hpp). Nothing above sim/ knows these types: the
// summary, the memory estimate and the Python module read the names.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/controller.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/update_paths.hpp"

namespace hexmpc::sim {

/// Newton-GMRES corrections over a run (the residual safeguard, or the converged reference's
/// solves): how often, how many steps, and the residual they left.
struct CorrectionStats {
  long samples = 0;             // samples at which corrections ran
  long steps = 0;               // Newton steps accepted, over the run
  long gmres_iterations = 0;    // over the run
  long not_converged = 0;       // samples that ended above the tolerance (the safeguard's: its threshold)
  int max_steps = 0;            // the most steps at one sample
  double max_final_norm = 0.0;  // the largest ||F||_2 left after them, and when
  double max_final_norm_t = 0.0;
  double first_t = -1.0, last_t = -1.0;  // the first and last sample with corrections [s]
  void add(double t, const solver::CorrectionResult& c);
};

/// GMRES on (15) over a run: the iterations per update (kmax each without gmres_tolerance, apart
/// from a breakdown) and, with the tolerance, the updates that stopped above it (at kmax).
struct GmresStats {
  long updates = 0;
  long iterations = 0;  // over the run
  int min_iterations = 0, max_iterations = 0;
  long not_reached = 0;  // updates whose GMRES stopped above gmres_tolerance (all, without one)
  void add(const solver::GmresResult& g);
};

/// Figures of a C/GMRES run, gathered by CgmresController.
struct CgmresReport {
  solver::SolverSettings settings;   // the method's settings, as flown
  std::string model;                 // the attitude model's name
  std::string bounds, stage_layout;  // the bound policy's name and its stage layout of U
  int decision_dimension = 0;
  int working_rotors = 0;
  solver::InitialResult initial;
  long updates = 0;
  double max_optimality_error = 0.0;
  double max_optimality_error_t = 0.0;
  std::vector<double> update_us;  // one per update, steady clock, reserved up front
  // The path of each update and its evaluations of F (13), beside update_us (reserved with it).
  std::vector<solver::UpdatePath> update_path;
  std::vector<std::int32_t> update_evaluations;
  long largest_update_index = -1;  // into update_us, -1 before the first update
  double largest_update_t = 0.0;   // the time of that update [s]
  double max_defect_norm = 0.0;    // multiple shooting: the largest defect norm at an update's start
  double max_defect_norm_t = 0.0;
  GmresStats gmres;             // the continuation updates' solves of (15)
  CorrectionStats corrections;  // the safeguard's or the converged reference's
  long step_limited = 0;        // updates whose step was scaled down to step_limit
  long restarts = 0;            // updates that restarted from (17)
  double first_restart_t = -1.0, last_restart_t = -1.0;
};

/// The bytes a report reserves per update (update_us, update_path, update_evaluations).
inline constexpr std::size_t kReportBytesPerUpdate =
    sizeof(double) + sizeof(solver::UpdatePath) + sizeof(std::int32_t);

/// The summary figures of a report (the controller object of summary.json). Per path an update
/// can take (solver/update_paths.hpp), paths/NAME/: the updates on it, the most evaluations of F
/// one took, and the cap of the settings (cap_evaluations, and cap_stage_newton for a restart).
Report report_figures(const CgmresReport& report);

/// Its figures read off the clock (the summary's timing.controller): per path, paths/NAME/ the
/// median and largest time of its updates, the median time per evaluation of F it is read at
/// (us_per_evaluation: its own updates', or the continuation's where it never ran, named by
/// us_per_evaluation_from), its cap's cost at that rate (cap_estimate_us) and whether that fits
/// dt (cap_fits_dt); largest_update/ the slowest update's time, t, path, evaluations and rate, and
/// unexplained_us, the part of its time that its evaluations at that rate do not explain (the
/// machine's: preemption, interrupts, caches).
Report report_timing(const CgmresReport& report);

/// The trace columns of a C/GMRES controller with these settings: u1_dummy..u6_dummy (in
/// `dummy_unit`: the bound policy's second stage input), opt_error, update_us; with
/// gmres_tolerance gmres_iterations; with corrections
/// newton_steps and corrected_opt_error; with multiple shooting shooting_defect; with
/// prediction_diagnostics horizon_T, pred_q_norm_max and pred_q_norm_min.
TraceSchema cgmres_trace_columns(const solver::SolverSettings& settings, std::string_view dummy_unit);

}  // namespace hexmpc::sim
