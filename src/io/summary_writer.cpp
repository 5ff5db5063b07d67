#include "io/summary_writer.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "io/system_info.hpp"
#include "model/attitude.hpp"
#include "sim/actuators.hpp"
#include "sim/controller.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

json vec(const double* p, int n) {
  json out = json::array();
  for (int i = 0; i < n; ++i) out.push_back(p[i]);
  return out;
}

// A method's report (sim::Report) as the JSON object its names describe: "a/b" is member b of a.
json figures_json(const sim::Report& figures) {
  json out = json::object();
  for (const auto& f : figures) {
    json& slot = out[json::json_pointer("/" + f.name)];
    std::visit([&](const auto& v) { slot = v; }, f.value);
  }
  return out;
}

// One kind of the phases' figures (ControllerPhase::figures or ::timing) as the summary lays
// them out: a single phase's at the top level; across a switch, every phase under "phases" (with
// its name, from and to) and the one flying at the end at the top level.
json phases_json(const std::vector<sim::ControllerPhase>& phases,
                 sim::Report sim::ControllerPhase::*figures) {
  if (phases.size() == 1) return figures_json(phases[0].*figures);
  json all = json::array();
  std::size_t flying = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto& p = phases[i];
    json phase = figures_json(p.*figures);
    phase["name"] = p.name;
    phase["from"] = p.from ? json(*p.from) : json(nullptr);  // null: the run ended before this phase
    if (p.to) phase["to"] = *p.to;
    if (p.from) flying = i;
    all.push_back(phase);
  }
  json j = all[flying];
  j["phases"] = all;
  return j;
}

// The controller object: its name, the yaw-rate reference and its phases' figures.
json controller_json(const RunFacts& f, const ResolvedYawRate& yaw) {
  json j = {{"name", f.controller.name()}};
  if (yaw.enabled) {
    j["yaw_rate_reference"] = {{"w3bar", yaw.w3bar},
                               {"t_mid", yaw.t_mid},
                               {"source", yaw.equilibrium.is_null() ? "scenario" : "equilibrium"}};
    if (!yaw.equilibrium.is_null()) j["yaw_rate_reference"]["equilibrium"] = yaw.equilibrium;
  }
  j.update(phases_json(f.phases, &sim::ControllerPhase::figures));
  return j;
}

// The detector's report: its figures, every alarm, every isolation judged against the events.
json detection_json(const sim::FailureDetector& d, const FailureSection& failure,
                    double efficiency_tolerance) {
  json j = {{"detector", d.name()}};
  j.update(figures_json(d.figures()));
  json alarms = json::array();
  for (const auto& a : d.alarms())
    alarms.push_back({{"t", a.t}, {"statistic", a.statistic}, {"cleared", a.cleared}});
  j["alarms"] = alarms;
  json isolations = json::array();
  bool all_correct = true;
  for (const auto& iso : d.isolations()) {
    // The truth it is judged against: the events by its time (sim/actuators.hpp).
    const sim::RotorConditions truth = sim::rotor_conditions_at(failure.events, iso.t);
    bool efficiencies_agree = true;
    for (std::size_t i = 0; i < kRotorCount; ++i) {
      if (std::abs(iso.efficiency[i] - truth.efficiency[i]) > efficiency_tolerance)
        efficiencies_agree = false;
    }
    const bool correct = truth.last_event_t >= 0.0 &&
                         iso.stopped.stopped_rotors() == truth.stopped().stopped_rotors() &&
                         efficiencies_agree;
    all_correct = all_correct && correct;
    isolations.push_back(
        {{"t", iso.t},
         {"delay", truth.last_event_t >= 0.0 ? json(iso.t - truth.last_event_t) : json(nullptr)},
         {"false_alarm", truth.last_event_t < 0.0},
         {"stopped_rotors", iso.stopped.stopped_rotors()},
         {"efficiency", std::vector<double>(iso.efficiency.begin(), iso.efficiency.end())},
         {"true_stopped_rotors", truth.stopped().stopped_rotors()},
         {"true_efficiency", std::vector<double>(truth.efficiency.begin(), truth.efficiency.end())},
         {"correct", correct},
         {"statistic", iso.statistic},
         {"residual_left", iso.residual_left},
         {"runner_up_stopped_rotors", iso.runner_up.working_count() == kRotorCount
                                          ? json(nullptr)
                                          : json(iso.runner_up.stopped_rotors())},
         {"runner_up_left", std::isnan(iso.runner_up_left) ? json(nullptr) : json(iso.runner_up_left)},
         {"ambiguous_for", iso.ambiguous_for},
         {"revises", iso.revises}});
  }
  j["isolations"] = isolations;
  j["efficiency_tolerance"] = efficiency_tolerance;
  const bool any = !d.isolations().empty();
  const double first_event = failure.events.empty() ? -1.0 : failure.events.front().time;
  j["detected"] = any;
  j["first_isolation_t"] = any ? json(d.isolations().front().t) : json(nullptr);
  j["first_delay"] = any && first_event >= 0.0 && d.isolations().front().t >= first_event - 1e-9
                         ? json(d.isolations().front().t - first_event)
                         : json(nullptr);
  j["false_alarms"] = static_cast<long>(
      std::count_if(d.isolations().begin(), d.isolations().end(), [&](const sim::Isolation& i) {
        return sim::rotor_conditions_at(failure.events, i.t).last_event_t < 0.0;
      }));
  j["all_correct"] = any && all_correct;
  // The last one alone: a failure the controller could not show (a rotor it held at idle) may be
  // named late, by the isolation of the next one.
  j["last_correct"] = any && isolations.back().at("correct").get<bool>();
  j["isolation_count"] = static_cast<long>(d.isolations().size());
  // How close the data came to another set (runner-up misfit minus the chosen one's; null when no
  // isolation had a runner-up) and the longest an isolation waited on that.
  double gap = INFINITY, waited = 0.0;
  for (const auto& iso : d.isolations()) {
    if (!std::isnan(iso.runner_up_left)) gap = std::min(gap, iso.runner_up_left - iso.residual_left);
    waited = std::max(waited, iso.ambiguous_for);
  }
  j["min_runner_up_gap"] = std::isfinite(gap) ? json(gap) : json(nullptr);
  j["max_ambiguous_for"] = waited;
  j["alarm_count"] = static_cast<long>(d.alarms().size());
  j["stopped_rotors"] = any ? d.isolations().back().stopped.stopped_rotors() : std::vector<int>{};
  return j;
}

