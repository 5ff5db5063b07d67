#pragma once
// Matrix-free GMRES (Saad and Schultz, 1986) without restart, as C/GMRES uses it (Ohtsuka, 2004):
// modified Gram-Schmidt Arnoldi, Givens rotations. kmax iterations (the paper's fixed count), or,
// with a relative tolerance, until the residual has fallen to that fraction of the initial one,
// kmax being the cap. All storage is allocated in the constructor; solve() does not allocate.
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {

struct GmresResult {
  int iterations = 0;                // Krylov vectors used (< kmax on breakdown or at the tolerance)
  double initial_residual_norm = 0;  // ||b - A x0||
  double residual_norm = 0;          // ||b - A x|| as the Givens recurrence gives it
  bool reached_tolerance = false;    // residual_norm <= tolerance ||b - A x0|| (a tolerance was set)
};

class MatrixFreeGmres {
 public:
  /// right_preconditioned: also keeps the kmax preconditioned basis vectors M^-1 v_k, which
  /// solve_right_preconditioned() needs. relative_tolerance in [0, 1): 0 iterates kmax times
  /// (apart from a breakdown); else a solve stops after the iteration at which the residual
  /// ||b - A x_k|| (the Givens recurrence's, no extra product) is at most relative_tolerance
  /// ||b - A x0||.
  MatrixFreeGmres(int n, int kmax, bool right_preconditioned = false, double relative_tolerance = 0.0)
      : n_(n),
        kmax_(kmax),
        relative_tolerance_(relative_tolerance),
        V_(n, kmax + 1),
        Z_(right_preconditioned ? n : 0, right_preconditioned ? kmax : 0),
        H_(kmax + 1, kmax),
        cos_(kmax),
        sin_(kmax),
        rhs_(kmax + 1),
        y_(kmax),
        w_(n),
        r0_(n) {}

  int dimension() const { return n_; }
  int kmax() const { return kmax_; }

  /// The heap bytes its storage holds: the basis V (n x kmax+1), Z = M^-1 V (n x kmax, when
  /// right_preconditioned), the Hessenberg H (kmax+1 x kmax), the rotations cos, sin and the rotated
  /// right-hand side, y and w, r0.
  std::size_t allocated_bytes() const {
    const Eigen::Index doubles = V_.size() + Z_.size() + H_.size() + cos_.size() + sin_.size() + rhs_.size() +
                                 y_.size() + w_.size() + r0_.size();
    return sizeof(double) * static_cast<std::size_t>(doubles);
  }
  /// The same for MatrixFreeGmres(n, kmax, right_preconditioned), without building one.
  static std::size_t required_bytes(int n, int kmax, bool right_preconditioned) {
    const std::size_t rows = n, krylov = kmax;
    const std::size_t basis = rows * (krylov + 1) + (right_preconditioned ? rows * krylov : 0);
    return sizeof(double) * (basis + (krylov + 1) * krylov + 4 * krylov + 1 + 2 * rows);
  }

  /// Solves A x = b approximately with kmax iterations from the initial guess x (in/out).
  /// product(v, out) must write out = A v; v and out are Eigen::Ref to length-n vectors.
  template <class Product>
  GmresResult solve(const Product& product, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    product(x, r0_);
    r0_ = b - r0_;
    return iterate(product, NoPreconditioner{}, r0_, x);
  }

  /// The same from the residual r0 = b - A x0 of the initial guess, when the caller has it
  /// without a product (C/GMRES does: cgmres_solver.hpp). r0 may be any length-n vector.
  template <class Product>
  GmresResult solve_from_residual(const Product& product, const Eigen::VectorXd& r0, Eigen::VectorXd& x) {
    return iterate(product, NoPreconditioner{}, r0, x);
  }

  /// The same with right preconditioning: the Krylov space is built for A M^-1 and x = x0 +
  /// M^-1 V y, kept as x0 + Z y with z_k = M^-1 v_k. These are the iterates of GMRES on
  /// (A M^-1) y = b from y0 = M x0, without ever forming M x0. apply_inverse(v, out) must write
  /// out = M^-1 v (out and v distinct); it is called once per iteration. Needs the constructor's
  /// right_preconditioned.
  template <class Product, class InversePreconditioner>
  GmresResult solve_right_preconditioned_from_residual(const Product& product,
                                                       const InversePreconditioner& apply_inverse,
                                                       const Eigen::VectorXd& r0, Eigen::VectorXd& x) {
    return iterate(product, apply_inverse, r0, x);
  }

 private:
  struct NoPreconditioner {};

  template <class Product, class InversePreconditioner>
  HEXMPC_KERNEL GmresResult iterate(const Product& product, const InversePreconditioner& apply_inverse,
                                    const Eigen::VectorXd& r0, Eigen::VectorXd& x) {
    constexpr bool preconditioned = !std::is_same_v<InversePreconditioner, NoPreconditioner>;
    GmresResult result;
    w_ = r0;
    const double beta = w_.norm();
    result.initial_residual_norm = result.residual_norm = beta;
    if (!(beta > 0.0)) return result;                  // exact, or non-finite (left for the caller to detect)
    const double target = relative_tolerance_ * beta;  // 0: never reached before kmax
    V_.col(0) = w_ * (1.0 / beta);
    rhs_.setZero();
    rhs_[0] = beta;
    int k = 0;
    for (; k < kmax_; ++k) {
      if constexpr (preconditioned) {
        apply_inverse(V_.col(k), Z_.col(k));
        product(Z_.col(k), w_);
      } else {
        product(V_.col(k), w_);
      }
      for (int j = 0; j <= k; ++j) {  // modified Gram-Schmidt
        H_(j, k) = V_.col(j).dot(w_);
        w_ -= H_(j, k) * V_.col(j);
      }
      H_(k + 1, k) = w_.norm();
      for (int j = 0; j < k; ++j) apply_rotation(j, H_(j, k), H_(j + 1, k));
      const double a = H_(k, k), h = H_(k + 1, k), r = std::hypot(a, h);
      cos_[k] = r > 0.0 ? a / r : 1.0;
      sin_[k] = r > 0.0 ? h / r : 0.0;
      H_(k, k) = r;
      H_(k + 1, k) = 0.0;
      rhs_[k + 1] = -sin_[k] * rhs_[k];
      rhs_[k] = cos_[k] * rhs_[k];
      // |rhs_{k+1}| = ||b - A x_{k+1}||: stop at a lucky breakdown, the tolerance or kmax.
      const bool converged = target > 0.0 && std::abs(rhs_[k + 1]) <= target;
      if (!(h > 1e-14 * r) || converged || k + 1 == kmax_) {
        result.reached_tolerance = converged;
        ++k;
        break;
      }
      V_.col(k + 1) = w_ * (1.0 / h);
    }
    // Back substitution H y = rhs on the k x k upper triangle, then x += V y (or Z y).
    for (int i = k - 1; i >= 0; --i) {
      double sum = rhs_[i];
      for (int j = i + 1; j < k; ++j) sum -= H_(i, j) * y_[j];
      y_[i] = sum / H_(i, i);
    }
    const Eigen::MatrixXd& basis = preconditioned ? Z_ : V_;
    for (int j = 0; j < k; ++j) x += y_[j] * basis.col(j);
    result.iterations = k;
    result.residual_norm = std::abs(rhs_[k]);
    return result;
  }

  void apply_rotation(int j, double& a, double& b) const {
    const double t = cos_[j] * a + sin_[j] * b;
    b = -sin_[j] * a + cos_[j] * b;
    a = t;
  }

  int n_, kmax_;
  double relative_tolerance_;
  Eigen::MatrixXd V_, Z_, H_;  // Z_ = M^-1 V (right-preconditioned solves only)
  // The Givens rotations (cos_k, sin_k) that make H upper triangular, the right-hand side beta e_1
  // they rotate (|rhs_k| is the residual after k iterations), the least-squares solution y, the
  // Arnoldi work vector w and the initial residual r0.
  Eigen::VectorXd cos_, sin_, rhs_, y_, w_, r0_;
};

}  // namespace hexmpc::solver
