#include "io/run_scenario.hpp"

#include <chrono>

#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/system_info.hpp"
#include "io/trace_csv.hpp"
#include "equilibrium/dynamic_equilibrium.hpp"
#include "model/errors.hpp"
#include "sim/cgmres_controller.hpp"
#include "sim/open_loop.hpp"
#include "sim/switching_controller.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

template <std::size_t N, class V>
V to_vector(const std::array<double, N>& a) {
  V v;
  for (std::size_t i = 0; i < N; ++i) v[static_cast<Eigen::Index>(i)] = a[i];
  return v;
}

}  // namespace

namespace {

// Eq. (22) for a controller with the reference `in`, designed for `rotors` stopped.
ResolvedYawRate resolve(const Scenario& s, const YawRateReference& in, const model::RotorFailure& rotors) {
  ResolvedYawRate y;
  y.enabled = in.enabled;
  y.w3bar = in.w3bar;
  y.t_mid = in.t_mid;
  if (!in.enabled || !in.from_equilibrium) return y;
  const model::Airframe airframe(s.airframe);
  const auto eq = equilibrium::solve_dynamic_equilibrium(airframe, rotors, equilibrium::Settings{});
  y.equilibrium = {{"status", equilibrium::to_string(eq.status)}, {"message", eq.message}};
  if (eq.status != equilibrium::Status::found) {
    throw InputError(s.source, "/cost/yaw_rate_reference/w3bar",
                     "\"equilibrium\" asked for, but the Appendix B solver found none: " + eq.message);
  }
  y.w3bar = eq.w3bar;
  y.equilibrium["w3bar"] = eq.w3bar;
  y.equilibrium["roll"] = eq.phi;
  y.equilibrium["pitch"] = eq.theta;
  y.equilibrium["psi_dot"] = eq.psi_dot;
  y.equilibrium["J_de"] = eq.j_de;
  y.equilibrium["thrusts"] = std::vector<double>(eq.thrusts.data(), eq.thrusts.data() + 6);
  return y;
}

}  // namespace

ResolvedYawRate resolve_yaw_rate(const Scenario& s) { return resolve(s, s.cost.yaw_rate, s.failure.rotors); }

std::vector<std::string> feasibility_warnings(const Scenario& s) {
  std::vector<std::string> out;
  if (s.failure.rotors.working_count() == kRotorCount) return out;  // a level hover always exists
  const auto eq = equilibrium::solve_dynamic_equilibrium(model::Airframe(s.airframe), s.failure.rotors);
  if (eq.status == equilibrium::Status::no_equilibrium_within_bounds) {
    out.push_back("/failure/stopped_rotors: no hover within the thrust bounds for stopped rotors " +
                  s.failure.rotors.describe() + " (Appendix B search: " + eq.message +
                  "); the run can show how the vehicle falls, not a recovery");
  }
  return out;
}

