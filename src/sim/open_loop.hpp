#pragma once
// Open-loop controllers: constant thrusts, or a schedule (t, u1..u6) held between its rows.
#include <string>
#include <vector>

#include "sim/controller.hpp"

namespace hexmpc::sim {

class ConstantThrusts final : public Controller {
 public:
  explicit ConstantThrusts(const Thrusts& u) : u_(u) {}
  std::string name() const override { return "open_loop"; }
  ControlOutput control(double, const State&) override { return {u_, ControllerStatus::ok, {}}; }

 private:
  Thrusts u_;
};

/// A thrust schedule: rows (t_j, u_j) with strictly increasing t_j, t_0 <= start time. The command
/// at t is u_j of the last row with t_j <= t (zero-order hold), as a recorded input would be replayed.
struct ThrustSchedule {
  std::vector<double> t;
  std::vector<Thrusts> u;
};

class ScheduledThrusts final : public Controller {
 public:
  explicit ScheduledThrusts(ThrustSchedule schedule);
  std::string name() const override { return "open_loop_schedule"; }
  ControlOutput control(double t, const State&) override;

 private:
  ThrustSchedule s_;
  std::size_t next_ = 0;
};

}  // namespace hexmpc::sim
