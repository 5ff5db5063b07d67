#pragma once
// Fixed-size types shared by every layer. Sizes are compile-time so the hot path never allocates.
#include <Eigen/Dense>

namespace hexmpc {

inline constexpr int kRotorCount = 6;
/// pi, for every layer (degrees <-> radians, angles of the airframe and the references).
inline constexpr double kPi = 3.14159265358979323846;

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Thrusts = Eigen::Matrix<double, kRotorCount, 1>;
using ThrustToTorque = Eigen::Matrix<double, 3, kRotorCount>;
/// The plant's state (Eq. 1): position, velocity, body rates, quaternion. The simulated vehicle
/// always flies it; a controller's model converts it to its own (Model::from_plant_state).
using PlantState = Eigen::Matrix<double, 13, 1>;

}  // namespace hexmpc

namespace hexmpc::model {

/// Outcome of one model evaluation. The Euler-angle model is singular at pitch = +-90 degrees
/// (W(eta) of Eq. B.14 loses rank); its derivatives are then not returned and the caller stops.
enum class ModelStatus { ok, singular };

/// Settings of the controller's prediction model (/controller/quaternion_stabilisation), beside
/// the airframe.
struct ModelSettings {
  /// kappa [1/s] of the norm-restoring term kappa (1 - |q|^2) q added to q_dot (7) in the
  /// quaternion model; 0 (the paper) leaves (7) as printed. On |q| = 1 the term vanishes, so the
  /// continuous model is unchanged; it only damps the growth of |q| that forward Euler (12a)
  /// causes at yaw rate w, by sqrt(1 + (w dtau / 2)^2) per step. Stable for kappa dtau < 1.
  double quaternion_stabilisation = 0.0;
};

}  // namespace hexmpc::model