namespace {

/// One C/GMRES controller for `rotors` stopped, with the cost `k` and the scenario's solver settings.
std::unique_ptr<sim::Controller> make_cgmres(const Scenario& s, const CostSection& k, const model::RotorFailure& rotors,
                                             const ResolvedYawRate& yaw, const std::string& path,
                                             double alpha) {
  const auto& c = s.controller;
  const model::Airframe airframe(s.airframe);
  ocp::CostWeights w;
  w.state = to_vector<13, ocp::StateWeights>(k.state_weights);
  w.terminal_state = to_vector<13, ocp::StateWeights>(k.terminal_state_weights);
  w.input = to_vector<6, Thrusts>(k.input_weights);
  w.dummy = to_vector<6, Thrusts>(k.dummy_weights);
  ocp::References r;
  r.x_ref = to_vector<9, ocp::TranslationalReference>(k.state_reference);
  r.q_ref = to_vector<4, Vec4>(k.quaternion_reference);
  r.u_ref = to_vector<6, Thrusts>(k.input_reference);
  r.yaw_rate.enabled = yaw.enabled;
  r.yaw_rate.w3bar = yaw.w3bar;
  r.yaw_rate.t_mid = yaw.t_mid;
  solver::SolverSettings g;
  g.N = c.cgmres.N;
  g.Tf = c.cgmres.T_f;
  g.alpha = alpha;
  g.zeta = c.cgmres.zeta;
  g.kmax = c.cgmres.kmax;
  g.dt = c.dt;
  g.fd_step = c.cgmres.fd_step;
  g.newton_tolerance = c.cgmres.newton_tolerance;
  g.newton_max_iterations = c.cgmres.newton_max_iterations;
  g.residual_limit = c.cgmres.residual_limit;
  g.preconditioner = c.cgmres.preconditioner == "stage_block" ? solver::Preconditioner::stage_block
                                                              : solver::Preconditioner::none;
  const long updates = std::lround(s.simulation.duration / c.dt) + 1;
  // The attitude model and the bound formulation are compile-time choices of the problem.
  auto with_model = [&](auto bounds) -> std::unique_ptr<sim::Controller> {
    using Bounds = decltype(bounds);
    if (c.cgmres.model == "euler") {
      return std::make_unique<sim::CgmresController<model::EulerModel, Bounds>>(airframe, rotors, w, r, g, updates,
                                                                                bounds);
    }
    return std::make_unique<sim::CgmresController<model::QuaternionModel, Bounds>>(airframe, rotors, w, r, g,
                                                                                   updates, bounds);
  };
  try {
    if (c.cgmres.bounds == "fischer_burmeister") {
      return with_model(ocp::FischerBurmeisterBounds(c.cgmres.fb_smoothing));
    }
    return with_model(ocp::DummyInputBounds{});
  } catch (const ParameterError& e) {
    throw InputError(s.source, path, std::string(e.field()) + ": " + e.what());
  }
}

}  // namespace

std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw) {
  const auto& c = s.controller;
  if (c.type == "open_loop") {
    if (c.open_loop.schedule_file) return std::make_unique<sim::ScheduledThrusts>(c.open_loop.schedule);
    return std::make_unique<sim::ConstantThrusts>(*c.open_loop.thrusts);
  }
  if (!s.nominal_cost) return make_cgmres(s, s.cost, s.failure.rotors, yaw, "/controller", c.cgmres.alpha);
  // Sec. 5: the six-rotor controller flies first (NO: throughout; FTO: until the switch).
  const CostSection& n = *s.nominal_cost;
  // (The parser refuses "equilibrium" here: a six-rotor vehicle hovers without spinning.)
  const ResolvedYawRate nominal_yaw = resolve(s, n.yaw_rate, model::RotorFailure{});
  auto nominal = make_cgmres(s, n, model::RotorFailure{}, nominal_yaw, "/nominal_controller", c.cgmres.alpha);
  if (!s.controller_switch.enabled) return nominal;
  // The controller switched to starts as at t = 0 (Algorithm 1, step 1), its horizon (16)
  // growing from zero at controller_switch.alpha.
  auto fault = make_cgmres(s, s.cost, s.failure.rotors, yaw, "/controller", s.controller_switch.alpha);
  return std::make_unique<sim::SwitchingController>(std::move(nominal), std::move(fault), s.controller_switch.time);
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
  return {{"count", us.size()}, {"mean", sum / static_cast<double>(us.size())}, {"median", q(0.5)},
          {"p99", q(0.99)}, {"max", us.back()}, {"clock", "steady_clock, update() only"}};
}

bool has_in_flight_failure(const Scenario& s) { return s.failure.time > 0.0 || s.controller_switch.enabled; }

