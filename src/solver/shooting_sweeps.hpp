#pragma once
// The sweeps that evaluate F of (13) for the C/GMRES solver, in single or multiple shooting.
//
// Single shooting (the paper, Sec. 3.2): the predicted states x_i and costates lambda_i follow
// from U and x(t) by one forward sweep (12a) and one backward sweep (12b, 12c); F = F_U, the
// stage blocks (12d, 12e).
//
// Multiple shooting (Shimizu, Ohtsuka and Diehl, 2009): X = (x_1..x_N) and Lambda =
// (lambda_1..lambda_N) are unknowns beside U, and (12a)-(12c) become residuals, the defects
//   F_X,i      = x_i + f(x_i, u_i) dtau - x_{i+1}              i = 0..N-1 (x_0 = x(t))
//   F_Lambda,i = lambda_{i+1} + H_x^T(x_i, lambda_{i+1}, u_i) dtau - lambda_i   i = 1..N-1
//   F_Lambda,N = phi_x^T(x_N) - lambda_N
// with F_U,i of (12d, 12e) at (x_i, lambda_{i+1}, u_i). The continuation asks dF/dt = -zeta F
// of every block; the state and costate blocks are solved for X_dot and Lambda_dot stage by stage
// (their Jacobians in X and Lambda are block-bidiagonal with -I on the diagonal), so GMRES still
// runs on U_dot alone. In forward differences of step h this condensing is a sweep: the point
// (U + h U_dot, X + h X_dot, Lambda + h Lambda_dot) is the forward sweep (12a) from x + h x_dot
// with U + h U_dot, in which each step subtracts c F_X,i, and the backward sweep (12b, 12c) that
// subtracts c F_Lambda,i, with the carry c = 1 - h zeta (a Newton step at a fixed (x, t) is
// c = 1 - h). carried_sweep() is that sweep; with c = 0 and no defects it is single shooting.
//
// All storage is allocated in the constructor; nothing here allocates afterwards.
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <vector>

#include "model/errors.hpp"
#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {

using model::ModelStatus;

template <class Problem>
class ShootingSweeps {
 public:
  using State = typename Problem::State;
  using Parameter = typename Problem::Parameter;
  using Trajectory = std::vector<State>;  // N + 1 grid points; index 0 unused for X and Lambda

  /// N stages of m = 3 nw entries of U; `multiple` sizes the unknowns X, Lambda and their defects.
  ShootingSweeps(int N, int m, bool multiple)
      : N_(N),
        m_(m),
        xs_(N + 1),
        lambdas_(N + 1),
        terms_(N),
        X_(multiple ? N + 1 : 0),
        Lambda_(multiple ? N + 1 : 0),
        defect_X_(multiple ? N + 1 : 0),
        defect_Lambda_(multiple ? N + 1 : 0) {
    for (auto* v : {&X_, &Lambda_, &defect_X_, &defect_Lambda_}) {
      for (State& s : *v) s.setZero();
    }
  }

  /// (12a)-(12e), (13) for U from x: the predicted x_i and lambda_i into xs(), lambdas() and
  /// F_U into F. With carry != 0 (multiple shooting), each forward step subtracts carry F_X,i
  /// and each backward step carry F_Lambda,i, the defects the last residual() left.
  ModelStatus carried_sweep(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                            const std::vector<Parameter>& p, double carry, Eigen::Ref<Eigen::VectorXd> F) {
    // The two sweeps are functions of their own: an update ran about 4% faster so than with both
    // in this one (BM_Update, best of 6 interleaved runs; the residual alone was the same).
    ++evaluations_;
    const bool forward_ok = forward_sweep(problem, dtau, x, U, p, carry);
    const bool backward_ok = backward_sweep(problem, dtau, U, p, carry, F);
    return forward_ok && backward_ok ? ModelStatus::ok : ModelStatus::singular;
  }