json events_json(const RunFacts& f) {
  const OutputPlan& s = f.plan.output;
  const double dt = f.plan.judge.dt;
  const sim::RunRecord& r = f.record;
  const auto nullable = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  const auto window_json = [&](const sim::WindowMetrics& w) {
    return json{{"t_from", w.spec.t_from},
                {"t_to", w.spec.t_to},
                {"complete", w.complete(dt)},
                {"start_altitude", w.start_altitude},
                {"max_altitude_drop", w.started ? json(w.max_altitude_drop) : json(nullptr)},
                {"max_altitude_drop_t", w.max_altitude_drop_t},
                {"max_tilt_deg", w.max_tilt_deg},
                {"max_tilt_t", w.max_tilt_t},
                {"max_vertical_error", w.max_vertical_error},
                {"max_horizontal_error", w.max_horizontal_error}};
  };
  const sim::WindowMetrics& lost = r.windows.at(0);
  const sim::WindowMetrics& hold = r.windows.at(1);
  json ev;
  ev["failure"] = {{"time", s.failure.time},
                   {"rotors", s.failure.rotors.stopped_rotors()},
                   {"stopped_thrust", name_of(sim::kStoppedThrustNames, s.failure.stopped_thrust)}};
  if (s.failure.from_events) ev["failure"]["events"] = s.scenario.at("failures");
  json a = window_json(lost);
  const bool by_drop = !std::isnan(lost.altitude_drop_exceeded_t),
             by_tilt = !std::isnan(lost.tilt_exceeded_t);
  a["altitude_drop_limit"] = lost.spec.altitude_drop_limit;
  a["tilt_limit_deg"] = lost.spec.tilt_limit_deg;
  a["altitude_drop_exceeded_t"] = nullable(lost.altitude_drop_exceeded_t);
  a["tilt_exceeded_t"] = nullable(lost.tilt_exceeded_t);
  a["lost_control"] = by_drop || by_tilt;
  a["lost_control_by"] = by_drop && by_tilt ? json(lost.altitude_drop_exceeded_t <= lost.tilt_exceeded_t
                                                       ? "altitude_drop, then tilt"
                                                       : "tilt, then altitude_drop")
                         : by_drop          ? json("altitude_drop")
                         : by_tilt          ? json("tilt")
                                            : json(nullptr);
  ev["after_failure"] = a;
  if (const auto sw = f.controller.switch_event()) {
    json w = {
        {"time", s.controller_switch.time}, {"delay", s.controller_switch.delay}, {"switched", sw->switched}};
    if (sw->switched) {
      w["switched_at"] = sw->switched_at;
      w["command_before"] = vec(sw->command_before.data(), 6);
      w["command_after"] = vec(sw->command_after.data(), 6);
      double jump = 0.0;
      for (int i = 1; i <= kRotorCount; ++i) {
        if (s.failure.rotors.is_working(i))
          jump = std::max(jump, std::abs(sw->command_after[i - 1] - sw->command_before[i - 1]));
      }
      w["max_working_rotor_jump"] = jump;
    }
    ev["controller_switch"] = w;
  }
  json h = window_json(hold);
  h["held"] = f.recovery["checks"]["hold_vertical_error"]["pass"].get<bool>() &&
              f.recovery["checks"]["hold_horizontal_error"]["pass"].get<bool>() && hold.complete(dt);
  ev["hold"] = h;
  return ev;
}

}  // namespace

