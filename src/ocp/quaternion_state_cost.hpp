#pragma once
// State terms of (21) for the quaternion model: sum_{i=1..9} s_i (x_i - x_ref_i)^2 +
// sum_{i=0..3} s_{i+10} (q_ei - q_zero_i)^2 with q_e = q_ref* (x) q (A.7), q_zero = [1 0 0 0].
#include "model/attitude.hpp"
#include "model/quaternion_model.hpp"
#include "ocp/state_cost.hpp"

namespace hexmpc::ocp {

/// M(a) with a (x) q = M(a) q: the Hamilton product is linear in its right factor.
inline Eigen::Matrix4d left_product_matrix(const Vec4& a) {
  Eigen::Matrix4d M;
  M << a[0], -a[1], -a[2], -a[3],  //
      a[1], a[0], -a[3], a[2],     //
      a[2], a[3], a[0], -a[1],     //
      a[3], -a[2], a[1], a[0];
  return M;
}

template <>
class StateCost<model::QuaternionModel> {
 public:
  using Model = model::QuaternionModel;
  using State = Model::State;

  /// q_ref is normalised here.
  StateCost(const StateWeights& s, const References& refs)
      : s_(s),
        twice_s_(2.0 * s.head<9>()),
        error_map_(left_product_matrix(model::quaternion_conjugate(refs.q_ref.normalized()))),
        attitude_hessian_(2.0 * error_map_.transpose() * s.tail<4>().asDiagonal() * error_map_),
        attitude_offset_(2.0 * error_map_.transpose() * s.tail<4>().cwiseProduct(Vec4(1.0, 0.0, 0.0, 0.0))) {}

  double value(const State& x, const StageReference& p) const {
    const Eigen::Matrix<double, 9, 1> e = x.head<9>() - p.x_ref;
    const Vec4 qe = quaternion_error_residual(x);
    return (s_.head<9>().array() * e.array().square()).sum() + (s_.tail<4>().array() * qe.array().square()).sum();
  }

  /// d/dx of value(): 2 s_i (x_i - x_ref_i), and through q_e = M q (linear)
  /// 2 M^T S_q (M q - q_zero) = B q - b with B = 2 M^T S_q M and b = 2 M^T S_q q_zero, formed once.
  void gradient(const State& x, const StageReference& p, State& out) const {
    out.head<9>() = twice_s_.cwiseProduct(x.head<9>() - p.x_ref);
    out.tail<4>().noalias() = attitude_hessian_ * x.segment<4>(Model::kAttitude);
    out.tail<4>() -= attitude_offset_;
  }

 private:
  /// q_e - q_zero, Eq. (A.7) and (21).
  Vec4 quaternion_error_residual(const State& x) const {
    Vec4 qe = error_map_ * x.segment<4>(Model::kAttitude);
    qe[0] -= 1.0;
    return qe;
  }

  StateWeights s_;
  Eigen::Matrix<double, 9, 1> twice_s_;  // 2 s_1..2 s_9
  Eigen::Matrix4d error_map_;            // M(q_ref*): q_e = M q
  Eigen::Matrix4d attitude_hessian_;     // B
  Vec4 attitude_offset_;                 // b
};

}  // namespace hexmpc::ocp
