#pragma once
// Single shooting, the paper's F (Sec. 3.2): the predicted states x_i and costates lambda_i follow
// from U and x(t) by one forward sweep (12a) and one backward sweep (12b, 12c), and F = F_U, the
// stage blocks (12d, 12e) of (13). The unknowns are U alone.
//
// One of the two shooting types that ContinuationGmres (continuation_gmres.hpp) and
// NewtonCorrections (newton_corrections.hpp) run on; MultipleShootingNlp (multiple_shooting.hpp)
// is its sibling with the same members. Here the hooks for the extra unknowns do nothing.
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "solver/shooting_sweeps.hpp"

namespace hexmpc::solver {

template <class Problem>
class SingleShootingNlp {
 public:
  using State = typename Problem::State;
  using Parameters = std::vector<typename Problem::Parameter>;
  using Trajectory = std::vector<State>;

  /// N stages of m = 3 nw entries of U; `corrections` is that of MultipleShootingNlp (no
  /// buffers of its own here).
  SingleShootingNlp(int N, int m, bool /*corrections*/) : sweeps_(N, m, false) {}

  /// F(U, x, t) of (13) into F by (12a)-(12e); carry is multiple shooting's and 0 here.
  ModelStatus sweep(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                    const Parameters& p, double carry, Eigen::Ref<Eigen::VectorXd> F) {
    return sweeps_.carried_sweep(problem, dtau, x, U, p, carry, F);
  }

  /// The start-up's F(U, x0, t0) (Algorithm 1, step 1).
  ModelStatus start(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                    const Parameters& p, Eigen::Ref<Eigen::VectorXd> F) {
    return sweep(problem, dtau, x, U, p, 0.0, F);
  }
  /// F at the current unknowns: F(U, x, t).
  ModelStatus residual(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                       const Parameters& p, Eigen::Ref<Eigen::VectorXd> F) {
    return sweep(problem, dtau, x, U, p, 0.0, F);
  }
  /// A new U (set_decision()): nothing else to resimulate.
  void mark_stale() {}

  /// F evaluations so far (ShootingSweeps::evaluations()).
  long evaluations() const { return sweeps_.evaluations(); }

  /// ||F||_2.
  double norm(const Eigen::VectorXd& F) const { return F.norm(); }
  double defect_norm() const { return 0.0; }

  /// The continuation's carry of the defects per sweep: none.
  static double continuation_carry(double /*h*/, double /*zeta*/) { return 0.0; }
  /// After GMRES's U_dot: no state or costate rates to form.
  ModelStatus state_rates(const Problem&, double, const State&, const Eigen::VectorXd&,
                          const Eigen::VectorXd&, double, const Parameters&, double, Eigen::VectorXd&,
                          Eigen::VectorXd&) {
    return ModelStatus::ok;
  }
  bool rates_finite() const { return true; }
  /// U advances alone (ContinuationGmres::update).
  void advance(double /*step_scale*/) {}

  // The Newton-GMRES corrections (newton_corrections.hpp): the step is in U alone.
  /// The products difference sweeps about F itself, with no carry.
  const Eigen::VectorXd& newton_base(const Eigen::VectorXd& F, const Eigen::VectorXd& /*F_line*/) const {
    return F;
  }
  static double newton_carry() { return 0.0; }
  /// The right-hand side of (dF/dU) dU = -F.
  bool newton_rhs(const Problem&, double, const State&, const Eigen::VectorXd&, const Parameters&,
                  const Eigen::VectorXd& F, Eigen::VectorXd& /*F_shifted*/, Eigen::VectorXd& /*F_line*/,
                  Eigen::VectorXd& minus_F) {
    minus_F = -F;
    return true;
  }
  bool newton_state_step(const Problem&, double, const State&, const Eigen::VectorXd&, const Parameters&,
                         const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::VectorXd&) {
    return true;
  }
  /// ||F(U + a dU, x, t)||_2 of a line-search trial into trial_norm (false: model singular).
  bool line_trial(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U_line,
                  const Parameters& p, double /*a*/, Eigen::VectorXd& F_line, double& trial_norm) {
    if (sweep(problem, dtau, x, U_line, p, 0.0, F_line) != ModelStatus::ok) return false;
    trial_norm = F_line.norm();
    return true;
  }
  void accept_trial() {}

  /// Where the sweeps' x_i and lambda_i are, for locating a non-finite F: all of them, from 0.
  const Trajectory& predicted_states() const { return sweeps_.xs(); }
  const Trajectory& predicted_costates() const { return sweeps_.lambdas(); }
  static constexpr int kFirstUnknownPoint = 0;

  /// Multiple shooting's unknowns and defects: empty.
  const Trajectory& states() const { return sweeps_.X(); }
  const Trajectory& costates() const { return sweeps_.Lambda(); }
  const Trajectory& state_defects() const { return sweeps_.defect_X(); }
  const Trajectory& costate_defects() const { return sweeps_.defect_Lambda(); }
  [[noreturn]] void set_trajectories(const Trajectory&, const Trajectory&) {
    throw std::invalid_argument("set_shooting_trajectories needs shooting = multiple and N + 1 states each");
  }

  /// The heap bytes of its buffers (the sweeps').
  std::size_t allocated_bytes() const { return sweeps_.allocated_bytes(); }
  static std::size_t required_bytes(int N, bool /*corrections*/) {
    return ShootingSweeps<Problem>::required_bytes(N, false);
  }

 private:
  ShootingSweeps<Problem> sweeps_;
};

}  // namespace hexmpc::solver
