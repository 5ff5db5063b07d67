#pragma once
// The stage-block preconditioner of the GMRES solve of (15) (Preconditioner::stage_block):
// M = blockdiag(dF_i/dU_i) over the horizon stages, each block the exact stage Jacobian for
// frozen x_i and lambda_{i+1}. A stage block is nw independent 3x3 blocks, one per working rotor
// (Problem::rotor_jacobian), so M is stored and inverted as N nw 3x3 blocks in closed form
// (cofactors), with no dense factorisation. All storage is allocated in the constructor.
#include <Eigen/Dense>
#include <cstddef>

#include "model/types.hpp"
#include "solver/cpu_dispatch.hpp"

namespace hexmpc::solver {

class StageBlockPreconditioner {
 public:
  /// N stages of nw working rotors (dim U = 3 N nw).
  StageBlockPreconditioner(int N, int nw) : N_(N), nw_(nw), m_(3 * nw) {
    for (auto& k : inverse_) k.resize(N * nw);
  }

  /// The heap bytes of the nine arrays of inverse rotor-block entries (9 N nw doubles).
  std::size_t allocated_bytes() const {
    std::size_t doubles = 0;
    for (const auto& entries : inverse_) doubles += static_cast<std::size_t>(entries.size());
    return sizeof(double) * doubles;
  }
  /// The same for StageBlockPreconditioner(N, nw), without building one.
  static std::size_t required_bytes(int N, int nw) {
    return sizeof(double) * 9 * static_cast<std::size_t>(N) * static_cast<std::size_t>(nw);
  }

  /// Forms M^-1 at the decision U: every rotor block inverted in closed form.
  template <class Problem>
  HEXMPC_KERNEL void factor(const Problem& problem, const Eigen::VectorXd& U) {
    for (int i = 0; i < N_; ++i) {
      const auto stage = U.segment(i * m_, m_);
      for (int j = 0; j < nw_; ++j) {
        const Mat3 inv = inverse_3x3(problem.rotor_jacobian(stage, j));
        const int k = i * nw_ + j;
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) inverse_[3 * a + b][k] = inv(a, b);
        }
      }
    }
  }

  /// out = M^-1 v. out and v must not overlap.
  void apply_inverse(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) const {
    const int nw = nw_;
    for (int i = 0; i < N_; ++i) {
      // The stage's three blocks (thrusts, then the bound variables a and b) of v and out, and
      // the nine entries of each rotor's inverse block, all contiguous over the rotors j.
      const double* __restrict v0 = v.data() + i * m_;
      const double* __restrict v1 = v0 + nw;
      const double* __restrict v2 = v1 + nw;
      double* __restrict o0 = out.data() + i * m_;
      double* __restrict o1 = o0 + nw;
      double* __restrict o2 = o1 + nw;
      const double* k[9];
      for (int e = 0; e < 9; ++e) k[e] = inverse_[e].data() + i * nw;
      for (int j = 0; j < nw; ++j) {
        const double a = v0[j], b = v1[j], c = v2[j];
        o0[j] = k[0][j] * a + k[1][j] * b + k[2][j] * c;
        o1[j] = k[3][j] * a + k[4][j] * b + k[5][j] * c;
        o2[j] = k[6][j] * a + k[7][j] * b + k[8][j] * c;
      }
    }
  }

  /// The inverse of a 3x3 matrix by cofactors (Cramer's rule); non-finite when J is singular.
  static Mat3 inverse_3x3(const Mat3& J) {
    Mat3 C;  // cofactors
    C(0, 0) = J(1, 1) * J(2, 2) - J(1, 2) * J(2, 1);
    C(0, 1) = J(1, 2) * J(2, 0) - J(1, 0) * J(2, 2);
    C(0, 2) = J(1, 0) * J(2, 1) - J(1, 1) * J(2, 0);
    C(1, 0) = J(0, 2) * J(2, 1) - J(0, 1) * J(2, 2);
    C(1, 1) = J(0, 0) * J(2, 2) - J(0, 2) * J(2, 0);
    C(1, 2) = J(0, 1) * J(2, 0) - J(0, 0) * J(2, 1);
    C(2, 0) = J(0, 1) * J(1, 2) - J(0, 2) * J(1, 1);
    C(2, 1) = J(0, 2) * J(1, 0) - J(0, 0) * J(1, 2);
    C(2, 2) = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    const double inv_det = 1.0 / (J(0, 0) * C(0, 0) + J(0, 1) * C(0, 1) + J(0, 2) * C(0, 2));
    return C.transpose() * inv_det;
  }

 private:
  int N_, nw_, m_;
  // (M^-1)_{ab} of rotor j at stage i in inverse_[3a + b][i nw + j]: nine arrays over the rotors.
  Eigen::VectorXd inverse_[9];
};

}  // namespace hexmpc::solver
