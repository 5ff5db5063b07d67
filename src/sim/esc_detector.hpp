#pragma once
// A rotor-failure detector on ESC telemetry (issue 27's comparison, after PX4's motor failure
// detector, which compares each ESC's current with what its command predicts, against a threshold
// held for a time). Here the ESC reports each rotor's speed omega_i (sim/sensors.hpp); the
// detector predicts it from the command: the thrust the command asks, clipped to [u_min, u_max]
// and times the efficiency isolated so far (through the detector's own rotor lag when it models
// one), as a speed omega = sqrt(T / k_T) with the detector's own thrust coefficient k_T (the
// true vehicle's is hidden from it, as /plant is).
//
// Each rotor's predicted and measured speeds pass the same first-order filter of gain K; the
// residual r_i is their difference, and the statistic g_i = |r_i| / speed_scale, g = max_i g_i.
// With a modelled lag the command also passes through the shortest and the longest lag of
// rotor_time_constant x (1 +- lag_uncertainty), and r_i is the distance outside the three
// predictions (a lag 10 ms off the model otherwise left a residual over the threshold when a
// reconfigured controller stepped a command).
// Decision: g over the threshold for `persistence` seconds. Isolation: every rotor whose g_i is
// over the threshold then, each on its own reading: its efficiency is the ratio of the filtered
// speeds squared, (omega_measured / omega_predicted)^2 times the efficiency before; below
// `stop_below`, or a rotor faster than a healthy rotor under its command (stuck at a thrust: no
// input a controller can use), it is a stop; a loss isolated before that reads faster than its
// prediction is revised up. With a modelled rotor lag tau the ratio r approaches its end value as
// eta + c exp(-t / tau), so the efficiency is the one it is heading for, r + (r - r_then) /
// (exp(h / tau) - 1) over the last h = 6 ms, and a loss is isolated once what is still to come is within 0.05
// (or 3 tau after the alarm): a rotor still spinning down is isolated once, as the stop it becomes, not first
// as a loss. The channel is per rotor, so the opposite pairs that the wrench cannot tell apart
// (sim/wrench_detector.hpp) are no ambiguity here; a rotor the controller holds near idle still turns at
// sqrt(u_min / k_T) (111 rad/s at u_min = 0.1046 N), so its stop shows. A rotor commanded to 0 N shows
// nothing, and loses nothing.
#include <array>
#include <vector>

#include "model/airframe.hpp"
#include "sim/detection_parts.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

/// k_T of the AscTec Firefly's rotors, "motor_constant" 8.54858e-06 N/(rad/s)^2 in the RotorS
/// simulator's firefly.xacro (ETH Zurich ASL); with its max_rot_velocity 838 rad/s it gives 6.0 N,
/// the paper's u_max (Table 4).
inline constexpr double kFireflyThrustCoefficient = 8.54858e-6;

struct EscDetectorSettings {
  double threshold = 5.0;            // on the normalised statistic g
  double persistence = 0.01;         // [s] g above the threshold this long before an isolation
  double rotor_time_constant = 0.0;  // [s] the detector's own model of a rotor lag (0: none)
  double stop_below = 0.3;           // an isolated efficiency below this is a stop
  double filter_gain = 200.0;        // K [1/s] of the speeds' first-order filter
  double speed_scale = 10.0;         // [rad/s] what one unit of g is in speed
  double thrust_coefficient = kFireflyThrustCoefficient;  // the detector's k_T [N/(rad/s)^2]
  /// With a modelled lag: the true lag is taken to lie within rotor_time_constant x (1 +- this),
  /// and a speed between the predictions of the three lags leaves no residual (a manoeuvre's
  /// command steps through a lag 10 ms off gave residuals over the threshold).
  double lag_uncertainty = 0.4;
  int max_stopped = 3;  // stopped rotors in all, at most
};

/// Throws ParameterError naming the field (relative to /detector) when a setting is out of range.
void validate(const EscDetectorSettings& s);

class EscDetector final : public FailureDetector {
 public:
  EscDetector(const model::Airframe& model, const EscDetectorSettings& settings, double dt);

  std::string name() const override { return "esc"; }
  /// Needs in.rotor_speeds (throws std::invalid_argument without them).
  bool observe(const DetectorInput& in) override;
  const std::vector<Isolation>& isolations() const override { return isolations_; }
  const std::vector<Alarm>& alarms() const override { return watch_.alarms(); }
  TraceSchema trace_columns() const override { return columns(); }
  static TraceSchema columns();
  void trace_values(RowCursor& out) const override;
  Report figures() const override;

  /// The last sample's speed residuals (predicted - measured, filtered) [rad/s] and statistic.
  const Thrusts& speed_residual() const { return residual_; }
  double statistic() const { return statistic_; }

 private:
  model::Airframe model_;
  EscDetectorSettings s_;
  double dt_, filter_step_;
  PredictedThrusts prediction_;   // thrusts over the sample that just ended (after the lag)
  PredictedThrusts fast_, slow_;  // through the shortest and the longest lag of lag_uncertainty
  bool banded_;                   // a lag is modelled, with an uncertainty
  AlarmWatch watch_;
  std::array<double, kRotorCount> efficiency_{1, 1, 1, 1, 1, 1};
  bool started_ = false;
  Thrusts filtered_predicted_ = Thrusts::Zero(), filtered_measured_ = Thrusts::Zero();  // speeds
  Thrusts filtered_fast_ = Thrusts::Zero(), filtered_slow_ = Thrusts::Zero();
  double settle_factor_ = 0.0;  // 1 / (exp(h / tau) - 1), h the ratio ring's span
  Thrusts residual_ = Thrusts::Zero();
  double statistic_ = 0.0;
  // The thrust ratios of the last round(kSettleSpan / dt) + 1 samples (a ring, allocated once; 6
  // ms at dt = 1 ms): a loss isolated under a modelled lag must have settled.
  static constexpr double kSettleSpan = 0.005;      // [s]
  static constexpr double kSettleTolerance = 0.05;  // of the efficiency still to come
  std::vector<Thrusts> ratio_history_;
  std::size_t ratio_head_ = 0, ratio_count_ = 0;
  std::vector<Isolation> isolations_;
};

}  // namespace hexmpc::sim
