#pragma once
// The start-up of C/GMRES at T(0) = 0 (Sec. 3.2): Newton's method on (17),
//   dH/du(x0, lambda_1 = phi_x(x0), u_0, mu_0) = 0,  C(x0, u_0) = 0,
// for one stage [u_w, u'_w, mu_w] of the working rotors, with a backtracking line search on the
// residual norm. No heap allocation (fixed-capacity stage storage).
#include <cmath>

#include <Eigen/LU>

#include "ocp/decision_layout.hpp"

namespace hexmpc::solver {

struct ZeroHorizonNewtonResult {
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;  // ||[dH/du; C]||_2 at the returned stage
};

/// Solves (17) from the stage in `stage` (in/out) to ||residual||_2 <= tolerance, at most
/// max_iterations Newton steps.
template <class Problem>
ZeroHorizonNewtonResult solve_zero_horizon(const Problem& problem, const typename Problem::State& x0,
                                           const typename Problem::Parameter& p0, double tolerance, int max_iterations,
                                           ocp::StageVector& stage) {
  using State = typename Problem::State;
  const int m = problem.stage_dimension();
  State lambda1;
  problem.terminal_cost_x(x0, p0, lambda1);  // lambda_1(0) = phi_x(x0), since dtau = 0
  ocp::StageVector r(m), trial(m), r_trial(m), step(m);
  ocp::StageMatrix J(m, m);
  auto residual = [&](const ocp::StageVector& s, ocp::StageVector& out) {
    problem.optimality_stage(x0, lambda1, s, p0, out);
    return out.norm();
  };
  ZeroHorizonNewtonResult result;
  double norm = residual(stage, r);
  while (!(norm <= tolerance) && result.iterations < max_iterations && std::isfinite(norm)) {
    problem.optimality_stage_jacobian(stage, J);
    step = J.partialPivLu().solve(-r);
    double a = 1.0, trial_norm = norm;
    for (int halving = 0; halving < 40; ++halving, a *= 0.5) {
      trial = stage + a * step;
      trial_norm = residual(trial, r_trial);
      if (trial_norm < (1.0 - 1e-4 * a) * norm) break;
    }
    ++result.iterations;
    if (!(trial_norm < norm)) break;  // no descent along the Newton direction
    stage = trial;
    r = r_trial;
    norm = trial_norm;
  }
  result.residual_norm = norm;
  result.converged = norm <= tolerance;
  return result;
}

}  // namespace hexmpc::solver
