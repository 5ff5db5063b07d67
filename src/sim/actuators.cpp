#include "sim/actuators.hpp"

namespace hexmpc::sim {

model::RotorFailure RotorConditions::stopped() const {
  std::vector<int> rotors;
  for (int r = 1; r <= kRotorCount; ++r)
    if (efficiency[static_cast<std::size_t>(r - 1)] == 0.0) rotors.push_back(r);
  return model::RotorFailure::stopped(rotors);
}

void RotorConditions::advance(const std::vector<FailureEvent>& events, double t) {
  for (; events_reached < events.size() && event_reached(events[events_reached].time, t); ++events_reached) {
    const FailureEvent& e = events[events_reached];
    last_event_t = e.time;
    for (int r : e.rotors)
      efficiency[static_cast<std::size_t>(r - 1)] = e.kind == FailureKind::efficiency ? e.efficiency : 0.0;
  }
}

RotorConditions rotor_conditions_at(const std::vector<FailureEvent>& events, double t) {
  RotorConditions c;
  c.advance(events, t);
  return c;
}

model::RotorFailure stopped_by(const std::vector<FailureEvent>& events) {
  return rotor_conditions_at(events, std::numeric_limits<double>::infinity()).stopped();
}

Actuators::Actuators(std::vector<FailureEvent> events, double u_min, double u_max, StoppedThrust stopped,
                     double settle_time)
    : events_(std::move(events)),
      stopped_set_(stopped_by(events_)),
      u_min_(u_min),
      u_max_(u_max),
      stopped_(stopped),
      settle_time_(settle_time) {}

namespace {
std::vector<FailureEvent> one_stop(const model::RotorFailure& failure, double time) {
  if (failure.working_count() == kRotorCount) return {};
  return {FailureEvent{time, failure.stopped_rotors(), FailureKind::stop, 0.0, 0.0}};
}
}  // namespace

Actuators::Actuators(const model::RotorFailure& failure, double u_min, double u_max, StoppedThrust stopped,
                     double settle_time, double failure_time)
    : Actuators(one_stop(failure, failure_time), u_min, u_max, stopped, settle_time) {}

void Actuators::advance_events(double t) {
  for (; next_event_ < events_.size() && event_reached(events_[next_event_].time, t); ++next_event_) {
    const FailureEvent& e = events_[next_event_];
    for (int r : e.rotors) {
      const auto i = static_cast<std::size_t>(r - 1);
      failed_[i] = true;
      kind_[i] = e.kind;
      efficiency_[i] = e.efficiency;
      stuck_thrust_[i] = e.thrust;
    }
  }
}

Thrusts Actuators::apply(double t, const Thrusts& commanded) {
  advance_events(t);
  Thrusts applied;
  bool clipped = false;
  for (int i = 0; i < kRotorCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (failed_[k] && kind_[k] == FailureKind::stop) {
      applied[i] = stopped_ == StoppedThrust::zero ? 0.0 : u_min_;
      continue;
    }
    if (failed_[k] && kind_[k] == FailureKind::stuck) {
      applied[i] = stuck_thrust_[k];
      continue;
    }
    const double c = commanded[i];
    applied[i] = std::clamp(c, u_min_, u_max_);
    if (failed_[k]) applied[i] *= efficiency_[k];  // FailureKind::efficiency
    const double violation = std::max(u_min_ - c, c - u_max_);
    if (violation > 0.0) {
      clipped = true;
      if (violation > stats_.max_violation) {
        stats_.max_violation = violation;
        stats_.max_violation_rotor = i + 1;
        stats_.max_violation_t = t;
      }
      if (t >= settle_time_)
        stats_.max_violation_after_settle = std::max(stats_.max_violation_after_settle, violation);
    }
  }
  if (clipped) ++stats_.saturated_samples;
  return applied;
}

}  // namespace hexmpc::sim
