#pragma once
// Multiple shooting (Shimizu, Ohtsuka and Diehl, 2009): X = (x_1..x_N) and Lambda =
// (lambda_1..lambda_N) are unknowns beside U, and (12a)-(12c) residuals, the defects of
// shooting_sweeps.hpp; F holds F_U (12d, 12e) and the defects. The continuation and the Newton
// corrections still run GMRES on U alone: the state and costate blocks are condensed by carried
// sweeps (shooting_sweeps.hpp), and their rates or steps follow from one more sweep.
//
// The sibling of SingleShootingNlp (single_shooting.hpp), with the same members, for
// ContinuationGmres (continuation_gmres.hpp) and NewtonCorrections (newton_corrections.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "solver/shooting_sweeps.hpp"

namespace hexmpc::solver {

template <class Problem>
class MultipleShootingNlp {
 public:
  using State = typename Problem::State;
  using Parameters = std::vector<typename Problem::Parameter>;
  using Trajectory = std::vector<State>;

  /// N stages of m = 3 nw entries of U; `corrections` sizes the line-search trial of the Newton
  /// corrections (X, Lambda and their defects).
  MultipleShootingNlp(int N, int m, bool corrections)
      : N_(N),
        sweeps_(N, m, true),
        dX_(N + 1),
        dLambda_(N + 1),
        X_try_(corrections ? N + 1 : 0),
        Lambda_try_(X_try_.size()),
        defect_X_try_(X_try_.size()),
        defect_Lambda_try_(X_try_.size()) {
    // Index 0 of these is never computed; zero, it stays finite when a swap moves it into X.
    for (auto* v : {&dX_, &dLambda_, &X_try_, &Lambda_try_, &defect_X_try_, &defect_Lambda_try_}) {
      for (State& state : *v) state.setZero();
    }
  }

  /// The carried sweep of shooting_sweeps.hpp: carry times the last defects subtracted per step.
  ModelStatus sweep(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                    const Parameters& p, double carry, Eigen::Ref<Eigen::VectorXd> F) {
    return sweeps_.carried_sweep(problem, dtau, x, U, p, carry, F);
  }

  /// The start-up (Algorithm 1, step 1): X, Lambda := the single-shooting sweep of U, no defects.
  ModelStatus start(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                    const Parameters& p, Eigen::Ref<Eigen::VectorXd> F) {
    const ModelStatus status = sweep(problem, dtau, x, U, p, 0.0, F);
    sweeps_.adopt_sweep();
    stale_ = false;
    return status;
  }
  /// F_U at (U, X, Lambda) and the defects; X, Lambda simulated afresh after mark_stale().
  ModelStatus residual(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                       const Parameters& p, Eigen::Ref<Eigen::VectorXd> F) {
    if (stale_) {
      if (sweep(problem, dtau, x, U, p, 0.0, F) != ModelStatus::ok) return ModelStatus::singular;
      sweeps_.adopt_sweep();
      stale_ = false;
    }
    return sweeps_.residual(problem, dtau, x, U, p, F);
  }
  /// A new U (set_decision()): X and Lambda follow it at the next residual().
  void mark_stale() { stale_ = true; }

  /// F evaluations so far (ShootingSweeps::evaluations()).
  long evaluations() const { return sweeps_.evaluations(); }

  /// ||F||_2 with the defects.
  double norm(const Eigen::VectorXd& F) const {
    return std::sqrt(F.squaredNorm() + sweeps_.defect_squared_norm());
  }
  /// sqrt(sum ||F_X,i||^2 + ||F_Lambda,i||^2) at the last residual.
  double defect_norm() const { return std::sqrt(sweeps_.defect_squared_norm()); }

  /// The defects decay as exp(-zeta t) too: a carry of 1 - h zeta per sweep.
  static double continuation_carry(double h, double zeta) { return 1.0 - h * zeta; }
  /// X_dot, Lambda_dot after GMRES's U_dot: the carried sweep to U + h U_dot from x1 at t1 is
  /// (X + h X_dot, Lambda + h Lambda_dot). Skipped when U_dot is not finite. scratch takes its F.
  ModelStatus state_rates(const Problem& problem, double dtau, const State& x1, const Eigen::VectorXd& U,
                          const Eigen::VectorXd& U_dot, double h, const Parameters& p, double carry,
                          Eigen::VectorXd& U_trial, Eigen::VectorXd& scratch) {
    if (!U_dot.allFinite()) return ModelStatus::ok;
    U_trial = U + h * U_dot;
    const ModelStatus status = sweep(problem, dtau, x1, U_trial, p, carry, scratch);
    sweeps_.difference_from_sweep(1.0 / h, dX_, dLambda_);
    return status;
  }
  bool rates_finite() const {
    for (int i = 1; i <= N_; ++i) {
      if (!dX_[i].allFinite() || !dLambda_[i].allFinite()) return false;
    }
    return true;
  }
  /// X += step_scale X_dot, Lambda += step_scale Lambda_dot, with U's step.
  void advance(double step_scale) { sweeps_.advance(step_scale, dX_, dLambda_); }