  /// Multiple shooting: F_U of (13) at (U, X, Lambda) into F and the defects F_X, F_Lambda into
  /// defect_X, defect_Lambda (both N + 1 long; F_X,i at i = 0..N-1, F_Lambda,i at i = 1..N).
  /// Every stage is evaluated at the given x_i, lambda_{i+1}, none from its neighbour's result.
  ModelStatus residual(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                       const std::vector<Parameter>& p, const Trajectory& X, const Trajectory& Lambda,
                       Eigen::Ref<Eigen::VectorXd> F, Trajectory& defect_X, Trajectory& defect_Lambda) {
    ++evaluations_;
    bool ok = true;
    for (int i = 0; i < N_; ++i) problem.stage_thrusts(U.segment(i * m_, m_), terms_[i]);
    for (int i = 0; i < N_; ++i) {  // F_X,i: (12a) as a residual
      const State& xi = i == 0 ? x : X[i];
      ok &= problem.prediction_stage(xi, p[i], dtau, terms_[i], defect_X[i]) == ModelStatus::ok;
      defect_X[i] -= X[i + 1];
    }
    problem.terminal_cost_x(X[N_], p[N_], defect_Lambda[N_]);  // F_Lambda,N: (12c)
    defect_Lambda[N_] -= Lambda[N_];
    State lambda;
    for (int i = N_ - 1; i >= 0; --i) {  // F_Lambda,i (12b) and F_U,i (12d, 12e)
      const State& xi = i == 0 ? x : X[i];
      ok &= problem.optimality_stage_and_costate(xi, Lambda[i + 1], U.segment(i * m_, m_), terms_[i], dtau,
                                                 F.segment(i * m_, m_), lambda) == ModelStatus::ok;
      if (i > 0) defect_Lambda[i] = lambda - Lambda[i];
    }
    return ok ? ModelStatus::ok : ModelStatus::singular;
  }

  /// The same at the solver's own X, Lambda, into its own defects.
  ModelStatus residual(const Problem& problem, double dtau, const State& x, const Eigen::VectorXd& U,
                       const std::vector<Parameter>& p, Eigen::Ref<Eigen::VectorXd> F) {
    return residual(problem, dtau, x, U, p, X_, Lambda_, F, defect_X_, defect_Lambda_);
  }

  /// sum ||F_X,i||^2 + ||F_Lambda,i||^2 of the given defects.
  double defect_squared_norm(const Trajectory& defect_X, const Trajectory& defect_Lambda) const {
    double s = 0.0;
    for (int i = 0; i < N_; ++i) s += defect_X[i].squaredNorm();
    for (int i = 1; i <= N_; ++i) s += defect_Lambda[i].squaredNorm();
    return s;
  }
  double defect_squared_norm() const { return defect_squared_norm(defect_X_, defect_Lambda_); }

  /// X, Lambda := the trajectories of the last carried_sweep() (the start-up, a restart, a new U):
  /// consistent with it, the defects are 0.
  void adopt_sweep() {
    for (int i = 1; i <= N_; ++i) {
      X_[i] = xs_[i];
      Lambda_[i] = lambdas_[i];
      defect_X_[i - 1].setZero();
      defect_Lambda_[i].setZero();
    }
  }

  /// dX = (xs - X) / h and dLambda = (lambdas - Lambda) / h after the sweep to the perturbed point.
  void difference_from_sweep(double inv_h, Trajectory& dX, Trajectory& dLambda) const {
    for (int i = 1; i <= N_; ++i) {
      dX[i] = (xs_[i] - X_[i]) * inv_h;
      dLambda[i] = (lambdas_[i] - Lambda_[i]) * inv_h;
    }
  }

  /// out = X + a dX (and the same for Lambda), from grid point 1.
  void offset(double a, const Trajectory& dX, const Trajectory& dLambda, Trajectory& outX,
              Trajectory& outLambda) const {
    for (int i = 1; i <= N_; ++i) {
      outX[i] = X_[i] + a * dX[i];
      outLambda[i] = Lambda_[i] + a * dLambda[i];
    }
  }

  /// X += a dX, Lambda += a dLambda.
  void advance(double a, const Trajectory& dX, const Trajectory& dLambda) {
    for (int i = 1; i <= N_; ++i) {
      X_[i] += a * dX[i];
      Lambda_[i] += a * dLambda[i];
    }
  }

  void set_trajectories(const Trajectory& X, const Trajectory& Lambda) {
    X_ = X;
    Lambda_ = Lambda;
  }

