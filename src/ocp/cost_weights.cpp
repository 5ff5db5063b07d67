#include "ocp/cost_weights.hpp"

#include <string>

#include "model/errors.hpp"

namespace hexmpc::ocp {
namespace {

template <class V>
void require_non_negative(const V& v, const std::string& field) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0.0) {
      throw ParameterError(field + "/" + std::to_string(i),
                           "weight " + field + "[" + std::to_string(i) + "] must be finite and >= 0");
    }
  }
}

template <class V>
void require_finite(const V& v, const std::string& field) {
  if (!v.allFinite()) throw ParameterError(field, "reference " + field + " must be finite");
}

}  // namespace

void validate(const CostWeights& weights) {
  require_non_negative(weights.state, "/state");
  if (weights.terminal_state) require_non_negative(*weights.terminal_state, "/terminal_state");
  require_non_negative(weights.input, "/input");
  require_non_negative(weights.dummy, "/dummy");
}

void validate(const References& references) {
  require_finite(references.x_ref, "/x_ref");
  require_finite(references.q_ref, "/q_ref");
  require_finite(references.u_ref, "/u_ref");
  if (references.q_ref.norm() < 1e-6) throw ParameterError("/q_ref", "q_ref must be a non-zero quaternion");
  if (!std::isfinite(references.yaw_rate.w3bar)) {
    throw ParameterError("/yaw_rate/w3bar", "w3bar must be finite");
  }
}

}  // namespace hexmpc::ocp
