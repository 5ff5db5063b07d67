#pragma once
// Damped Newton-GMRES on F(U, x, t) = 0 of (13) at a fixed (x, t), which the converged reference
// (Method::converged) and the residual safeguard (AcceptancePolicy) share. Each step solves
// (dF/dU) dU = -F by correction_kmax GMRES iterations with forward-difference products about U
// (h = fd_step) and the solver's preconditioner, then halves the step until ||F|| falls (Armijo,
// at most 10 halvings); a step that does not make ||F|| fall is not taken and ends the
// corrections. The shooting type (single_shooting.hpp, multiple_shooting.hpp) supplies the parts
// that differ: with multiple shooting the step is in (U, X, Lambda), condensed as the
// continuation's, and ||F|| includes the defects. All buffers are allocated in the constructor.
#include <cmath>
#include <cstddef>

#include "model/types.hpp"
#include "solver/gmres.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/update_paths.hpp"

namespace hexmpc::solver {

using model::ModelStatus;

template <class Problem, class Nlp>
class NewtonCorrections {
 public:
  using State = typename Problem::State;
  using Parameters = typename Nlp::Parameters;

  /// For dim U = dimension, correction_kmax GMRES iterations, a right-preconditioned GMRES when
  /// the settings ask for stage_block.
  NewtonCorrections(int dimension, const SolverSettings& settings)
      : step_(dimension),
        U_line_(dimension),
        F_line_(dimension),
        minus_F_(dimension),
        gmres_(dimension, settings.correction_kmax, settings.preconditioner == Preconditioner::stage_block) {}

  /// At most max_steps steps from U (in/out) with F = F(U, x, t) (in/out, with its defects:
  /// only accepted steps replace it), stopping once ||F||_2 <= tolerance. U_trial and F_shifted
  /// are the caller's scratch. solve_linear(gmres, product, rhs, s) is the solver's GMRES solve
  /// (preconditioned at U when it is).
  template <class LinearSolve>
  CorrectionResult run(const Problem& problem, Nlp& nlp, double dtau, const State& x, const Parameters& p,
                       double h, int max_steps, double tolerance, Eigen::VectorXd& U, Eigen::VectorXd& F,
                       Eigen::VectorXd& U_trial, Eigen::VectorXd& F_shifted,
                       const LinearSolve& solve_linear) {
    CorrectionResult result;
    double norm = result.initial_norm = nlp.norm(F);
    const double inv_h = 1.0 / h;
    const Eigen::VectorXd& base = nlp.newton_base(F, F_line_);
    const double carry = nlp.newton_carry();
    while (std::isfinite(norm) && norm > tolerance && result.steps < max_steps) {
      ModelStatus status = ModelStatus::ok;
      if (!nlp.newton_rhs(problem, dtau, x, U, p, F, F_shifted, F_line_, minus_F_)) break;
      // (dF/dU) v by a forward difference about U.
      auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
        U_trial = U + h * v;
        if (nlp.sweep(problem, dtau, x, U_trial, p, carry, out) != ModelStatus::ok)
          status = ModelStatus::singular;
        out = (out - base) * inv_h;
      };
      step_.setZero();
      const GmresResult linear = solve_linear(gmres_, product, minus_F_, step_);
      result.gmres_iterations += linear.iterations;
      if (status != ModelStatus::ok || !step_.allFinite()) break;
      if (!nlp.newton_state_step(problem, dtau, x, U, p, step_, U_trial, F_line_)) break;
      double trial_norm = norm;
      if (!line_search(problem, nlp, dtau, x, p, U, norm, trial_norm)) break;
      U.swap(U_line_);
      F.swap(F_line_);
      nlp.accept_trial();
      norm = trial_norm;
      ++result.steps;
    }
    result.final_norm = norm;
    result.converged = norm <= tolerance;
    return result;
  }

  /// The heap bytes of its buffers and its GMRES.
  std::size_t allocated_bytes() const {
    const Eigen::Index doubles = step_.size() + U_line_.size() + F_line_.size() + minus_F_.size();
    return sizeof(double) * static_cast<std::size_t>(doubles) + gmres_.allocated_bytes();
  }
  /// The same for NewtonCorrections(dimension, settings), without building one.
  static std::size_t required_bytes(int dimension, const SolverSettings& settings) {
    return sizeof(double) * 4 * static_cast<std::size_t>(dimension) +
           MatrixFreeGmres::required_bytes(dimension, settings.correction_kmax,
                                           settings.preconditioner == Preconditioner::stage_block);
  }

 private:
  /// Armijo on ||F||: U_line = U + a step for a = 1, 1/2, ... 1/1024 until ||F(U_line)|| <
  /// (1 - 1e-4 a) norm (kLineSearchTrials trials); F_line and trial_norm are then those of U_line.
  /// False when none falls.
  bool line_search(const Problem& problem, Nlp& nlp, double dtau, const State& x, const Parameters& p,
                   const Eigen::VectorXd& U, double norm, double& trial_norm) {
    double a = 1.0;
    for (int trial = 0; trial < kLineSearchTrials; ++trial, a *= 0.5) {
      U_line_ = U + a * step_;
      if (!nlp.line_trial(problem, dtau, x, U_line_, p, a, F_line_, trial_norm)) continue;
      if (trial_norm < (1.0 - 1e-4 * a) * norm) return true;
    }
    return false;
  }

  Eigen::VectorXd step_, U_line_, F_line_, minus_F_;
  MatrixFreeGmres gmres_;
};

}  // namespace hexmpc::solver
