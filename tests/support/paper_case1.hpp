#pragma once
// The paper's case 1 (rotor 6 stopped): Tables 1-3, u_max = 6 N, and the initial state of Sec. 4.2.
#include "model/airframe.hpp"
#include "model/quaternion_model.hpp"
#include "model/rotors.hpp"
#include "ocp/problem.hpp"

namespace hexmpc::test {

inline ocp::CostWeights paper_case1_weights() {
  ocp::CostWeights w;
  w.state << 1, 1, 10, 0.1, 0.1, 0.1, 0.1, 0.1, 0, 0, 25, 25, 0;  // Table 2
  w.input << 1, 1, 1, 1, 1, 0;                                    // Table 3
  w.dummy << 0.01, 0.01, 0.01, 0.01, 0.01, 0;
  return w;
}

inline ocp::References paper_case1_references(const model::Airframe& a) {
  ocp::References r;
  const double q = a.mass() * a.gravity() / 4.0;
  r.u_ref << q, q, 0.0, q, q, 0.0;  // Table 1
  return r;
}

/// x0 of Sec. 4.2: position 0, velocity [1 0 -2], rates [0 2 0], q = [0.697 0 0.717 0] normalised.
inline model::QuaternionModel::State paper_initial_state() {
  model::QuaternionModel::State x;
  x << 0, 0, 0, 1, 0, -2, 0, 2, 0, 0.697, 0, 0.717, 0;
  x.segment<4>(9).normalize();
  return x;
}

/// Case 1's OCP on the quaternion model, with the paper's dummy bounds (19) or another bound policy.
template <class Bounds = ocp::DummyInputBounds>
ocp::Problem<model::QuaternionModel, Bounds> paper_case1_problem(const model::Airframe& a) {
  return ocp::Problem<model::QuaternionModel, Bounds>(
      model::QuaternionModel(a), ocp::ThrustBounds(a), model::RotorFailure::paper_case(1),
      paper_case1_weights(), paper_case1_references(a), Bounds());
}

}  // namespace hexmpc::test
