#pragma once
// The true system: the quaternion model (8) of the true vehicle, integrated by SUNDIALS CVODE
// under zero-order-hold rotor commands. CVODE stops exactly at every sample boundary
// (CVodeSetStopTime) and is re-initialised wherever its input jumps, so no step straddles a
// discontinuity.
//
// The true vehicle may differ from the controller's model (PlantSettings): its own airframe, a
// thrust efficiency per rotor, a first-order thrust lag per rotor (six more ODE states) with an
// optional rate limit, and external forces and torques held over each sample. With the defaults
// (PlantSettings::ideal) it is the paper's simulation: the model itself with instant thrust.
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "model/airframe.hpp"
#include "model/named_enum.hpp"
#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

enum class IntegratorMethod { adams, bdf };
/// Their scenario names (/simulation/integrator/method).
inline constexpr NameTable<IntegratorMethod, 2> kIntegratorMethodNames{
    {{IntegratorMethod::adams, "adams"}, {IntegratorMethod::bdf, "bdf"}}};

struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::adams;  // Adams-Moulton: the plant is not stiff
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 100000;  // per sample interval
};

/// A first-order lag per rotor, tau T_dot = T_set - T, its rate |T_dot| at most rate_limit.
struct RotorDynamics {
  double time_constant = 0.0;  // tau [s]; 0: the thrust follows its set-point at once
  double rate_limit = 0.0;     // [N/s]; 0: none (needs tau > 0)
};

/// External force and torque on the true vehicle, constant over each control sample: a constant
/// part plus seeded Gaussian noise, white (a new draw every sample) or, with correlation_time > 0,
/// a first-order Gauss-Markov gust of that correlation time with the same standard deviation.
struct DisturbanceSettings {
  std::array<double, 3> force{};   // world frame [N] (a steady wind)
  std::array<double, 3> torque{};  // body frame [N m]
  double force_noise_std = 0.0;    // per component [N]
  double torque_noise_std = 0.0;   // per component [N m]
  double correlation_time = 0.0;   // [s]; 0: white noise held over each sample
  std::uint64_t seed = 1;
  bool active() const;
};

/// The true vehicle.
struct PlantSettings {
  model::AirframeParameters airframe;                  // its Table 4 parameters (default: the controller's)
  double mass_scale = 1.0;                             // the true mass is mass_scale * airframe.mass
  double inertia_scale = 1.0;                          // the true inertia is inertia_scale * airframe.inertia
  std::array<double, 6> efficiency{1, 1, 1, 1, 1, 1};  // thrust per commanded thrust, in (0, 1]
  RotorDynamics rotors;
  DisturbanceSettings disturbance;
  bool quaternion_projection = false;  // renormalise q at every sample boundary
  /// The paper's simulation: this airframe, instant thrust, no disturbance, no projection.
  static PlantSettings ideal(const model::AirframeParameters& a);
  bool has_rotor_lag() const { return rotors.time_constant > 0.0; }
  /// The airframe with the scales applied: what the plant flies.
  model::AirframeParameters true_airframe() const;
};

/// Checks the combination (the airframe is checked by model::Airframe). Throws ParameterError
/// naming the field relative to /plant, e.g. "/efficiency/2".
void validate(const PlantSettings& p);

/// CVODE failed. `flag` is CVODE's return code, `flag_name` its symbolic name.
class IntegratorError : public std::runtime_error {
 public:
  IntegratorError(int flag, std::string flag_name, double t, const std::string& what)
      : std::runtime_error(what), flag_(flag), flag_name_(std::move(flag_name)), t_(t) {}
  int flag() const { return flag_; }
  const std::string& flag_name() const { return flag_name_; }
  double t() const { return t_; }

 private:
  int flag_;
  std::string flag_name_;
  double t_;
};

class CvodePlant {
 public:
  using State = model::QuaternionModel::State;

  /// One SUNContext per plant, so plants in different threads share nothing.
  CvodePlant(const PlantSettings& plant, const IntegratorSettings& settings, double t0, const State& x0);
  /// The ideal plant of an airframe (PlantSettings::ideal).
  CvodePlant(const model::Airframe& airframe, const IntegratorSettings& settings, double t0, const State& x0);
  ~CvodePlant();
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  /// Integrates from t() to t_next with the rotor set-points u (the actuators' output) held
  /// constant, and the external force (world frame) and torque (body frame). Throws
  /// IntegratorError.
  void advance(double t_next, const Thrusts& u, const Vec3& force = Vec3::Zero(),
               const Vec3& torque = Vec3::Zero());

  /// The thrusts the rotors produce at t() when given the set-points u: efficiency * u at once
  /// without a lag; with a lag, the lag's state (before the first sample: efficiency * u, the
  /// rotors spun up to their first set-point).
  Thrusts rotor_thrusts(const Thrusts& u) const;

  /// The specific force an accelerometer fixed to the body reads at t() (issue 27): the
  /// acceleration less gravity in body axes, (e3 sum(T) + R(q)^T force) / m of (8), with T the
  /// rotors' thrusts under the set-points u (rotor_thrusts) and `force` the external force (world
  /// frame). After advance(t, u, force) it is the value just before t, under the held inputs.
  Vec3 specific_force(const Thrusts& u, const Vec3& force = Vec3::Zero()) const;

  double t() const { return t_; }
  const State& state() const { return x_; }
  /// The largest | |q| - 1 | at a sample boundary so far, before any projection: the drift of
  /// one sample with quaternion_projection, the accumulated drift without.
  double max_quaternion_norm_error() const { return max_norm_error_; }
  long steps() const;  // CVODE's internal steps so far, over every reinitialisation
  long reinitialisations() const { return reinits_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_;
  State x_;
  bool quaternion_projection_;
  double max_norm_error_ = 0.0;
  long reinits_ = 0;
  long steps_before_reinit_ = 0;  // CVodeGetNumSteps counts from the last CVodeReInit only
};

/// A classical fixed-step RK4 of the same model under the same held input, for checking CVODE.
CvodePlant::State rk4_advance(const model::QuaternionModel& m, const CvodePlant::State& x, const Thrusts& u,
                              double duration, int substeps);

}  // namespace hexmpc::sim
