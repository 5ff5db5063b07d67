#include "sim/open_loop.hpp"

#include <algorithm>
#include <stdexcept>

namespace hexmpc::sim {

ScheduledThrusts::ScheduledThrusts(ThrustSchedule schedule) : s_(std::move(schedule)) {
  if (s_.t.empty() || s_.t.size() != s_.u.size()) throw std::invalid_argument("thrust schedule is empty");
}

ControlOutput ScheduledThrusts::control(double t, const State&) {
  // Samples arrive in increasing time; a tolerance of 1e-9 s absorbs the rounding of k * dt.
  const auto it = std::upper_bound(s_.t.begin(), s_.t.end(), t + 1e-9);
  const std::size_t row = it == s_.t.begin() ? 0 : static_cast<std::size_t>(it - s_.t.begin()) - 1;
  next_ = row;
  return {s_.u[row], ControllerStatus::ok, {}};
}

}  // namespace hexmpc::sim
