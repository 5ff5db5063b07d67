#pragma once
// The cost policy seam: the state terms of (21) depend on the model's state, everything else of
// Problem<Model> does not. A model joins by specialising StateCost<Model> with
//   StateCost(const StateWeights& s, const References& refs);
//   double value(const State& x, const StageReference& p) const;          // state terms of L / phi
//   void gradient(const State& x, const StageReference& p, State& out) const;  // their d/dx (writes)
// Specialisations: quaternion_state_cost.hpp (Eq. 21), euler_state_cost.hpp.
#include "ocp/cost_weights.hpp"

namespace hexmpc::ocp {

template <class Model>
class StateCost;

}  // namespace hexmpc::ocp