double quantile_of_sorted(const std::vector<double>& sorted, double p) {
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

json timing_statistics(std::vector<double> us) {
  if (us.empty()) return {{"count", 0}};
  std::sort(us.begin(), us.end());
  auto q = [&](double p) { return quantile_of_sorted(us, p); };
  double sum = 0.0;
  for (double v : us) sum += v;
  return {{"count", us.size()},
          {"mean", sum / static_cast<double>(us.size())},
          {"median", q(0.5)},
          {"p99", q(0.99)},
          {"p999", q(0.999)},
          {"max", us.back()},
          {"clock", "steady_clock, update() only"}};
}

std::vector<double> update_times(const std::vector<sim::ControllerPhase>& phases) {
  std::vector<double> us;
  for (const auto& p : phases) {
    if (p.update_us) us.insert(us.end(), p.update_us->begin(), p.update_us->end());
  }
  return us;
}

std::vector<std::int32_t> update_work(const std::vector<sim::ControllerPhase>& phases) {
  std::vector<std::int32_t> work;
  for (const auto& p : phases) {
    if (!p.update_us) continue;
    if (!p.update_work || p.update_work->size() != p.update_us->size()) return {};
    work.insert(work.end(), p.update_work->begin(), p.update_work->end());
  }
  return work;
}

json run_summary(const RunFacts& f) {
  const RunPlan& plan = f.plan;
  const sim::RunRecord& r = f.record;
  const auto& x = r.final_state;
  const Vec3 eta = model::quaternion_to_euler(x.segment<4>(9));
  const auto& m = r.metrics;
  json j;
  j["status"] = to_string(f.verdict);
  j["message"] = r.outcome.message;
  if (!plan.warnings.empty()) j["warnings"] = plan.warnings;
  j["ended_at"] = {{"t", r.outcome.t}, {"step", r.outcome.step}, {"samples_completed", r.samples}};
  j["final"] = {{"t", r.outcome.t},
                {"position", vec(x.data(), 3)},
                {"position_error", m.final_position_error},
                {"velocity", vec(x.data() + 3, 3)},
                {"angular_velocity", vec(x.data() + 6, 3)},
                {"quaternion", vec(x.data() + 9, 4)},
                {"quaternion_norm", x.segment<4>(9).norm()},
                {"euler_angles", vec(eta.data(), 3)},
                {"tilt_deg", m.final_tilt_deg}};
  j["metrics"] = {{"min_altitude", m.min_altitude},
                  {"min_altitude_t", m.min_altitude_t},
                  {"max_tilt_deg", m.max_tilt_deg},
                  {"final_window",
                   {{"max_horizontal_error", m.window_max_horizontal_error},
                    {"max_vertical_error", m.window_max_vertical_error},
                    {"max_tilt_deg", m.window_max_tilt_deg},
                    {"mean_drift", m.window_mean_drift}}}};
  j["recovery"] = f.recovery;
  j["saturation"] = {{"saturated_samples", r.saturation.saturated_samples},
                     {"max_violation", r.saturation.max_violation},
                     {"max_violation_rotor", r.saturation.max_violation_rotor},
                     {"max_violation_t", r.saturation.max_violation_t},
                     {"max_violation_after_settle", r.saturation.max_violation_after_settle}};
  j["integrator"] = {{"steps", r.plant_steps}, {"reinitialisations", r.plant_reinits}};
  // | |q| - 1 | of the plant at the sample boundaries: accumulated drift, or one sample's with projection.
  j["plant"] = {{"given", plan.output.plant_given},
                {"quaternion_projection", plan.vehicle.plant.quaternion_projection},
                {"max_quaternion_norm_error", r.max_quaternion_norm_error},
                {"final_quaternion_norm", r.final_state.segment<4>(9).norm()}};
  j["timing"] = {{"wall_s", f.wall_s}};
  j["controller"] = controller_json(f, plan.yaw);
  if (!f.update_us.empty()) j["timing"]["update_us"] = timing_statistics(f.update_us);
  if (json t = phases_json(f.phases, &sim::ControllerPhase::timing); !t.empty())
    j["timing"]["controller"] = t;
  if (plan.judge.in_flight) j["events"] = events_json(f);
  if (const sim::FailureDetector* d = f.controller.detector())
    j["detection"] = detection_json(*d, plan.output.failure, 0.1);
  j["scenario"] = plan.output.scenario;
  j["scenario_file"] = plan.output.scenario_file;
  j["software"] = software_and_machine();
  return j;
}

}  // namespace hexmpc::io
