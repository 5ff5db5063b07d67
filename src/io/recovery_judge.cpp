#include "io/recovery_judge.hpp"

#include <algorithm>

#include "io/controller_methods.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

json check(double value, double limit) {
  json c = json::object();
  c["value"] = value;
  c["limit"] = limit;
  c["pass"] = value <= limit;
  return c;
}

}  // namespace

bool has_in_flight_failure(const Scenario& s) { return s.failure.time > 0.0 || s.controller_switch.enabled; }

std::vector<sim::WindowMetrics::Spec> failure_windows(const Scenario& s) {
  const auto& f = s.failure_response;
  const double end = s.simulation.duration, tf = s.failure.time;
  const Vec3 ref(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  sim::WindowMetrics::Spec lost{
      "after_failure", tf, std::min(tf + f.loss_window, end), ref, f.loss_altitude_drop, f.loss_tilt_deg};
  const double h = s.controller_switch.enabled ? s.controller_switch.time : tf;
  sim::WindowMetrics::Spec hold{"hold", h, std::min(h + f.hold_window, end), ref};
  return {lost, hold};
}

JudgePlan judge_plan(const Scenario& s) {
  JudgePlan plan;
  plan.recovery = s.recovery;
  plan.failure_response = s.failure_response;
  plan.in_flight = has_in_flight_failure(s);
  plan.dt = s.controller.dt;
  plan.judged = controller_method(s.controller.type).judged;
  return plan;
}

json judge_recovery(const JudgePlan& plan, const sim::RunRecord& r, bool& recovered) {
  const auto& m = r.metrics;
  const auto& c = plan.recovery;
  json checks = {{"horizontal_error", check(m.window_max_horizontal_error, c.max_horizontal_error)},
                 {"vertical_error", check(m.window_max_vertical_error, c.max_vertical_error)},
                 {"tilt_deg", check(m.window_max_tilt_deg, c.max_tilt_deg)},
                 {"mean_drift", check(m.window_mean_drift, c.max_mean_drift)},
                 {"thrust_bound_violation_after_settle",
                  check(r.saturation.max_violation_after_settle, c.thrust_bound_tolerance)}};
  if (plan.in_flight && r.windows.size() == 2) {
    // After an in-flight failure: hold the position from the switch (or the failure) on.
    const sim::WindowMetrics& hold = r.windows[1];
    const auto& response = plan.failure_response;
    checks["hold_vertical_error"] = check(hold.max_vertical_error, response.hold_max_vertical_error);
    checks["hold_horizontal_error"] = check(hold.max_horizontal_error, response.hold_max_horizontal_error);
    if (!hold.complete(plan.dt)) {
      checks["hold_vertical_error"]["pass"] = false;
      checks["hold_horizontal_error"]["pass"] = false;
    }
  }
  recovered = r.outcome.status == sim::RunStatus::completed && m.window_reached();
  for (const auto& [name, v] : checks.items()) recovered = recovered && v["pass"].get<bool>();
  return {{"window_s", c.window}, {"t_settle", c.t_settle}, {"checks", checks}, {"recovered", recovered}};
}

RunVerdict verdict(const JudgePlan& plan, const sim::RunRecord& r, bool recovered) {
  switch (r.outcome.status) {
    case sim::RunStatus::completed:
      break;
    case sim::RunStatus::diverged:
      return RunVerdict::diverged;
    case sim::RunStatus::singular:
      return RunVerdict::singular;
    case sim::RunStatus::integrator_failed:
      return RunVerdict::integrator_failed;
    case sim::RunStatus::interrupted:
      return RunVerdict::interrupted;
  }
  if (!plan.judged) return RunVerdict::completed;
  return recovered ? RunVerdict::recovered : RunVerdict::not_recovered;
}

}  // namespace hexmpc::io