  // The Newton-GMRES corrections (newton_corrections.hpp). The step dz = (dU, dX, dLambda) takes
  // the defects D to 0, F_X(z + s dz) = (1 - s) F_X to first order, so a sweep from x with
  // U + s dU that carries 1 - s of D is (X + s dX, Lambda + s dLambda). GMRES solves for dU the
  // condensed (dF_U/dU) dU = -F_U - J_D D, J_D D the response of F_U to the defects. Its products
  // difference sweeps that carry all of D (they reproduce X, Lambda at dU = 0: F_line is their
  // base). J_D D and (dX, dLambda) are differences of sizes far from h: over steps scaled to the
  // defects and to dU (kShootingStep / size, at most 1), so that rounding in the sweeps does not
  // bound the residual Newton can reach, as a step h would at about 1e-6.
  const Eigen::VectorXd& newton_base(const Eigen::VectorXd& /*F*/, const Eigen::VectorXd& F_line) const {
    return F_line;
  }
  static double newton_carry() { return 1.0; }
  /// minus_F = -F_U - J_D D; F_line := the sweep that carries all of D (the products' base).
  bool newton_rhs(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                  const Parameters& p, const Eigen::VectorXd& F, Eigen::VectorXd& F_shifted,
                  Eigen::VectorXd& F_line, Eigen::VectorXd& minus_F) {
    const double size = scaled_step(defect_norm());
    if (sweep(problem, dtau, x, U, p, 1.0 - size, F_shifted) != ModelStatus::ok ||
        sweep(problem, dtau, x, U, p, 1.0, F_line) != ModelStatus::ok) {
      return false;
    }
    minus_F = -F - (F_shifted - F) / size;
    return true;
  }
  /// The step's X and Lambda parts (dX, dLambda) for GMRES's dU.
  bool newton_state_step(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                         const Parameters& p, const Eigen::VectorXd& step, Eigen::VectorXd& U_trial,
                         Eigen::VectorXd& F_line) {
    const double size = scaled_step(std::max(step.norm(), defect_norm()));
    U_trial = U + size * step;
    if (sweep(problem, dtau, x, U_trial, p, 1.0 - size, F_line) != ModelStatus::ok) return false;
    sweeps_.difference_from_sweep(1.0 / size, dX_, dLambda_);
    return rates_finite();
  }
  /// ||F||_2 with the defects at (U + a dU, X + a dX, Lambda + a dLambda) into trial_norm.
  bool line_trial(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U_line,
                  const Parameters& p, double a, Eigen::VectorXd& F_line, double& trial_norm) {
    sweeps_.offset(a, dX_, dLambda_, X_try_, Lambda_try_);
    if (sweeps_.residual(problem, dtau, x, U_line, p, X_try_, Lambda_try_, F_line, defect_X_try_,
                         defect_Lambda_try_) != ModelStatus::ok) {
      return false;
    }
    trial_norm =
        std::sqrt(F_line.squaredNorm() + sweeps_.defect_squared_norm(defect_X_try_, defect_Lambda_try_));
    return true;
  }
  /// The accepted trial's X, Lambda and defects become the unknowns'.
  void accept_trial() { sweeps_.swap_in(X_try_, Lambda_try_, defect_X_try_, defect_Lambda_try_); }

  /// Where to look for a non-finite F: the unknowns x_1..x_N, lambda_1..lambda_N (x_0 = x(t)).
  const Trajectory& predicted_states() const { return sweeps_.X(); }
  const Trajectory& predicted_costates() const { return sweeps_.Lambda(); }
  static constexpr int kFirstUnknownPoint = 1;

  const Trajectory& states() const { return sweeps_.X(); }
  const Trajectory& costates() const { return sweeps_.Lambda(); }
  const Trajectory& state_defects() const { return sweeps_.defect_X(); }
  const Trajectory& costate_defects() const { return sweeps_.defect_Lambda(); }
  /// Replaces X and Lambda (N + 1 entries each, index 0 unused); throws std::invalid_argument
  /// for the wrong length.
  void set_trajectories(const Trajectory& X, const Trajectory& Lambda) {
    const std::size_t points = static_cast<std::size_t>(N_) + 1;
    if (X.size() != points || Lambda.size() != points) {
      throw std::invalid_argument(
          "set_shooting_trajectories needs shooting = multiple and N + 1 states each");
    }
    sweeps_.set_trajectories(X, Lambda);
    stale_ = false;
  }

  /// The heap bytes of its buffers: the sweeps' and the rates and trial trajectories.
  std::size_t allocated_bytes() const {
    std::size_t states = 0;
    for (const Trajectory* v :
         {&dX_, &dLambda_, &X_try_, &Lambda_try_, &defect_X_try_, &defect_Lambda_try_}) {
      states += v->capacity();
    }
    return sweeps_.allocated_bytes() + sizeof(State) * states;
  }
  /// The same for MultipleShootingNlp(N, m, corrections), without building one.
  static std::size_t required_bytes(int N, bool corrections) {
    const std::size_t points = static_cast<std::size_t>(N) + 1;
    return ShootingSweeps<Problem>::required_bytes(N, true) + sizeof(State) * points * (corrections ? 6 : 2);
  }

 private:
  /// The step of a difference along a direction of this size: kShootingStep / size, at most 1.
  static double scaled_step(double size) { return size > kShootingStep ? kShootingStep / size : 1.0; }
  static constexpr double kShootingStep = 1e-6;

  int N_;
  ShootingSweeps<Problem> sweeps_;
  bool stale_ = false;  // X, Lambda to simulate afresh from U (set_decision())
  // X_dot, Lambda_dot (or a Newton step's parts), and a line-search trial (corrections only).
  Trajectory dX_, dLambda_, X_try_, Lambda_try_, defect_X_try_, defect_Lambda_try_;
};

}  // namespace hexmpc::solver
