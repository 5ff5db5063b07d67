#pragma once
// State terms for the Euler-angle model: sum_{i=1..9} s_i (x_i - x_ref_i)^2 plus the angle errors
// (phi, theta, psi) - eta_ref weighted with s11/4, s12/4, s13/4. For small errors q_e ~ [1, e/2],
// so these weights make the two costs agree to second order; s10 (on q_e0 = 1 - O(e^2)) has no
// counterpart. eta_ref = Euler angles of q_ref (A.8-A.10). Angle errors are not wrapped.
#include "model/attitude.hpp"
#include "model/euler_model.hpp"
#include "ocp/state_cost.hpp"

namespace hexmpc::ocp {

template <>
class StateCost<model::EulerModel> {
 public:
  using Model = model::EulerModel;
  using State = Model::State;

  StateCost(const StateWeights& s, const References& refs)
      : s_(s),
        angle_weights_(s.tail<3>() / 4.0),
        eta_ref_(model::quaternion_to_euler(refs.q_ref.normalized())) {}

  double value(const State& x, const StageReference& p) const {
    const Eigen::Matrix<double, 9, 1> e = x.head<9>() - p.x_ref;
    const Vec3 ea = x.segment<3>(Model::kAttitude) - eta_ref_;
    return (s_.head<9>().array() * e.array().square()).sum() + (angle_weights_.array() * ea.array().square()).sum();
  }

  void gradient(const State& x, const StageReference& p, State& out) const {
    out.head<9>() = 2.0 * s_.head<9>().cwiseProduct(x.head<9>() - p.x_ref);
    out.tail<3>() = 2.0 * angle_weights_.cwiseProduct(x.segment<3>(Model::kAttitude) - eta_ref_);
  }

 private:
  StateWeights s_;
  Vec3 angle_weights_;  // s11/4, s12/4, s13/4
  Vec3 eta_ref_;
};

}  // namespace hexmpc::ocp
