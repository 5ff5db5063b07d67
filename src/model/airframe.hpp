#pragma once
// Airframe constants of Table 4 and the matrices of Eq. (3). Validated once, immutable afterwards.
#include "model/types.hpp"

namespace hexmpc::model {

/// Raw airframe parameters as a scenario gives them; defaults are the paper's Table 4.
struct AirframeParameters {
  double mass = 1.608;                 // m [kg]
  double gravity = 9.81;               // g [m/s^2]
  double arm_length = 0.216;           // l [m]
  double rotor_coefficient = 1.60e-2;  // k [m], thrust to reaction torque
  double drag_coefficient = 1.0e-2;    // gamma [N m s/rad], yaw drag D = diag(0, 0, gamma)
  double u_min = 0.1046;               // thrust bounds (18) [N]
  double u_max = 6.0;
  /// Full inertia matrix [kg m^2]; Table 4's products entered as printed (paper-notes.md):
  /// I = [[Ixx, Ixy, Izx], [Ixy, Iyy, Iyz], [Izx, Iyz, Izz]].
  Mat3 inertia = paper_inertia();

  static Mat3 paper_inertia();
};

/// Validated, immutable airframe with the derived matrices the models need.
class Airframe {
 public:
  /// Throws ParameterError naming the field ("/mass", "/inertia", ...) when a value is invalid.
  explicit Airframe(const AirframeParameters& p);
  Airframe() : Airframe(AirframeParameters{}) {}

  const AirframeParameters& parameters() const { return p_; }
  double mass() const { return p_.mass; }
  double gravity() const { return p_.gravity; }
  double u_min() const { return p_.u_min; }
  double u_max() const { return p_.u_max; }
  double drag_coefficient() const { return p_.drag_coefficient; }
  const Mat3& inertia() const { return p_.inertia; }
  const Mat3& inertia_inverse() const { return inertia_inverse_; }
  /// T of Eq. (3): body torque per unit rotor thrust, built from the rotor layout.
  const ThrustToTorque& thrust_to_torque() const { return T_; }
  /// D of Eq. (3).
  const Mat3& drag() const { return D_; }
  /// Thrust of each of six rotors in a static hover, mg/6.
  double hover_thrust_six() const { return p_.mass * p_.gravity / kRotorCount; }

 private:
  AirframeParameters p_;
  Mat3 inertia_inverse_;
  ThrustToTorque T_;
  Mat3 D_;
};

}  // namespace hexmpc::model
