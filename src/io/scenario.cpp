#include "io/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/json_reader.hpp"
#include "io/paper_tables.hpp"
#include "io/scenario_fields.hpp"
#include "io/schedule_csv.hpp"
#include "model/errors.hpp"

namespace hexmpc::io {

namespace {

// The inertia of an airframe object, as a 3x3 array or {Ixx, Iyy, Izz, Ixy, Iyz, Izx}.
void read_inertia(ObjectReader& r, model::AirframeParameters& p) {
  const json* I = r.get("inertia");
  if (!I) return;
  const std::string path = r.child_path("inertia");
  if (I->is_object()) {
    ObjectReader ir(*I, r.file(), path);
    const Mat3 d = p.inertia;
    const double Ixx = ir.number("Ixx", d(0, 0)), Iyy = ir.number("Iyy", d(1, 1)), Izz = ir.number("Izz", d(2, 2));
    const double Ixy = ir.number("Ixy", d(0, 1)), Iyz = ir.number("Iyz", d(1, 2)), Izx = ir.number("Izx", d(0, 2));
    ir.finish();
    p.inertia << Ixx, Ixy, Izx, Ixy, Iyy, Iyz, Izx, Iyz, Izz;
  } else if (I->is_array() && I->size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const json& row = (*I)[static_cast<std::size_t>(i)];
      const std::string rp = path + "/" + std::to_string(i);
      if (!row.is_array() || row.size() != 3) throw InputError(r.file(), rp, "expected 3 numbers, got " + describe(row));
      for (int k = 0; k < 3; ++k) p.inertia(i, k) = finite_number(row[static_cast<std::size_t>(k)], r.file(), rp + "/" + std::to_string(k));
    }
  } else {
    throw InputError(r.file(), path,
                     "expected a 3x3 array of numbers or an object {Ixx, Iyy, Izz, Ixy, Iyz, Izx}, got " + describe(*I));
  }
}

model::AirframeParameters read_airframe(ObjectReader r) {
  // Table 4; an invalid combination is reported at the field it names.
  model::AirframeParameters p;
  read_fields(r, p, fields::kAirframe);
  read_inertia(r, p);
  r.finish();
  try {
    model::Airframe check(p);
  } catch (const ParameterError& e) {
    throw InputError(r.file(), r.path() + e.field(), e.what());
  }
  return p;
}

// The true vehicle: the airframe's fields default to the controller's (/airframe).
sim::PlantSettings read_plant(ObjectReader r, const model::AirframeParameters& model_airframe) {
  sim::PlantSettings p = sim::PlantSettings::ideal(model_airframe);
  read_fields(r, p.airframe, fields::kAirframe);
  read_inertia(r, p.airframe);
  read_fields(r, p, fields::kPlant);
  read_fields(r, p.rotors, fields::kRotorDynamics);
  ObjectReader d = r.object("disturbance");
  read_fields(d, p.disturbance, fields::kDisturbance);
  d.finish();
  r.finish();
  try {
    sim::validate(p);
  } catch (const ParameterError& e) {
    // The scales multiply the airframe's mass and inertia: an error there names the field given.
    throw InputError(r.file(), r.path() + e.field(), e.what());
  }
  return p;
}

FailureSection read_failure(ObjectReader r, ReadForm form) {
  FailureSection f;
  const json* c = r.get("case");
  const json* s = r.get("stopped_rotors");
  if (c && s && form == ReadForm::file) r.fail("stopped_rotors", "give either \"case\" or \"stopped_rotors\", not both");
  if (c && s) {  // a resolved scenario names both: they must agree
    const int k = static_cast<int>(r.integer("case", 0, 1, 7));
    if (!s->is_array() || s->get<std::vector<int>>() != model::paper_case_stopped_rotors(k)) {
      r.fail("stopped_rotors", "expected the stopped rotors of case " + std::to_string(k) + ", got " + s->dump());
    }
    f.paper_case = k;
    f.rotors = model::RotorFailure::paper_case(k);
  } else if (c) {
    f.paper_case = static_cast<int>(r.integer("case", 0, 1, 7));
    f.rotors = model::RotorFailure::paper_case(f.paper_case);
  } else if (s) {
    if (!s->is_array()) r.fail("stopped_rotors", "expected a list of rotor numbers 1..6, got " + describe(*s));
    std::vector<int> rotors;
    for (std::size_t i = 0; i < s->size(); ++i) {
      const json& v = (*s)[i];
      const std::string p = r.child_path("stopped_rotors") + "/" + std::to_string(i);
      if (!v.is_number_integer() && !v.is_number_unsigned()) throw InputError(r.file(), p, "expected a rotor number 1..6, got " + describe(v));
      rotors.push_back(v.get<int>());
    }
    try {
      f.rotors = model::RotorFailure::stopped(rotors);
    } catch (const ParameterError& e) {
      throw InputError(r.file(), r.child_path("stopped_rotors") + e.field(), e.what());
    }
  }
  if (const int n = 6 - f.rotors.working_count(); n > kMaxStoppedRotors) {
    r.fail("stopped_rotors", "expected at most " + std::to_string(kMaxStoppedRotors) +
                                 " stopped rotors (the paper's failure cases stop 1 to 3, Sec. 2.2; the controllers "
                                 "are built and tested for those), got " + std::to_string(n) + ": " +
                                 f.rotors.describe() + ". `hexmpc equilibrium --stopped` tells whether any "
                                 "hover exists for a larger set");
  }
  f.stopped_thrust = r.named("stopped_thrust", sim::StoppedThrust::zero, sim::kStoppedThrustNames);
  f.time = r.non_negative("time", 0.0);
  if (form == ReadForm::resolved) {  // the echo of the rotors not stopped must agree
    const json* w = r.get("working_rotors");
    if (w && (!w->is_array() || w->get<std::vector<int>>() != f.rotors.working_rotors())) {
      r.fail("working_rotors", "expected the rotors not stopped, " + json(f.rotors.working_rotors()).dump() + ", got " + w->dump());
    }
  }
  r.finish();
  return f;
}

// `limits`: the attitude and body-rate channels also take a bias and a saturation range.
sim::SensorChannel read_channel(ObjectReader r, bool limits) {
  sim::SensorChannel c;
  read_fields(r, c, fields::kSensorChannel);
  if (limits) {
    read_fields(r, c, fields::kSensorBias);
    if (r.has("saturation")) c.saturation = r.positive("saturation", 1.0);
  }
  r.finish();
  return c;
}

// Sec. 5.1. Absent or null: the controller sees the true state.
sim::SensorSettings read_sensors(ObjectReader r, const json* section) {
  sim::SensorSettings s;
  if (!section || section->is_null()) {
    r.finish();
    return s;
  }
  s.ideal = false;
  s.position = read_channel(r.object("position"), false);
  ObjectReader v = r.object("velocity");
  s.velocity = v.named("source", sim::VelocitySource::true_state, sim::kVelocitySourceNames);
  s.velocity_noise_std = v.non_negative("noise_std", 0.0);
  if (s.velocity == sim::VelocitySource::position_difference && s.velocity_noise_std > 0.0) {
    v.fail("noise_std", "a differenced velocity carries the position noise; set /sensors/position/noise_std instead");
  }
  v.finish();
  s.attitude = read_channel(r.object("attitude"), true);
  s.body_rates = read_channel(r.object("body_rates"), true);
  read_fields(r, s, fields::kSensors);
  r.finish();
  return s;
}

InitialStateSection read_initial_state(ObjectReader r, ReadForm form) {
  // Sec. 4.2: xi = 0, xi_dot = [1 0 -2], w = [0 2 0], q = [0.697 0 0.717 0].
  InitialStateSection s;
  const auto p = r.fixed<3>("position", {0, 0, 0});
  const auto v = r.fixed<3>("velocity", {1, 0, -2});
  const auto w = r.fixed<3>("angular_velocity", {0, 2, 0});
  const bool has_q = r.has("quaternion"), has_e = r.has("euler_angles");
  if (has_q && has_e) r.fail("euler_angles", "give either \"quaternion\" or \"euler_angles\", not both");
  Vec4 q;
  if (has_e) {
    const auto e = r.fixed<3>("euler_angles", {0, 0, 0});
    r.get("quaternion");
    q = model::euler_to_quaternion(Vec3(e[0], e[1], e[2]));
  } else {
    r.get("euler_angles");
    const auto qa = r.fixed<4>("quaternion", {0.697, 0, 0.717, 0});
    q = Vec4(qa[0], qa[1], qa[2], qa[3]);
  }
  s.given_quaternion_norm = q.norm();
  if (!(s.given_quaternion_norm > 1e-6)) r.fail("quaternion", "expected a non-zero quaternion");
  s.quaternion_normalised = std::abs(s.given_quaternion_norm - 1.0) > 1e-15;
  q /= s.given_quaternion_norm;  // Eq. (5) is a rotation only for |q| = 1 (paper-notes.md)
  if (form == ReadForm::resolved) {
    // What the file gave before the quaternion above was normalised (it is unit already).
    if (std::abs(s.given_quaternion_norm - 1.0) > 1e-12) r.fail("quaternion", "expected a unit quaternion in a resolved scenario");
    s.given_quaternion_norm = r.positive("given_quaternion_norm", 1.0);
    s.quaternion_normalised = r.boolean("quaternion_normalised", false);
  }
  s.x << p[0], p[1], p[2], v[0], v[1], v[2], w[0], w[1], w[2], q[0], q[1], q[2], q[3];
  r.finish();
  return s;
}

// Cross-field check of a C/GMRES cost: the dummy-input bounds (19) fix each working rotor's
// multiplier by 2 mu u' = r' (dH/du' = 0), so r' = 0 gives mu u' = 0: mu = 0 while the bound is
// inactive, and a singular stage block (u' = mu = 0) when it becomes active. The weights of the
// stopped rotors are not used. The Fischer-Burmeister bounds need no weight (their 3x3 rotor block
// has a positive determinant for any r >= 0).
void require_bound_weights(const CostSection& k, const model::RotorFailure& rotors, const CgmresSection& g,
                           const std::string& file, const std::string& cost_path) {
  if (g.bounds != ocp::BoundFormulation::dummy) return;
  for (int i = 1; i <= kRotorCount; ++i) {
    const double r_dummy = k.dummy_weights[static_cast<std::size_t>(i - 1)];
    if (rotors.is_working(i) && !(r_dummy > 0.0)) {
      throw InputError(file, cost_path + "/dummy_weights/" + std::to_string(i - 1),
                       "expected r'_" + std::to_string(i) + " > 0: rotor " + std::to_string(i) +
                           " works (stopped: " + rotors.describe() +
                           ") and the dummy-input bounds (19) set its multiplier by 2 mu u' = r', so r' = 0 "
                           "makes the update singular where the bound becomes active. Weights written for "
                           "another stopped set? Give r' > 0 for every working rotor, drop /cost to take the "
                           "defaults for this set, or use /controller/bounds = \"fischer_burmeister\"");
    }
  }
}

ControllerSection read_controller(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f,
                                  const std::filesystem::path& base_dir, ReadForm form) {
  ControllerSection c;
  c.type = r.named("type", c.type, kControllerTypeNames);
  c.dt = r.positive("dt", c.dt);
  if (c.type == ControllerType::open_loop) {
    const bool has_t = r.has("thrusts"), has_s = r.has("schedule");
    if (has_t && has_s) r.fail("schedule", "give either \"thrusts\" or \"schedule\", not both");
    if (has_s) {
      r.get("thrusts");
      const std::filesystem::path file = base_dir / r.string("schedule", "");
      c.open_loop.schedule_file = file.string();
      c.open_loop.schedule = read_thrust_schedule(file);
      if (form == ReadForm::resolved) {
        const long rows = static_cast<long>(c.open_loop.schedule.t.size());
        if (r.integer("schedule_rows", rows, 0, 1L << 53) != rows) r.fail("schedule_rows", "expected " + std::to_string(rows) + " (the rows of the schedule)");
      }
    } else {
      r.get("schedule");
      const double hover = a.mass * a.gravity / f.rotors.working_count();
      std::vector<double> d(6);
      for (int i = 0; i < 6; ++i) d[static_cast<std::size_t>(i)] = f.rotors.is_working(i + 1) ? hover : 0.0;
      const auto u = r.numbers("thrusts", 6, d);
      c.open_loop.thrusts = Thrusts(Eigen::Map<const Thrusts>(u.data()));
    }
  } else {
    CgmresSection& g = c.cgmres;
    solver::SolverSettings& v = g.solver;  // defaults: Table 5 (solver/solver_settings.hpp)
    g.model = r.named("model", g.model, sim::AttitudeModels::names);
    read_fields(r, v, fields::kSolver);
    const long dim = 3L * v.N * f.rotors.working_count();
    if (v.kmax > dim) r.fail("kmax", "expected kmax <= dim U = " + std::to_string(dim) + ", got " + std::to_string(v.kmax));
    if (v.correction_kmax > dim) {
      r.fail("correction_kmax", "expected correction_kmax <= dim U = " + std::to_string(dim) + ", got " +
                                    std::to_string(v.correction_kmax));
    }
    v.method = r.named("method", v.method, solver::kMethodNames);
    v.shooting = r.named("shooting", v.shooting, solver::kShootingNames);
    g.bounds = r.named("bounds", g.bounds, sim::BoundPolicies::names);
    read_fields(r, g.bound_settings, fields::kBoundSettings);
    read_fields(r, g.model_settings, fields::kModelSettings);
    v.preconditioner = r.named("preconditioner", v.preconditioner, solver::kPreconditionerNames);
    v.dt = c.dt;
  }
  r.finish();
  return c;
}

CostSection read_cost(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f) {
  CostSection c;
  PaperCaseDesign d;
  if (f.paper_case > 0 || f.rotors.working_count() == 6) {
    d = paper_case_design(f.paper_case, a.mass, a.gravity);
  } else {
    // Any other rotor set: Table 2's case 1 row, unit input weights, mg shared by the working rotors.
    d = paper_case_design(1, a.mass, a.gravity);
    const double share = a.mass * a.gravity / f.rotors.working_count();
    for (int i = 0; i < 6; ++i) {
      const bool w = f.rotors.is_working(i + 1);
      d.input_weights[static_cast<std::size_t>(i)] = w ? 1.0 : 0.0;
      d.dummy_weights[static_cast<std::size_t>(i)] = w ? 0.01 : 0.0;
      d.input_reference[static_cast<std::size_t>(i)] = w ? share : 0.0;
    }
  }
  c.state_weights = d.state_weights;  // the case's defaults, Tables 1-3
  c.input_weights = d.input_weights;
  c.dummy_weights = d.dummy_weights;
  c.input_reference = d.input_reference;
  read_fields(r, c, fields::kCost);
  c.terminal_state_weights = c.state_weights;
  read_fields(r, c, fields::kTerminalCost);
  const Vec4 qr(c.quaternion_reference.data());
  if (std::abs(qr.norm() - 1.0) > 1e-9) r.fail("quaternion_reference", "expected a unit quaternion, norm is " + std::to_string(qr.norm()));

  // Eq. (22). Default: the paper's -11.2 rad/s for case 4; the Appendix B solution for 6 and 7.
  YawRateReference& y = c.yaw_rate;
  y.enabled = d.spinning && f.paper_case > 0;
  y.from_equilibrium = y.enabled && f.paper_case != 4;
  y.w3bar = f.paper_case == 4 ? kPaperCase4YawRate : 0.0;
  if (const json* v = r.get("yaw_rate_reference")) {
    const std::string path = r.child_path("yaw_rate_reference");
    if (v->is_null()) {
      y.enabled = false;
    } else {
      ObjectReader yr(*v, r.file(), path);
      y.enabled = true;
      if (const json* w = yr.get("w3bar")) {
        if (w->is_string() && w->get<std::string>() == "equilibrium") {
          y.from_equilibrium = true;
        } else if (w->is_number()) {
          y.from_equilibrium = false;
          y.w3bar = finite_number(*w, r.file(), path + "/w3bar");
        } else {
          throw InputError(r.file(), path + "/w3bar", "expected a number [rad/s] or \"equilibrium\", got " + describe(*w));
        }
      } else if (!d.spinning) {
        throw InputError(r.file(), path + "/w3bar", "missing: give a number [rad/s] or \"equilibrium\"");
      }
      y.t_mid = yr.number("t_mid", y.t_mid);
      yr.finish();
    }
  }
  r.finish();
  return c;
}

sim::ClosedLoopSettings read_simulation(ObjectReader r, RecoveryCriteria& rec, FailureResponseCriteria& resp) {
  sim::ClosedLoopSettings s;
  s.duration = r.positive("duration", s.duration);
  ObjectReader ir = r.object("integrator");
  s.integrator.method = ir.named("method", sim::IntegratorMethod::adams, sim::kIntegratorMethodNames);
  read_fields(ir, s.integrator, fields::kIntegrator);
  ir.finish();
  ObjectReader rr = r.object("recovery");
  const bool window_given = rr.has("window");
  rec.window = std::min(rec.window, s.duration);  // the default window fits the run
  read_fields(rr, rec, fields::kRecovery);
  rr.finish();
  if (window_given && rec.window > s.duration) rr.fail("window", "expected a window no longer than the duration");
  ObjectReader fr = r.object("failure_response");
  read_fields(fr, resp, fields::kFailureResponse);
  fr.finish();
  r.finish();
  return s;
}

RecoveryCriteria default_recovery(int paper_case) {
  RecoveryCriteria c;  // issue 4's thresholds by case
  if (paper_case >= 3) c.max_tilt_deg = 30.0;
  if (paper_case == 3 || paper_case == 5) c.max_vertical_error = 1.0;
  if (paper_case == 4 || paper_case == 6 || paper_case == 7) c.max_vertical_error = 3.0;
  return c;
}

json cost_json(const CostSection& k) {
  json j = json::object();
  write_fields(j, k, fields::kCost);
  write_fields(j, k, fields::kTerminalCost);
  if (k.yaw_rate.enabled) {
    j["yaw_rate_reference"] = {{"t_mid", k.yaw_rate.t_mid}};
    if (k.yaw_rate.from_equilibrium) j["yaw_rate_reference"]["w3bar"] = "equilibrium";
    else j["yaw_rate_reference"]["w3bar"] = k.yaw_rate.w3bar;
  } else {
    j["yaw_rate_reference"] = nullptr;
  }
  return j;
}

json resolved_json(const Scenario& s) {
  json j;
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  const auto& a = s.airframe;
  json I = json::array();
  for (int i = 0; i < 3; ++i) I.push_back({a.inertia(i, 0), a.inertia(i, 1), a.inertia(i, 2)});
  j["airframe"] = json::object();
  write_fields(j["airframe"], a, fields::kAirframe);
  j["airframe"]["inertia"] = I;
  if (s.plant_given) {
    const auto& p = s.plant;
    json& jp = j["plant"] = json::object();
    write_fields(jp, p.airframe, fields::kAirframe);
    jp["inertia"] = json::array();
    for (int i = 0; i < 3; ++i) jp["inertia"].push_back({p.airframe.inertia(i, 0), p.airframe.inertia(i, 1), p.airframe.inertia(i, 2)});
    write_fields(jp, p, fields::kPlant);
    write_fields(jp, p.rotors, fields::kRotorDynamics);
    jp["disturbance"] = json::object();
    write_fields(jp["disturbance"], p.disturbance, fields::kDisturbance);
  }
  j["failure"] = {{"stopped_rotors", s.failure.rotors.stopped_rotors()},
                  {"working_rotors", s.failure.rotors.working_rotors()},
                  {"stopped_thrust", name_of(sim::kStoppedThrustNames, s.failure.stopped_thrust)}};
  if (s.failure.paper_case) j["failure"]["case"] = s.failure.paper_case;
  j["failure"]["time"] = s.failure.time;
  const auto& x = s.initial_state.x;
  j["initial_state"] = {{"position", {x[0], x[1], x[2]}}, {"velocity", {x[3], x[4], x[5]}},
                        {"angular_velocity", {x[6], x[7], x[8]}}, {"quaternion", {x[9], x[10], x[11], x[12]}},
                        {"given_quaternion_norm", s.initial_state.given_quaternion_norm},
                        {"quaternion_normalised", s.initial_state.quaternion_normalised}};
  const auto& c = s.controller;
  j["controller"] = {{"type", name_of(kControllerTypeNames, c.type)}, {"dt", c.dt}};
  if (c.type == ControllerType::open_loop) {
    if (c.open_loop.thrusts) j["controller"]["thrusts"] = std::vector<double>(c.open_loop.thrusts->data(), c.open_loop.thrusts->data() + 6);
    if (c.open_loop.schedule_file) {
      j["controller"]["schedule"] = *c.open_loop.schedule_file;
      j["controller"]["schedule_rows"] = c.open_loop.schedule.t.size();
    }
  } else {
    const auto& g = c.cgmres;
    write_fields(j["controller"], g.solver, fields::kSolver);
    write_fields(j["controller"], g.bound_settings, fields::kBoundSettings);
    write_fields(j["controller"], g.model_settings, fields::kModelSettings);
    j["controller"].update({{"model", name_of(sim::AttitudeModels::names, g.model)},
                            {"bounds", name_of(sim::BoundPolicies::names, g.bounds)},
                            {"preconditioner", name_of(solver::kPreconditionerNames, g.solver.preconditioner)},
                            {"method", name_of(solver::kMethodNames, g.solver.method)},
                            {"shooting", name_of(solver::kShootingNames, g.solver.shooting)}});
  }
  j["cost"] = cost_json(s.cost);
  if (s.nominal_cost) j["nominal_controller"] = {{"cost", cost_json(*s.nominal_cost)}};
  if (s.controller_switch.enabled) {
    j["controller_switch"] = {{"time", s.controller_switch.time}, {"alpha", s.controller_switch.alpha}};
    if (s.controller_switch.by_delay) j["controller_switch"]["delay"] = s.controller_switch.delay;
  }
  const auto& m = s.simulation;
  j["simulation"] = {{"duration", m.duration},
                     {"integrator", {{"method", name_of(sim::kIntegratorMethodNames, m.integrator.method)}}},
                     {"recovery", json::object()}};
  write_fields(j["simulation"]["integrator"], m.integrator, fields::kIntegrator);
  write_fields(j["simulation"]["recovery"], s.recovery, fields::kRecovery);
  if (s.failure.time > 0.0 || s.controller_switch.enabled) {
    j["simulation"]["failure_response"] = json::object();
    write_fields(j["simulation"]["failure_response"], s.failure_response, fields::kFailureResponse);
  }
  if (!m.sensors.ideal) {
    const auto ch = [](const sim::SensorChannel& c) {
      json j = json::object();
      write_fields(j, c, fields::kSensorChannel);
      if (c.limited()) {  // (attitude and body rates only)
        write_fields(j, c, fields::kSensorBias);
        if (std::isfinite(c.saturation)) j["saturation"] = c.saturation;
      }
      return j;
    };
    const auto& n = m.sensors;
    j["sensors"] = {{"position", ch(n.position)},
                    {"velocity", {{"source", name_of(sim::kVelocitySourceNames, n.velocity)},
                                  {"noise_std", n.velocity_noise_std}}},
                    {"attitude", ch(n.attitude)}, {"body_rates", ch(n.body_rates)}};
    write_fields(j["sensors"], n, fields::kSensors);
  } else {
    j["sensors"] = nullptr;
  }
  j["output"] = json::object();
  write_fields(j["output"], s.output, fields::kOutput);
  return j;
}

}  // namespace

