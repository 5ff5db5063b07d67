#pragma once
// What the rotors really produce from a command: each working rotor saturated to its physical
// range, stopped rotors 0 (Sec. 2.2) or held at u_min (the hardware experiment, Sec. 5.1). The
// failures are events in flight (issue 27): at its time an event stops its rotors, leaves them a
// fraction of their command (a loss of efficiency), or holds them at one thrust (stuck). Before
// the first event every rotor works.
#include <algorithm>
#include <array>
#include <limits>
#include <vector>

#include "model/airframe.hpp"
#include "model/named_enum.hpp"
#include "model/rotors.hpp"

namespace hexmpc::sim {

enum class StoppedThrust { zero, u_min };
/// Their scenario names (/failure/stopped_thrust).
inline constexpr NameTable<StoppedThrust, 2> kStoppedThrustNames{
    {{StoppedThrust::zero, "zero"}, {StoppedThrust::u_min, "u_min"}}};

/// What a failure does to its rotors.
enum class FailureKind {
  stop,        // no thrust (or u_min, as /failure/stopped_thrust says)
  efficiency,  // the rotor gives `efficiency` times its (clipped) command
  stuck        // the rotor gives `thrust` whatever it is commanded
};
/// Their scenario names (/failures/K/kind).
inline constexpr NameTable<FailureKind, 3> kFailureKindNames{
    {{FailureKind::stop, "stop"}, {FailureKind::efficiency, "efficiency"}, {FailureKind::stuck, "stuck"}}};

/// One failure in flight. It acts from the first control sample at or after `time`.
struct FailureEvent {
  double time = 0.0;        // [s]
  std::vector<int> rotors;  // 1-based
  FailureKind kind = FailureKind::stop;
  double efficiency = 0.0;  // efficiency: the fraction of its command a rotor gives, in [0, 1)
  double thrust = 0.0;      // stuck: the thrust it gives [N]
};

/// Whether an event at event_time acts at sample time t: from the first sample at or after it (the
/// tolerance absorbs the rounding of sample times k * dt).
inline bool event_reached(double event_time, double t) { return t >= event_time - 1e-9; }

/// What the events reached so far leave each rotor with, as a controller sees it: the fraction of
/// its command it gives (1 working, the event's for a loss of efficiency, 0 for a stop or a stuck
/// rotor: a stuck rotor's thrust is no input a controller can use). The one reading of the events
/// that the oracle, the summary's judgement of an isolation and stopped_by share.
struct RotorConditions {
  std::array<double, kRotorCount> efficiency{1, 1, 1, 1, 1, 1};
  double last_event_t = -1.0;  // [s] the time of the last event reached; < 0: none yet
  std::size_t events_reached = 0;
  /// The rotors of efficiency 0.
  model::RotorFailure stopped() const;
  /// Take in the events (in time order) reached by sample time t that are not yet; call with
  /// increasing t. Allocates nothing.
  void advance(const std::vector<FailureEvent>& events, double t);
};
/// The conditions every event at or before sample time t leaves.
RotorConditions rotor_conditions_at(const std::vector<FailureEvent>& events, double t);

/// The rotors a list of events stops, at whatever time: what a controller told of the failure is
/// designed for.
model::RotorFailure stopped_by(const std::vector<FailureEvent>& events);

struct SaturationStats {
  long saturated_samples = 0;   // samples in which at least one working rotor was clipped
  double max_violation = 0.0;   // largest distance of a commanded thrust outside [u_min, u_max] [N]
  int max_violation_rotor = 0;  // 1-based, 0 when none
  double max_violation_t = 0.0;
  double max_violation_after_settle = 0.0;  // the same, counting only samples at t >= settle_time
};

class Actuators {
 public:
  /// Failures as events, in time order.
  Actuators(std::vector<FailureEvent> events, double u_min, double u_max, StoppedThrust stopped,
            double settle_time = 0.0);
  /// One event: the rotors of `failure` stop at failure_time (Sec. 2.2 and 5).
  Actuators(const model::RotorFailure& failure, double u_min, double u_max, StoppedThrust stopped,
            double settle_time = 0.0, double failure_time = 0.0);

  /// Whether the first failure has happened by sample time t (it acts from the first sample at or
  /// after its time; the tolerance absorbs the rounding of sample times k * dt).
  bool failed(double t) const { return !events_.empty() && event_reached(events_.front().time, t); }

  /// Applied thrusts for a command; updates the saturation statistics. Call with increasing t.
  Thrusts apply(double t, const Thrusts& commanded);

  const SaturationStats& saturation() const { return stats_; }
  /// Every rotor an event stops, at whatever time.
  const model::RotorFailure& failure() const { return stopped_set_; }
  const std::vector<FailureEvent>& events() const { return events_; }

 private:
  void advance_events(double t);

  std::vector<FailureEvent> events_;
  std::size_t next_event_ = 0;
  model::RotorFailure stopped_set_;
  double u_min_, u_max_;
  StoppedThrust stopped_;
  double settle_time_;
  // Each rotor's present condition: working, or as its event left it.
  std::array<FailureKind, kRotorCount> kind_{};
  std::array<bool, kRotorCount> failed_{};
  std::array<double, kRotorCount> efficiency_{}, stuck_thrust_{};
  SaturationStats stats_;
};

}  // namespace hexmpc::sim