  /// Takes X, Lambda and the defects from another set (an accepted line-search trial).
  void swap_in(Trajectory& X, Trajectory& Lambda, Trajectory& defect_X, Trajectory& defect_Lambda) {
    X_.swap(X);
    Lambda_.swap(Lambda);
    defect_X_.swap(defect_X);
    defect_Lambda_.swap(defect_Lambda);
  }

  /// The heap bytes of its trajectories and stage terms.
  std::size_t allocated_bytes() const {
    std::size_t states = 0;
    for (const Trajectory* v : {&xs_, &lambdas_, &X_, &Lambda_, &defect_X_, &defect_Lambda_})
      states += v->capacity();
    return sizeof(State) * states + sizeof(typename Problem::StageTerms) * terms_.capacity();
  }
  /// The same for ShootingSweeps(N, m, multiple), without building one: x_i and lambda_i on the
  /// N + 1 grid points and N stage terms, with multiple shooting X, Lambda and their defects.
  static std::size_t required_bytes(int N, bool multiple) {
    const std::size_t points = static_cast<std::size_t>(N) + 1;
    return sizeof(State) * points * (multiple ? 6 : 2) +
           sizeof(typename Problem::StageTerms) * static_cast<std::size_t>(N);
  }

  /// The evaluations of F so far (carried_sweep() and residual() calls, one each): the unit of an
  /// update's work, which solver/update_paths.hpp caps per path.
  long evaluations() const { return evaluations_; }

  const Trajectory& xs() const { return xs_; }
  const Trajectory& lambdas() const { return lambdas_; }
  const Trajectory& X() const { return X_; }
  const Trajectory& Lambda() const { return Lambda_; }
  const Trajectory& defect_X() const { return defect_X_; }
  const Trajectory& defect_Lambda() const { return defect_Lambda_; }

 private:
  // (12a) from x, each step less carry F_X,i. The thrusts of every stage on six rotors first:
  // the sweeps then read them well after they were written.
  HEXMPC_KERNEL bool forward_sweep(const Problem& problem, double dtau, const State& x,
                                   const Eigen::VectorXd& U, const std::vector<Parameter>& p, double carry) {
    for (int i = 0; i < N_; ++i) problem.stage_thrusts(U.segment(i * m_, m_), terms_[i]);
    bool ok = true;
    xs_[0] = x;
    for (int i = 0; i < N_; ++i) {
      ok &= problem.prediction_stage(xs_[i], p[i], dtau, terms_[i], xs_[i + 1]) == ModelStatus::ok;
      if (carry != 0.0) xs_[i + 1] -= carry * defect_X_[i];
    }
    return ok;
  }

  // (12c), then (12b), (12d), (12e) backwards, each step less carry F_Lambda,i; lambda_0 is not
  // needed but costs nothing.
  HEXMPC_KERNEL bool backward_sweep(const Problem& problem, double dtau, const Eigen::VectorXd& U,
                                    const std::vector<Parameter>& p, double carry,
                                    Eigen::Ref<Eigen::VectorXd> F) {
    bool ok = true;
    problem.terminal_cost_x(xs_[N_], p[N_], lambdas_[N_]);
    if (carry != 0.0) lambdas_[N_] -= carry * defect_Lambda_[N_];
    for (int i = N_ - 1; i >= 0; --i) {
      ok &= problem.optimality_stage_and_costate(xs_[i], lambdas_[i + 1], U.segment(i * m_, m_), terms_[i],
                                                 dtau, F.segment(i * m_, m_), lambdas_[i]) == ModelStatus::ok;
      if (carry != 0.0 && i > 0) lambdas_[i] -= carry * defect_Lambda_[i];
    }
    return ok;
  }

  int N_, m_;
  Trajectory xs_, lambdas_;                          // x_i, lambda_i of the last carried_sweep()
  std::vector<typename Problem::StageTerms> terms_;  // from the forward sweep, for the backward one
  Trajectory X_, Lambda_;                            // multiple shooting's unknowns
  Trajectory defect_X_, defect_Lambda_;              // F_X, F_Lambda at (U, X, Lambda)
  long evaluations_ = 0;                             // carried_sweep() and residual() calls
};

}  // namespace hexmpc::solver
