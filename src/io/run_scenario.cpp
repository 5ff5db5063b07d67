#include "io/run_scenario.hpp"

#include <chrono>

#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/system_info.hpp"
#include "io/trace_csv.hpp"
#include "sim/open_loop.hpp"

namespace hexmpc::io {

using nlohmann::json;

std::unique_ptr<sim::Controller> make_controller(const Scenario& s) {
  const auto& c = s.controller;
  if (c.type == "open_loop") {
    if (c.open_loop.schedule_file) return std::make_unique<sim::ScheduledThrusts>(c.open_loop.schedule);
    return std::make_unique<sim::ConstantThrusts>(*c.open_loop.thrusts);
  }
  throw InputError(s.source, "/controller/type", "unknown controller type \"" + c.type + "\"");
}

namespace {

json check(double value, double limit) {
  json c = json::object();
  c["value"] = value;
  c["limit"] = limit;
  c["pass"] = value <= limit;
  return c;
}

json vec(const double* p, int n) {
  json out = json::array();
  for (int i = 0; i < n; ++i) out.push_back(p[i]);
  return out;
}

}  // namespace

json judge_recovery(const Scenario& s, const sim::RunRecord& r, bool& recovered) {
  const auto& m = r.metrics;
  const auto& c = s.recovery;
  json checks = {{"horizontal_error", check(m.window_max_horizontal_error, c.max_horizontal_error)},
                 {"vertical_error", check(m.window_max_vertical_error, c.max_vertical_error)},
                 {"tilt_deg", check(m.window_max_tilt_deg, c.max_tilt_deg)},
                 {"mean_drift", check(m.window_mean_drift, c.max_mean_drift)},
                 {"thrust_bound_violation_after_settle",
                  check(r.saturation.max_violation_after_settle, c.thrust_bound_tolerance)}};
  recovered = r.outcome.status == sim::RunStatus::completed && m.window_reached();
  for (const auto& [name, v] : checks.items()) recovered = recovered && v["pass"].get<bool>();
  return {{"window_s", c.window}, {"t_settle", c.t_settle}, {"checks", checks}, {"recovered", recovered}};
}

RunReport run_scenario(const Scenario& s, const RunOptions& opt) {
  RunReport rep;
  const bool write = opt.out_dir.has_value();
  if (write) ensure_directory(*opt.out_dir);
  const bool write_trace = write && opt.write_trace && s.output.trace;
  std::unique_ptr<CsvTrace> trace;
  if (write_trace) {
    rep.trace_file = *opt.out_dir / "trace.csv";
    trace = std::make_unique<CsvTrace>(rep.trace_file, s.output.trace_every);
  }

  const model::Airframe airframe(s.airframe);
  auto controller = make_controller(s);
  sim::Actuators actuators(s.failure.rotors, s.airframe.u_min, s.airframe.u_max, s.failure.stopped_thrust,
                           s.recovery.t_settle);
  sim::FlightMetrics::Reference ref;
  ref.position = Vec3(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  ref.window = s.recovery.window;

  const auto t0 = std::chrono::steady_clock::now();
  rep.record = sim::run_closed_loop(airframe, actuators, *controller, s.initial_state.x, s.simulation, ref,
                                    trace.get(), opt.interrupt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::RunRecord& r = rep.record;

  bool recovered = false;
  const json recovery = judge_recovery(s, r, recovered);
  if (r.outcome.status != sim::RunStatus::completed) rep.status = sim::to_string(r.outcome.status);
  else if (s.controller.type == "open_loop") rep.status = "completed";
  else rep.status = recovered ? "recovered" : "not_recovered";

  const auto& x = r.final_state;
  const Vec3 eta = model::quaternion_to_euler(x.segment<4>(9));
  const auto& m = r.metrics;
  json j;
  j["status"] = rep.status;
  j["message"] = r.outcome.message;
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
  j["recovery"] = recovery;
  j["saturation"] = {{"saturated_samples", r.saturation.saturated_samples},
                     {"max_violation", r.saturation.max_violation},
                     {"max_violation_rotor", r.saturation.max_violation_rotor},
                     {"max_violation_t", r.saturation.max_violation_t},
                     {"max_violation_after_settle", r.saturation.max_violation_after_settle}};
  j["integrator"] = {{"steps", r.plant_steps}, {"reinitialisations", r.plant_reinits}};
  j["controller"] = {{"name", controller->name()}};
  j["timing"] = {{"wall_s", wall}};
  if (write_trace) {
    trace->commit();
    j["trace"] = {{"file", rep.trace_file.filename().string()}, {"rows", trace->rows_written()},
                  {"every", s.output.trace_every}, {"columns", sim::trace_columns(*controller)},
                  {"row_semantics", "row k: state at t_k; applied thrusts u1..u6 act over [t_k, t_k+1)"}};
  }
  j["scenario"] = s.resolved;
  j["scenario_file"] = s.source;
  j["software"] = software_and_machine();
  rep.summary = j;
  if (write) {
    rep.summary_file = *opt.out_dir / "summary.json";
    AtomicFile f(rep.summary_file);
    f.stream() << j.dump(2) << '\n';
    f.commit();
  }
  return rep;
}

}  // namespace hexmpc::io
