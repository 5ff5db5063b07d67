#pragma once
// The acceptance policy of a C/GMRES update (as acados keeps its globalisation strategies in
// modules of their own): what the update does with the residual ||F(U(t), x(t), t)||_2 it
// starts from, and how much of the continuation step dt U_dot (15) it takes. It gathers the
// three safeguards of SolverSettings, each off at 0 (the paper's method):
//  - the restart (restart_threshold): U solved afresh by the start-up (17), T(t) of (16) from 0;
//  - the residual safeguard (safeguard_corrections, safeguard_threshold): Newton-GMRES
//    corrections of U(t) before the step;
//  - the step limit (step_limit): a trust region on max_k |dt U_dot_k|;
// and the residual limit, past which an update reports residual_limit. Chosen once, from the
// settings, when the solver is built; ContinuationGmres::update asks it twice per update.
#include <Eigen/Dense>
#include <cmath>

#include "solver/solver_settings.hpp"

namespace hexmpc::solver {

class AcceptancePolicy {
 public:
  /// What an update does with the residual it starts from.
  enum class Verdict {
    proceed,       // the continuation step from U(t) as it is
    restart,       // the start-up (17) at x(t) first; no other check (the restarted U is judged next)
    non_finite,    // stop: F is not finite (the caller locates it)
    over_limit,    // stop: ||F|| > residual_limit
    correct_first  // Newton-GMRES corrections of U(t), then the step
  };

  explicit AcceptancePolicy(const SolverSettings& settings)
      : restart_threshold_(settings.restart_threshold),
        residual_limit_(settings.residual_limit),
        safeguard_threshold_(settings.safeguard_threshold),
        safeguard_corrections_(settings.safeguard_corrections),
        step_limit_(settings.step_limit),
        dt_(settings.dt) {}

  /// The verdict on ||F(U(t), x(t), t)||_2 at the start of an update, in this order: a residual
  /// above restart_threshold (or not finite) restarts; otherwise a non-finite one or one above
  /// residual_limit stops the update; one above safeguard_threshold is corrected first.
  Verdict judge(double residual_norm) const {
    if (restart_threshold_ > 0.0 && !(residual_norm <= restart_threshold_)) return Verdict::restart;
    if (!std::isfinite(residual_norm)) return Verdict::non_finite;
    if (residual_norm > residual_limit_) return Verdict::over_limit;
    if (safeguard_corrections_ > 0 && residual_norm > safeguard_threshold_) return Verdict::correct_first;
    return Verdict::proceed;
  }

  /// Newton-GMRES steps and the tolerance of the residual safeguard's corrections.
  int safeguard_corrections() const { return safeguard_corrections_; }
  double safeguard_threshold() const { return safeguard_threshold_; }

  /// The step of U(t + dt) = U(t) + step U_dot: dt, or less so that max_k |step U_dot_k| =
  /// step_limit (then `limited` is set).
  double step_scale(const Eigen::VectorXd& U_dot, bool& limited) const {
    double scale = dt_;
    if (step_limit_ > 0.0) {
      const double largest = dt_ * U_dot.lpNorm<Eigen::Infinity>();
      if (largest > step_limit_) {
        scale *= step_limit_ / largest;
        limited = true;
      }
    }
    return scale;
  }

 private:
  double restart_threshold_, residual_limit_, safeguard_threshold_;
  int safeguard_corrections_;
  double step_limit_, dt_;
};

}  // namespace hexmpc::solver
