#pragma once
// Weights and references of the performance index (21) and the yaw-rate reference (22).
#include <cmath>
#include <optional>

#include "model/types.hpp"

namespace hexmpc::ocp {

/// s1..s13 of Table 2 (S_f = diag[s1..s13]): s1-s3 position, s4-s6 velocity, s7-s9 body rates,
/// s10-s13 the quaternion error components q_e0..q_e3.
inline constexpr int kStateWeightCount = 13;
using StateWeights = Eigen::Matrix<double, kStateWeightCount, 1>;
/// x_ref1..x_ref9 of (21): position, velocity, body rates.
using TranslationalReference = Eigen::Matrix<double, 9, 1>;

/// Weights of (21). Input terms are per rotor (Table 3); a stopped rotor's entries are ignored.
struct CostWeights {
  StateWeights state = StateWeights::Zero();
  /// Terminal weights of phi in (21); the stage weights when unset (Sec. 3.3).
  std::optional<StateWeights> terminal_state;
  Thrusts input = Thrusts::Zero();  // r_1..r_6
  Thrusts dummy = Thrusts::Zero();  // r'_1..r'_6, the linear dummy penalty -r'_i u'_i

  const StateWeights& terminal() const { return terminal_state ? *terminal_state : state; }
};

/// Sigmoid yaw-rate reference (22): x_ref9(t) = w3bar / (1 + exp(-(t - t_mid))), t_mid = 2 s.
struct YawRateReference {
  bool enabled = false;
  double w3bar = 0.0;  // [rad/s]
  double t_mid = 2.0;  // [s]
  double value(double t) const { return w3bar / (1.0 + std::exp(-(t - t_mid))); }
};

/// The reference p(tau) at one instant: what the state cost needs on one grid point.
struct StageReference {
  TranslationalReference x_ref;
};

/// References of (21): x_ref (constant unless the yaw-rate reference (22) drives x_ref9), q_ref and
/// u_ref (constant).
struct References {
  TranslationalReference x_ref = TranslationalReference::Zero();
  Vec4 q_ref = Vec4(1.0, 0.0, 0.0, 0.0);
  Thrusts u_ref = Thrusts::Zero();
  YawRateReference yaw_rate;

  StageReference at(double t) const {
    StageReference p{x_ref};
    if (yaw_rate.enabled) p.x_ref[8] = yaw_rate.value(t);
    return p;
  }
};

/// Throws ParameterError ("/state/3", "/input/0", "/q_ref", ...) for negative or non-finite
/// weights, a non-finite reference or a zero q_ref.
void validate(const CostWeights& weights);
void validate(const References& references);

}  // namespace hexmpc::ocp