std::vector<sim::WindowMetrics::Spec> failure_windows(const Scenario& s) {
  const auto& f = s.failure_response;
  const double end = s.simulation.duration, tf = s.failure.time;
  const Vec3 ref(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  sim::WindowMetrics::Spec lost{"after_failure", tf, std::min(tf + f.loss_window, end), ref, f.loss_altitude_drop,
                                f.loss_tilt_deg};
  const double h = s.controller_switch.enabled ? s.controller_switch.time : tf;
  sim::WindowMetrics::Spec hold{"hold", h, std::min(h + f.hold_window, end), ref};
  return {lost, hold};
}

json judge_recovery(const Scenario& s, const sim::RunRecord& r, bool& recovered) {
  const auto& m = r.metrics;
  const auto& c = s.recovery;
  json checks = {{"horizontal_error", check(m.window_max_horizontal_error, c.max_horizontal_error)},
                 {"vertical_error", check(m.window_max_vertical_error, c.max_vertical_error)},
                 {"tilt_deg", check(m.window_max_tilt_deg, c.max_tilt_deg)},
                 {"mean_drift", check(m.window_mean_drift, c.max_mean_drift)},
                 {"thrust_bound_violation_after_settle",
                  check(r.saturation.max_violation_after_settle, c.thrust_bound_tolerance)}};
  if (has_in_flight_failure(s) && r.windows.size() == 2) {
    // After an in-flight failure: hold the position from the switch (or the failure) on.
    const sim::WindowMetrics& hold = r.windows[1];
    checks["hold_vertical_error"] = check(hold.max_vertical_error, s.failure_response.hold_max_vertical_error);
    checks["hold_horizontal_error"] = check(hold.max_horizontal_error, s.failure_response.hold_max_horizontal_error);
    if (!hold.complete(s.controller.dt)) {
      checks["hold_vertical_error"]["pass"] = false;
      checks["hold_horizontal_error"]["pass"] = false;
    }
  }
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
  rep.warnings = feasibility_warnings(s);
  const ResolvedYawRate yaw = resolve_yaw_rate(s);
  auto controller = make_controller(s, yaw);
  sim::Actuators actuators(s.failure.rotors, s.airframe.u_min, s.airframe.u_max, s.failure.stopped_thrust,
                           s.recovery.t_settle, s.failure.time);
  sim::FlightMetrics::Reference ref;
  ref.position = Vec3(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  ref.window = s.recovery.window;
  sim::ClosedLoopSettings loop = s.simulation;
  const bool in_flight = has_in_flight_failure(s);
  if (in_flight) loop.windows = failure_windows(s);

  const auto t0 = std::chrono::steady_clock::now();
  rep.record = sim::run_closed_loop(airframe, actuators, *controller, s.initial_state.x, loop, ref,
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
  if (!rep.warnings.empty()) j["warnings"] = rep.warnings;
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
  j["timing"] = {{"wall_s", wall}};
  j["controller"] = {{"name", controller->name()}};
  if (yaw.enabled) {
    j["controller"]["yaw_rate_reference"] = {{"w3bar", yaw.w3bar}, {"t_mid", yaw.t_mid},
                                             {"source", yaw.equilibrium.is_null() ? "scenario" : "equilibrium"}};
    if (!yaw.equilibrium.is_null()) j["controller"]["yaw_rate_reference"]["equilibrium"] = yaw.equilibrium;
  }
  const auto cgmres_json = [&](const sim::CgmresReport& c) {
    json g;
    g["model"] = c.model;
    g["layout"] = s.controller.cgmres.bounds == "fischer_burmeister"
                      ? "working rotors only: [u, nu_lo, nu_hi] per stage (Fischer-Burmeister bounds)"
                      : "working rotors only: [u, u', mu] per stage";
    g["bounds"] = s.controller.cgmres.bounds;
    g["preconditioner"] = s.controller.cgmres.preconditioner;
    g["working_rotors"] = c.working_rotors;
    g["decision_dimension"] = c.decision_dimension;
    g["initial_solve"] = {{"status", solver::to_string(c.initial.status)},
                          {"converged", c.initial.converged},
                          {"iterations", c.initial.iterations},
                          {"residual_norm", c.initial.residual_norm},
                          {"optimality_error", c.initial.optimality_error}};
    g["updates"] = c.updates;
    g["max_opt_error"] = c.max_optimality_error;
    g["max_opt_error_t"] = c.max_optimality_error_t;
    return g;
  };
  if (const auto* cg = dynamic_cast<const sim::CgmresControllerBase*>(controller.get())) {
    j["controller"].update(cgmres_json(cg->report()));
    rep.update_us = cg->report().update_us;
  } else if (const auto* sw = dynamic_cast<const sim::SwitchingController*>(controller.get())) {
    // Sec. 5 FTO: both controllers' figures; the top-level ones are the controller flying at the end.
    const auto& a = dynamic_cast<const sim::CgmresControllerBase&>(sw->first()).report();
    const auto& b = dynamic_cast<const sim::CgmresControllerBase&>(sw->second()).report();
    json first = cgmres_json(a), second = cgmres_json(b);
    first["name"] = sw->first().name();
    first["from"] = 0.0;
    second["name"] = sw->second().name();
    if (sw->switched()) {
      first["to"] = sw->switched_at();
      second["from"] = sw->switched_at();
    } else {
      second["from"] = nullptr;  // the run ended before the switch
    }
    j["controller"].update(sw->switched() ? second : first);
    j["controller"]["phases"] = {first, second};
    rep.update_us = a.update_us;
    rep.update_us.insert(rep.update_us.end(), b.update_us.begin(), b.update_us.end());
  }
  if (!rep.update_us.empty()) j["timing"]["update_us"] = timing_statistics(rep.update_us);
  if (in_flight) {
    const auto nullable = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
    const auto window_json = [&](const sim::WindowMetrics& w) {
      return json{{"t_from", w.spec.t_from}, {"t_to", w.spec.t_to}, {"complete", w.complete(s.controller.dt)},
                  {"start_altitude", w.start_altitude},
                  {"max_altitude_drop", w.started ? json(w.max_altitude_drop) : json(nullptr)},
                  {"max_altitude_drop_t", w.max_altitude_drop_t},
                  {"max_tilt_deg", w.max_tilt_deg}, {"max_tilt_t", w.max_tilt_t},
                  {"max_vertical_error", w.max_vertical_error}, {"max_horizontal_error", w.max_horizontal_error}};
    };
    const sim::WindowMetrics& lost = r.windows.at(0);
    const sim::WindowMetrics& hold = r.windows.at(1);
    json ev;
    ev["failure"] = {{"time", s.failure.time}, {"rotors", s.failure.rotors.stopped_rotors()},
                     {"stopped_thrust", s.failure.stopped_thrust == sim::StoppedThrust::zero ? "zero" : "u_min"}};
    json a = window_json(lost);
    const bool by_drop = !std::isnan(lost.altitude_drop_exceeded_t), by_tilt = !std::isnan(lost.tilt_exceeded_t);
    a["altitude_drop_limit"] = lost.spec.altitude_drop_limit;
    a["tilt_limit_deg"] = lost.spec.tilt_limit_deg;
    a["altitude_drop_exceeded_t"] = nullable(lost.altitude_drop_exceeded_t);
    a["tilt_exceeded_t"] = nullable(lost.tilt_exceeded_t);
    a["lost_control"] = by_drop || by_tilt;
    a["lost_control_by"] = by_drop && by_tilt ? json(lost.altitude_drop_exceeded_t <= lost.tilt_exceeded_t
                                                          ? "altitude_drop, then tilt" : "tilt, then altitude_drop")
                           : by_drop ? json("altitude_drop") : by_tilt ? json("tilt") : json(nullptr);
    ev["after_failure"] = a;
    if (const auto* sw = dynamic_cast<const sim::SwitchingController*>(controller.get())) {
      json w = {{"time", s.controller_switch.time}, {"delay", s.controller_switch.delay}, {"switched", sw->switched()}};
      if (sw->switched()) {
        w["switched_at"] = sw->switched_at();
        const Thrusts& before = sw->command_before_switch();
        const Thrusts& after = sw->command_at_switch();
        w["command_before"] = vec(before.data(), 6);
        w["command_after"] = vec(after.data(), 6);
        double jump = 0.0;
        for (int i = 1; i <= kRotorCount; ++i) {
          if (s.failure.rotors.is_working(i)) jump = std::max(jump, std::abs(after[i - 1] - before[i - 1]));
        }
        w["max_working_rotor_jump"] = jump;
      }
      ev["controller_switch"] = w;
    }
    json h = window_json(hold);
    h["held"] = recovery["checks"]["hold_vertical_error"]["pass"].get<bool>() &&
                recovery["checks"]["hold_horizontal_error"]["pass"].get<bool>() && hold.complete(s.controller.dt);
    ev["hold"] = h;
    j["events"] = ev;
  }
  if (write_trace) {
    trace->commit();
    j["trace"] = {{"file", rep.trace_file.filename().string()}, {"rows", trace->rows_written()},
                  {"every", s.output.trace_every}, {"columns", sim::trace_columns(*controller, s.simulation.sensors)},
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
