#pragma once
// What the controller sees of the state (Sec. 5.1). On the Firefly, positions came from motion
// capture at 20 Hz, velocity was the difference of the two latest positions, and the IMU gave
// Euler angles and body rates at 700 Hz; the Euler angles were converted into a quaternion.
// Each channel here samples the true state on its own clock, holds the sample until the next
// one, and may add white noise; every reading may be delayed. With no channel set up
// (SensorSettings::ideal) the controller sees the true state at each control sample.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "model/named_enum.hpp"
#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

struct SensorChannel {
  double rate = 0.0;       // samples per second; 0: one sample at every control sample
  double noise_std = 0.0;  // standard deviation of white noise on each component (0: none)
  // Attitude and body rates only: a constant bias on each component, and the sensor's range:
  // readings beyond +-saturation read +-saturation (a gyro at its full scale; of the attitude,
  // roll and pitch only).
  std::array<double, 3> bias{};
  double saturation = std::numeric_limits<double>::infinity();
  bool limited() const {
    return bias[0] != 0.0 || bias[1] != 0.0 || bias[2] != 0.0 || std::isfinite(saturation);
  }
};

enum class VelocitySource {
  true_state,          // the true velocity, sampled with the position channel's clock
  position_difference  // (p_k - p_k-1) / (t_k - t_k-1) of the two latest position samples
};
/// Their scenario names (/sensors/velocity/source).
inline constexpr NameTable<VelocitySource, 2> kVelocitySourceNames{
    {{VelocitySource::true_state, "true_state"},
     {VelocitySource::position_difference, "position_difference"}}};

struct SensorSettings {
  bool ideal = true;       // the controller sees the true state; everything below is ignored
  SensorChannel position;  // [m]
  VelocitySource velocity = VelocitySource::true_state;  // as /sensors/velocity/source
  double velocity_noise_std = 0.0;  // [m/s], true_state only (a difference carries the position noise)
  SensorChannel attitude;           // noise on roll, pitch and yaw [rad], before the conversion (A.7)
  SensorChannel body_rates;         // [rad/s]
  /// An accelerometer (issue 27): the specific force in body axes [m/s^2], for a failure
  /// detector; it does not enter the state reading. Its noise has a stream of its own, so adding
  /// it changes no other channel's draws.
  bool has_accelerometer = false;
  SensorChannel accelerometer;
  /// ESC telemetry (issue 27): each rotor's speed [rad/s], omega_i = sqrt(T_i / k_T) of its true
  /// thrust just before each sample (T = k_T omega^2; `esc_thrust_coefficient` is the true
  /// rotors' k_T), held over its own clock, plus noise, never below 0; for a failure detector, not
  /// the state reading. Its noise has a stream of its own. No bias or range.
  bool has_esc = false;
  SensorChannel esc;
  double esc_thrust_coefficient = 8.54858e-6;  // the AscTec Firefly's (sim/esc_detector.hpp)
  double delay = 0.0;                          // every reading is this old when the controller gets it [s]
  std::uint64_t seed = 1;                      // of the noise; the same seed gives the same noise
};

/// Deterministic normal deviates: splitmix64-seeded xoshiro256** and the Box-Muller transform,
/// fully specified here so the noise does not depend on the standard library's distributions.
class NormalNoise {
 public:
  explicit NormalNoise(std::uint64_t seed);
  double operator()();  // one N(0, 1) deviate

 private:
  double uniform();  // in (0, 1)
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

class Sensors {
 public:
  using State = model::QuaternionModel::State;

  /// `dt` is the control sample period; the readings are built from the true states passed to
  /// measure() at the control samples, interpolated linearly (quaternions: then normalised)
  /// between them at each channel's sample instants.
  Sensors(const SensorSettings& settings, double dt);

  const SensorSettings& settings() const { return settings_; }

  /// The reading at control sample t from the true state x there. Call once per sample with
  /// increasing t. Before the first sample of a channel exists (t < delay), the channel reads
  /// the state at t = 0, and a differenced velocity reads the initial velocity.
  const State& measure(double t, const State& x);

  /// The accelerometer's reading at control sample t, from the true specific force just before t
  /// (CvodePlant::specific_force under the inputs held over the sample that ends at t; at t = 0,
  /// under the first command: the rotors start spun up to it). Call once per sample after
  /// measure(). A sample instant s of the accelerometer's clock reads the value
  /// of the first control sample at or after s (the thrust is held over each sample); before the
  /// first instant (t < delay) it reads the value at t = 0.
  const Vec3& measure_specific_force(double t, const Vec3& f);

  /// The ESC telemetry's reading at control sample t, from the rotors' true thrusts just before t
  /// (CvodePlant::rotor_thrusts after the sample that ends at t; at t = 0, under the first
  /// command), held over the ESC's clock as the accelerometer's. Call once per sample.
  const Thrusts& measure_rotor_speeds(double t, const Thrusts& thrust);

 private:
  /// A channel of true values given at the control samples and read on its own clock (the
  /// accelerometer, the ESC): a ring of (t_k, value), and the value of the first kept control
  /// sample at or after each of its instants.
  template <int N>
  struct HeldChannel {
    using Value = Eigen::Matrix<double, N, 1>;
    std::vector<std::pair<double, Value>> history;
    std::size_t head = 0, count = 0;
    long index = -2;  // the latest instant read; -1: before the first; -2: no call yet
    Value reading = Value::Zero();
  };
  // Keeps (t, v) in h; the true value of a new instant of c at t, or nullptr when none came
  // (before the first instant the reading is the value at t = 0).
  template <int N>
  const typename HeldChannel<N>::Value* new_instant(HeldChannel<N>& h, const SensorChannel& c, double t,
                                                    const typename HeldChannel<N>::Value& v);

  struct Sample {
    double t;
    State x;
  };
  State truth_at(double s) const;  // interpolated from the history
  // The channels' readings at t, each when a new sample of its clock has come (into reading_).
  void read_position(double t);
  void read_attitude(double t);
  void read_body_rates(double t);
  Vec3 draw3(double std);  // three normal draws times std (none when std = 0)
  // Index of the latest sample instant <= (t - delay) on a channel's clock, -1 before the first.
  long latest_index(const SensorChannel& c, double t) const;
  double sample_time(const SensorChannel& c, long index) const;

  SensorSettings settings_;
  double dt_;
  std::vector<Sample> history_;  // ring buffer of true states at control samples
  std::size_t head_ = 0, count_ = 0;
  NormalNoise noise_;
  long position_index_ = -2, attitude_index_ = -2, rates_index_ = -2;
  double position_t_ = 0.0;
  Vec3 position_ = Vec3::Zero(), previous_position_ = Vec3::Zero();
  double previous_position_t_ = 0.0;
  bool have_previous_position_ = false;
  State reading_ = State::Zero();
  // The accelerometer's f(t_k^-) and the ESC's rotor speeds, each with its own noise.
  HeldChannel<3> accelerometer_;
  NormalNoise accelerometer_noise_;
  HeldChannel<kRotorCount> esc_;
  NormalNoise esc_noise_;
};

}  // namespace hexmpc::sim
