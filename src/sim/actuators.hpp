#pragma once
// What the rotors really produce from a command: each working rotor saturated to its physical
// range, stopped rotors 0 (Sec. 2.2) or held at u_min (the hardware experiment, Sec. 5.1). The
// failure may happen in flight: before `failure_time` every rotor works.
#include <algorithm>

#include "model/airframe.hpp"
#include "model/named_enum.hpp"
#include "model/rotors.hpp"

namespace hexmpc::sim {

enum class StoppedThrust { zero, u_min };
/// Their scenario names (/failure/stopped_thrust).
inline constexpr NameTable<StoppedThrust, 2> kStoppedThrustNames{
    {{StoppedThrust::zero, "zero"}, {StoppedThrust::u_min, "u_min"}}};

struct SaturationStats {
  long saturated_samples = 0;  // samples in which at least one working rotor was clipped
  double max_violation = 0.0;  // largest distance of a commanded thrust outside [u_min, u_max] [N]
  int max_violation_rotor = 0; // 1-based, 0 when none
  double max_violation_t = 0.0;
  double max_violation_after_settle = 0.0;  // the same, counting only samples at t >= settle_time
};

class Actuators {
 public:
  Actuators(const model::RotorFailure& failure, double u_min, double u_max, StoppedThrust stopped,
            double settle_time = 0.0, double failure_time = 0.0)
      : failure_(failure), u_min_(u_min), u_max_(u_max), stopped_(stopped), settle_time_(settle_time),
        failure_time_(failure_time) {}

  /// Whether the failure has happened by sample time t (it acts from the first sample at or
  /// after failure_time; the tolerance absorbs the rounding of sample times k * dt).
  bool failed(double t) const { return t >= failure_time_ - 1e-9; }

  /// Applied thrusts for a command; updates the saturation statistics.
  Thrusts apply(double t, const Thrusts& commanded) {
    Thrusts applied;
    bool clipped = false;
    const bool failed_now = failed(t);
    for (int r = 1; r <= kRotorCount; ++r) {
      const int i = r - 1;
      if (failed_now && failure_.is_stopped(r)) {
        applied[i] = stopped_ == StoppedThrust::zero ? 0.0 : u_min_;
        continue;
      }
      const double c = commanded[i];
      applied[i] = std::clamp(c, u_min_, u_max_);
      const double violation = std::max(u_min_ - c, c - u_max_);
      if (violation > 0.0) {
        clipped = true;
        if (violation > stats_.max_violation) {
          stats_.max_violation = violation;
          stats_.max_violation_rotor = r;
          stats_.max_violation_t = t;
        }
        if (t >= settle_time_) stats_.max_violation_after_settle = std::max(stats_.max_violation_after_settle, violation);
      }
    }
    if (clipped) ++stats_.saturated_samples;
    return applied;
  }

  const SaturationStats& saturation() const { return stats_; }
  const model::RotorFailure& failure() const { return failure_; }

 private:
  model::RotorFailure failure_;
  double u_min_, u_max_;
  StoppedThrust stopped_;
  double settle_time_;
  double failure_time_;
  SaturationStats stats_;
};

}  // namespace hexmpc::sim
