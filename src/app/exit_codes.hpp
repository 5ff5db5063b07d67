#pragma once
// Process exit codes of hexmpc, documented in --help and README.md.
namespace hexmpc::app {

enum ExitCode : int {
  kExitOk = 0,           // the command did what was asked (a run completed; see its status)
  kExitInternal = 1,     // an unexpected internal error (a bug: please report it)
  kExitBadInput = 2,     // bad command line, scenario or data file; nothing was written
  kExitNumerical = 3,    // the run stopped on a numerical failure: controller diverged, model singular
  kExitIntegrator = 4,   // the plant integrator (CVODE) failed
  kExitIo = 5,           // an output file could not be written
  kExitNoSolution = 6,   // a solver found no solution (e.g. no dynamic equilibrium inside the bounds)
  kExitInterrupted = 130,  // 128 + SIGINT: stopped by Ctrl-C; trace and summary up to then kept
  kExitTerminated = 143,   // 128 + SIGTERM: stopped by kill / a scheduler; trace and summary up to then kept
};

inline constexpr const char* kExitCodeHelp =
    "Exit codes: 0 success, 1 internal error, 2 bad input (nothing written), 3 numerical failure "
    "(controller diverged or model singular; trace and summary kept), 4 plant integrator failure "
    "(trace and summary kept), 5 output could not be written, 6 no solution exists (equilibrium), "
    "130 interrupted by SIGINT, 143 terminated by SIGTERM (trace and summary up to then kept).";

}  // namespace hexmpc::app
