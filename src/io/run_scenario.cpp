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

ResolvedYawRate resolve_yaw_rate(const Scenario& s) {
  ResolvedYawRate y;
  const YawRateReference& in = s.cost.yaw_rate;
  y.enabled = in.enabled;
  y.w3bar = in.w3bar;
  y.t_mid = in.t_mid;
  if (!in.enabled || !in.from_equilibrium) return y;
  const model::Airframe airframe(s.airframe);
  const auto eq = equilibrium::solve_dynamic_equilibrium(airframe, s.failure.rotors, equilibrium::Settings{});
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

std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw) {
  const auto& c = s.controller;
  if (c.type == "open_loop") {
    if (c.open_loop.schedule_file) return std::make_unique<sim::ScheduledThrusts>(c.open_loop.schedule);
    return std::make_unique<sim::ConstantThrusts>(*c.open_loop.thrusts);
  }
  const model::Airframe airframe(s.airframe);
  ocp::CostWeights w;
  w.state = to_vector<13, ocp::StateWeights>(s.cost.state_weights);
  w.terminal_state = to_vector<13, ocp::StateWeights>(s.cost.terminal_state_weights);
  w.input = to_vector<6, Thrusts>(s.cost.input_weights);
  w.dummy = to_vector<6, Thrusts>(s.cost.dummy_weights);
  ocp::References r;
  r.x_ref = to_vector<9, ocp::TranslationalReference>(s.cost.state_reference);
  r.q_ref = to_vector<4, Vec4>(s.cost.quaternion_reference);
  r.u_ref = to_vector<6, Thrusts>(s.cost.input_reference);
  r.yaw_rate.enabled = yaw.enabled;
  r.yaw_rate.w3bar = yaw.w3bar;
  r.yaw_rate.t_mid = yaw.t_mid;
  solver::SolverSettings g;
  g.N = c.cgmres.N;
  g.Tf = c.cgmres.T_f;
  g.alpha = c.cgmres.alpha;
  g.zeta = c.cgmres.zeta;
  g.kmax = c.cgmres.kmax;
  g.dt = c.dt;
  g.fd_step = c.cgmres.fd_step;
  g.newton_tolerance = c.cgmres.newton_tolerance;
  g.newton_max_iterations = c.cgmres.newton_max_iterations;
  g.residual_limit = c.cgmres.residual_limit;
  g.preconditioner = c.cgmres.preconditioner == "stage_block" ? solver::Preconditioner::stage_block
                                                              : solver::Preconditioner::none;
  ocp::BoundSettings bounds;
  bounds.formulation = c.cgmres.bounds == "fischer_burmeister" ? ocp::BoundFormulation::fischer_burmeister
                                                                : ocp::BoundFormulation::dummy;
  bounds.fb_smoothing = c.cgmres.fb_smoothing;
  const long updates = std::lround(s.simulation.duration / c.dt) + 1;
  try {
    if (c.cgmres.model == "euler") {
      return std::make_unique<sim::CgmresController<model::EulerModel>>(airframe, s.failure.rotors, w, r, g, updates, bounds);
    }
    return std::make_unique<sim::CgmresController<model::QuaternionModel>>(airframe, s.failure.rotors, w, r, g, updates, bounds);
  } catch (const ParameterError& e) {
    throw InputError(s.source, "/controller", std::string(e.field()) + ": " + e.what());
  }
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
  const ResolvedYawRate yaw = resolve_yaw_rate(s);
  auto controller = make_controller(s, yaw);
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
  j["timing"] = {{"wall_s", wall}};
  j["controller"] = {{"name", controller->name()}};
  if (yaw.enabled) {
    j["controller"]["yaw_rate_reference"] = {{"w3bar", yaw.w3bar}, {"t_mid", yaw.t_mid},
                                             {"source", yaw.equilibrium.is_null() ? "scenario" : "equilibrium"}};
    if (!yaw.equilibrium.is_null()) j["controller"]["yaw_rate_reference"]["equilibrium"] = yaw.equilibrium;
  }
  if (const auto* cg = dynamic_cast<const sim::CgmresControllerBase*>(controller.get())) {
    const sim::CgmresReport& c = cg->report();
    j["controller"]["model"] = c.model;
    j["controller"]["layout"] = s.controller.cgmres.bounds == "fischer_burmeister"
                                    ? "working rotors only: [u, nu_lo, nu_hi] per stage (Fischer-Burmeister bounds)"
                                    : "working rotors only: [u, u', mu] per stage";
    j["controller"]["bounds"] = s.controller.cgmres.bounds;
    j["controller"]["preconditioner"] = s.controller.cgmres.preconditioner;
    j["controller"]["working_rotors"] = c.working_rotors;
    j["controller"]["decision_dimension"] = c.decision_dimension;
    j["controller"]["initial_solve"] = {{"status", solver::to_string(c.initial.status)},
                                        {"converged", c.initial.converged},
                                        {"iterations", c.initial.iterations},
                                        {"residual_norm", c.initial.residual_norm},
                                        {"optimality_error", c.initial.optimality_error}};
    j["controller"]["updates"] = c.updates;
    j["controller"]["max_opt_error"] = c.max_optimality_error;
    j["controller"]["max_opt_error_t"] = c.max_optimality_error_t;
    j["timing"]["update_us"] = timing_statistics(c.update_us);
    rep.update_us = c.update_us;
  }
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
