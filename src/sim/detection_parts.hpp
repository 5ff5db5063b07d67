#pragma once
// What the model-based failure detectors share (sim/wrench_detector.hpp, sim/esc_detector.hpp):
// the thrusts a command predicts in the controller's model, and an alarm held for a persistence.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "model/errors.hpp"
#include "model/types.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

/// The settings both detectors take, checked alike; throws ParameterError naming the field
/// (relative to /detector).
inline void validate_decision(double threshold, double persistence, double rotor_time_constant,
                              double stop_below) {
  if (!(std::isfinite(threshold) && threshold > 0.0))
    throw ParameterError("/threshold", "expected a threshold > 0");
  if (!(std::isfinite(persistence) && persistence >= 0.0))
    throw ParameterError("/persistence", "expected a time >= 0 [s]");
  if (!(std::isfinite(rotor_time_constant) && rotor_time_constant >= 0.0))
    throw ParameterError("/rotor_time_constant", "expected a time constant >= 0 [s]");
  if (!(stop_below >= 0.0 && stop_below < 1.0))
    throw ParameterError("/stop_below", "expected an efficiency in [0, 1)");
}

/// The thrusts the controller's model predicts over the sample that just ended: each command
/// clipped to [u_min, u_max] times the efficiency isolated so far, through the detector's own
/// first-order rotor lag (none when its time constant is 0), which starts spun up to the first
/// command, as the plant's rotors do (sim/plant.hpp).
class PredictedThrusts {
 public:
  PredictedThrusts(double u_min, double u_max, double time_constant, double dt)
      : u_min_(u_min),
        u_max_(u_max),
        lagged_(time_constant > 0.0),
        decay_(time_constant > 0.0 ? std::exp(-dt / time_constant) : 0.0) {}

  const Thrusts& advance(const Thrusts& command, const std::array<double, kRotorCount>& efficiency) {
    Thrusts set;
    for (int i = 0; i < kRotorCount; ++i)
      set[i] = std::clamp(command[i], u_min_, u_max_) * efficiency[static_cast<std::size_t>(i)];
    thrusts_ = lagged_ && started_ ? Thrusts(decay_ * thrusts_ + (1.0 - decay_) * set) : set;
    started_ = true;
    return thrusts_;
  }
  /// An isolation takes rotor i's efficiency from `from` to `to`: its lag state follows (the
  /// rotor has been losing thrust since it failed).
  void rescale(int i, double from, double to) { thrusts_[i] = from > 0.0 ? thrusts_[i] * to / from : 0.0; }
  const Thrusts& thrusts() const { return thrusts_; }
  bool started() const { return started_; }

 private:
  double u_min_, u_max_;
  bool lagged_;
  double decay_;
  bool started_ = false;
  Thrusts thrusts_ = Thrusts::Zero();
};

/// An alarm: the statistic over the threshold, held for the persistence before a decision. Every
/// alarm is kept (cleared: it fell back before a decision ended it), and the largest statistic.
class AlarmWatch {
 public:
  AlarmWatch(double threshold, double persistence) : threshold_(threshold), persistence_(persistence) {
    alarms_.reserve(256);  // an alarm is pushed without allocating until then
  }

  /// The statistic of sample t; true when it has been over the threshold for the persistence.
  bool persists(double t, double statistic) {
    if (statistic > max_) {
      max_ = statistic;
      max_t_ = t;
    }
    if (statistic <= threshold_) {
      if (alarmed_) alarms_.back().cleared = true;
      alarmed_ = false;
      return false;
    }
    if (!alarmed_) {
      alarmed_ = true;
      since_ = t;
      alarms_.push_back({t, statistic, false});
    }
    return t - since_ >= persistence_ - 1e-9;
  }
  /// A decision ended the alarm (an isolation): the next sample over the threshold starts anew.
  void end() { alarmed_ = false; }

  bool alarmed() const { return alarmed_; }
  double since() const { return since_; }  // [s] when the present alarm began
  const std::vector<Alarm>& alarms() const { return alarms_; }
  double max_statistic() const { return max_; }
  double max_statistic_t() const { return max_t_; }

 private:
  double threshold_, persistence_;
  bool alarmed_ = false;
  double since_ = 0.0;
  double max_ = 0.0, max_t_ = 0.0;
  std::vector<Alarm> alarms_;
};

}  // namespace hexmpc::sim
