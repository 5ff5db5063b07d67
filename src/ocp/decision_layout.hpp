#pragma once
// Layout of one stage of the decision vector U (13): stopped rotors leave the optimisation, so a
// stage is [u_w (nw), u'_w (nw), mu_w (nw)] over the nw working rotors (paper-notes.md).
#include <array>

#include "model/rotors.hpp"
#include "model/types.hpp"

namespace hexmpc::ocp {

inline constexpr int kMaxStageDimension = 3 * kRotorCount;
/// One stage of U, fixed capacity (no heap), runtime size 3 nw.
using StageVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStageDimension, 1>;
/// Jacobian of one stage block of F with respect to one stage of U, fixed capacity.
using StageMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  kMaxStageDimension, kMaxStageDimension>;
using ConstStageRef = Eigen::Ref<const Eigen::VectorXd>;
using StageRef = Eigen::Ref<Eigen::VectorXd>;

class DecisionLayout {
 public:
  explicit DecisionLayout(const model::RotorFailure& failure) : working_count_(0) {
    for (int r = 1; r <= kRotorCount; ++r) {
      if (failure.is_working(r)) index_[working_count_++] = r - 1;
    }
  }

  /// nw, the number of working rotors.
  int working_count() const { return working_count_; }
  /// 3 nw: one stage of U.
  int stage_dimension() const { return 3 * working_count_; }
  /// 0-based index into Thrusts of the j-th working rotor.
  int rotor_index(int j) const { return index_[j]; }

  /// Offsets of the three blocks inside a stage.
  int thrust_offset() const { return 0; }
  int dummy_offset() const { return working_count_; }
  int multiplier_offset() const { return 2 * working_count_; }

  /// The full six-vector of a stage's block (thrusts, dummies or multipliers); stopped rotors 0.
  Thrusts expand(const ConstStageRef& stage, int block_offset) const {
    Thrusts out;
    expand(stage, block_offset, out);
    return out;
  }
  /// The same into `out`, written in place (no temporary to copy on the hot path).
  void expand(const ConstStageRef& stage, int block_offset, Thrusts& out) const {
    out.setZero();
    for (int j = 0; j < working_count_; ++j) out[index_[j]] = stage[block_offset + j];
  }
  Thrusts thrusts(const ConstStageRef& stage) const { return expand(stage, thrust_offset()); }
  Thrusts dummy_inputs(const ConstStageRef& stage) const { return expand(stage, dummy_offset()); }
  Thrusts multipliers(const ConstStageRef& stage) const { return expand(stage, multiplier_offset()); }

 private:
  std::array<int, kRotorCount> index_{};
  int working_count_;
};

}  // namespace hexmpc::ocp
