#pragma once
// The paths a C/GMRES update can take, and the most work each can cost (issue 26, a bounded worst
// case). The unit of work is one evaluation of F (13): a forward (12a) and a backward (12b, 12c)
// sweep, or multiple shooting's stage-wise residual (ShootingSweeps::evaluations() counts them).
// Every path is capped by integer settings, so its worst case follows from the settings alone:
//  - continuation (Algorithm 1, steps 3-4): F(U, x, t), F(U1, x1, t1) and k <= kmax GMRES
//    products of (15); multiple shooting adds the rates' sweep and, after a new U, the
//    resimulation of X, Lambda (sweep and residual);
//  - safeguard: up to safeguard_corrections Newton-GMRES steps first (newton_corrections.hpp),
//    each correction_kmax products and at most kLineSearchTrials trials of its line search
//    (multiple shooting: 3 sweeps more per step);
//  - restart: the start-up (17), at most newton_max_iterations Newton steps on one stage (no F
//    evaluation: 3 nw unknowns) and the sweep of the replicated U, then the continuation;
//  - converged (the converged reference, Method::converged): F(U, x, t) and up to
//    solve_max_iterations Newton-GMRES steps before every update (which may take any of the
//    paths above).
// tests/solver/test_update_paths.cpp checks that no update evaluates F more often than its
// path's cap.
#include <algorithm>
#include <cstdint>

#include "model/named_enum.hpp"
#include "solver/solver_settings.hpp"

namespace hexmpc::solver {

enum class UpdatePath : std::uint8_t { continuation, safeguard, restart, converged };

inline constexpr NameTable<UpdatePath, 4> kUpdatePathNames{{{UpdatePath::continuation, "continuation"},
                                                            {UpdatePath::safeguard, "safeguard"},
                                                            {UpdatePath::restart, "restart"},
                                                            {UpdatePath::converged, "converged"}}};

/// Trials of a Newton-GMRES step's line search: a = 1, 1/2, ..., 1/1024 (newton_corrections.hpp).
inline constexpr int kLineSearchTrials = 11;

/// The most a path can cost with these settings.
struct PathCap {
  long evaluations = 0;              // of F (13)
  long stage_newton_iterations = 0;  // Newton steps on the stage problem (17) (the restart's)
};

/// The most F evaluations of one Newton-GMRES correction step.
inline long correction_step_evaluations(const SolverSettings& s) {
  return s.correction_kmax + kLineSearchTrials + (s.shooting == Shooting::multiple ? 3 : 0);
}

/// The cap of `path` under settings `s`. The converged reference's update may itself restart or
/// be corrected by the safeguard, so its cap adds the largest of those it can take.
inline PathCap path_cap(const SolverSettings& s, UpdatePath path) {
  const long continuation = s.kmax + 2 + (s.shooting == Shooting::multiple ? 2 : 0);
  const PathCap safeguard{continuation + s.safeguard_corrections * correction_step_evaluations(s), 0};
  const PathCap restart{continuation + 1, s.newton_max_iterations};
  switch (path) {
    case UpdatePath::continuation:
      return {continuation, 0};
    case UpdatePath::safeguard:
      return safeguard;
    case UpdatePath::restart:
      return restart;
    case UpdatePath::converged: {
      PathCap cap{continuation, 0};
      if (s.safeguard_corrections > 0 && safeguard.evaluations > cap.evaluations) cap = safeguard;
      if (s.restart_threshold > 0.0) {
        cap.evaluations = std::max(cap.evaluations, restart.evaluations);
        cap.stage_newton_iterations = restart.stage_newton_iterations;
      }
      cap.evaluations += 1 + s.solve_max_iterations * correction_step_evaluations(s);
      return cap;
    }
  }
  return {};
}

/// Whether an update with these settings can take `path` at all.
inline bool path_possible(const SolverSettings& s, UpdatePath path) {
  if (s.method == Method::converged) return path == UpdatePath::converged;
  switch (path) {
    case UpdatePath::continuation:
      return true;
    case UpdatePath::safeguard:
      return s.safeguard_corrections > 0;
    case UpdatePath::restart:
      return s.restart_threshold > 0.0;
    case UpdatePath::converged:
      return false;
  }
  return false;
}

}  // namespace hexmpc::solver