model::AirframeParameters parse_airframe(const json& object, const std::string& file, const std::string& path) {
  return read_airframe(ObjectReader(object, file, path));
}

Scenario parse_scenario(const json& doc, const std::string& file, const std::filesystem::path& base_dir, ReadForm form) {
  ObjectReader top(doc, file, "");
  Scenario s;
  s.source = file;
  s.name = top.string("name", std::filesystem::path(file).stem().string());
  s.description = top.string("description", "");
  s.airframe = read_airframe(top.object("airframe"));
  s.plant = sim::PlantSettings::ideal(s.airframe);
  if (const json* p = top.get("plant"); p && !p->is_null()) {
    s.plant = read_plant(ObjectReader(*p, file, "/plant"), s.airframe);
    s.plant_given = true;
  }
  s.failure = read_failure(top.object("failure"), form);
  s.initial_state = read_initial_state(top.object("initial_state"), form);
  s.controller = read_controller(top.object("controller"), s.airframe, s.failure, base_dir, form);
  s.cost = read_cost(top.object("cost"), s.airframe, s.failure);
  if (s.controller.type == ControllerType::cgmres) {
    require_bound_weights(s.cost, s.failure.rotors, s.controller.cgmres, file, "/cost");
  }
  s.recovery = default_recovery(s.failure.paper_case);
  s.simulation = read_simulation(top.object("simulation"), s.recovery, s.failure_response);
  s.simulation.dt = s.controller.dt;
  if (s.controller.dt > s.simulation.duration) {
    throw InputError(file, "/controller/dt", "expected a sample period no longer than the duration");
  }
  if (s.failure.time >= s.simulation.duration) {
    throw InputError(file, "/failure/time", "expected a failure time before the end of the run (duration " +
                                                std::to_string(s.simulation.duration) + " s)");
  }
  // Sec. 5: a six-rotor controller flying first, and the switch to the failure's controller.
  if (const json* n = top.get("nominal_controller"); n && !n->is_null()) {
    ObjectReader nr(*n, file, "/nominal_controller");
    if (s.controller.type != ControllerType::cgmres) nr.fail("cost", "a nominal controller needs /controller/type = \"cgmres\"");
    FailureSection six;  // the nominal controller assumes every rotor works
    s.nominal_cost = read_cost(nr.object("cost"), s.airframe, six);
    require_bound_weights(*s.nominal_cost, six.rotors, s.controller.cgmres, file, "/nominal_controller/cost");
    if (s.nominal_cost->yaw_rate.from_equilibrium) {
      throw InputError(file, "/nominal_controller/cost/yaw_rate_reference/w3bar",
                       "a six-rotor vehicle hovers without spinning (Appendix B has no dynamic equilibrium to find); give a number");
    }
    nr.finish();
  }
  if (const json* w = top.get("controller_switch"); w && !w->is_null()) {
    ObjectReader wr(*w, file, "/controller_switch");
    if (!s.nominal_cost) {
      wr.fail("delay", "a controller switch needs a /nominal_controller to switch from");
    }
    const bool d = wr.has("delay"), t = wr.has("time");
    // A resolved scenario writes the time of a switch given by its delay as well.
    const bool both_resolved = form == ReadForm::resolved && d && t;
    if (d == t && !both_resolved) wr.fail(d ? "time" : "delay", "give exactly one of \"delay\" (after the failure) or \"time\" [s]");
    ControllerSwitch& c = s.controller_switch;
    c.enabled = true;
    c.alpha = wr.positive("alpha", s.controller.cgmres.solver.alpha);
    c.by_delay = d;
    if (d) {
      c.delay = wr.non_negative("delay", 0.0);
      c.time = s.failure.time + c.delay;
      if (both_resolved && wr.non_negative("time", 0.0) != c.time) {
        wr.fail("time", "expected /failure/time + delay = " + std::to_string(c.time));
      }
    } else {
      c.time = wr.non_negative("time", 0.0);
      if (c.time < s.failure.time) wr.fail("time", "expected a switch at or after the failure (/failure/time)");
      c.delay = c.time - s.failure.time;
    }
    if (c.time >= s.simulation.duration) {
      wr.fail(d ? "delay" : "time", "the switch at t = " + std::to_string(c.time) +
                                      " s would come after the end of the run (duration " +
                                      std::to_string(s.simulation.duration) + " s)");
    }
    wr.finish();
  }
  s.simulation.sensors = read_sensors(top.object("sensors"), top.get("sensors"));
  ObjectReader out = top.object("output");
  read_fields(out, s.output, fields::kOutput);
  out.finish();
  top.finish();
  s.resolved = resolved_json(s);
  return s;
}

// apply_override: src/io/overrides.cpp.

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  json doc = read_json_file(file);
  for (const auto& o : overrides) apply_override(doc, o, file.string());
  return parse_scenario(doc, file.string(), file.parent_path());
}

}  // namespace hexmpc::io
