// The readers of the controller, the cost and the run: /controller, /cost, /nominal_controller,
// /controller_switch and /simulation (io/scenario_sections.hpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "io/paper_tables.hpp"
#include "io/scenario_fields.hpp"
#include "io/scenario_sections.hpp"
#include "io/schedule_csv.hpp"

namespace hexmpc::io::sections {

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

namespace {

// /controller with type open_loop: constant thrusts (default: mg shared by the working rotors) or
// a schedule file.
OpenLoopSection read_open_loop(ObjectReader& r, const model::AirframeParameters& a, const FailureSection& f,
                               const std::filesystem::path& base_dir, ReadForm form) {
  OpenLoopSection o;
  const bool has_t = r.has("thrusts"), has_s = r.has("schedule");
  if (has_t && has_s) r.fail("schedule", "give either \"thrusts\" or \"schedule\", not both");
  if (has_s) {
    r.get("thrusts");
    const std::filesystem::path file = base_dir / r.string("schedule", "");
    o.schedule_file = file.string();
    o.schedule = read_thrust_schedule(file);
    if (form == ReadForm::resolved) {
      const long rows = static_cast<long>(o.schedule.t.size());
      if (r.integer("schedule_rows", rows, 0, 1L << 53) != rows) {
        r.fail("schedule_rows", "expected " + std::to_string(rows) + " (the rows of the schedule)");
      }
    }
  } else {
    r.get("schedule");
    const double hover = a.mass * a.gravity / f.rotors.working_count();
    std::vector<double> d(6);
    for (int i = 0; i < 6; ++i) d[static_cast<std::size_t>(i)] = f.rotors.is_working(i + 1) ? hover : 0.0;
    const auto u = r.numbers("thrusts", 6, d);
    o.thrusts = Thrusts(Eigen::Map<const Thrusts>(u.data()));
  }
  return o;
}

// /controller with type cgmres: defaults Table 5 (solver/solver_settings.hpp).
CgmresSection read_cgmres(ObjectReader& r, double dt, const FailureSection& f) {
  CgmresSection g;
  solver::SolverSettings& v = g.solver;
  read_fields(r, g, fields::kCgmres);
  read_fields(r, v, fields::kSolver);
  const long dim = 3L * v.N * f.rotors.working_count();
  if (v.kmax > dim)
    r.fail("kmax", "expected kmax <= dim U = " + std::to_string(dim) + ", got " + std::to_string(v.kmax));
  if (v.correction_kmax > dim) {
    r.fail("correction_kmax", "expected correction_kmax <= dim U = " + std::to_string(dim) + ", got " +
                                  std::to_string(v.correction_kmax));
  }
  read_fields(r, g.bound_settings, fields::kBoundSettings);
  read_fields(r, g.model_settings, fields::kModelSettings);
  v.dt = dt;
  return g;
}

}  // namespace

ControllerSection read_controller(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f,
                                  const std::filesystem::path& base_dir, ReadForm form) {
  ControllerSection c;
  const bool type_given = r.has("type");
  read_fields(r, c, fields::kController);
  if (c.type == ControllerType::open_loop) {
    c.open_loop = read_open_loop(r, a, f, base_dir, form);
  } else {
    c.cgmres = read_cgmres(r, c.dt, f);
  }
  if (!type_given && c.type == ControllerType::open_loop) {
    // The type was left to its default: a C/GMRES setting here means "type": "cgmres" was forgotten.
    r.finish("of type \"open_loop\"", [](const std::string& key) {
      return fields::is_cgmres_key(key) ? std::string("/controller/type = \"cgmres\"") : std::string();
    });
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
  if (std::abs(qr.norm() - 1.0) > 1e-9)
    r.fail("quaternion_reference", "expected a unit quaternion, norm is " + std::to_string(qr.norm()));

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
          throw InputError(r.file(), path + "/w3bar",
                           "expected a number [rad/s] or \"equilibrium\", got " + describe(*w));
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

sim::ClosedLoopSettings read_simulation(ObjectReader r, RecoveryCriteria& rec,
                                        FailureResponseCriteria& resp) {
  sim::ClosedLoopSettings s;
  read_fields(r, s, fields::kSimulation);
  ObjectReader ir = r.object("integrator");
  read_fields(ir, s.integrator, fields::kIntegrator);
  ir.finish();
  ObjectReader rr = r.object("recovery");
  const bool window_given = rr.has("window");
  rec.window = std::min(rec.window, s.duration);  // the default window fits the run
  read_fields(rr, rec, fields::kRecovery);
  rr.finish();
  if (window_given && rec.window > s.duration)
    rr.fail("window", "expected a window no longer than the duration");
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

void read_nominal_controller(const json& section, const std::string& file, Scenario& s) {
  ObjectReader nr(section, file, "/nominal_controller");
  if (s.controller.type != ControllerType::cgmres)
    nr.fail("cost", "a nominal controller needs /controller/type = \"cgmres\"");
  FailureSection six;  // the nominal controller assumes every rotor works
  s.nominal_cost = read_cost(nr.object("cost"), s.airframe, six);
  require_bound_weights(*s.nominal_cost, six.rotors, s.controller.cgmres, file, "/nominal_controller/cost");
  if (s.nominal_cost->yaw_rate.from_equilibrium) {
    throw InputError(file, "/nominal_controller/cost/yaw_rate_reference/w3bar",
                     "a six-rotor vehicle hovers without spinning (Appendix B has no dynamic equilibrium to "
                     "find); give a number");
  }
  nr.finish();
}

void read_controller_switch(const json& section, const std::string& file, ReadForm form, Scenario& s) {
  ObjectReader wr(section, file, "/controller_switch");
  if (!s.nominal_cost) {
    wr.fail("delay", "a controller switch needs a /nominal_controller to switch from");
  }
  const bool d = wr.has("delay"), t = wr.has("time");
  // A resolved scenario writes the time of a switch given by its delay as well.
  const bool both_resolved = form == ReadForm::resolved && d && t;
  if (d == t && !both_resolved)
    wr.fail(d ? "time" : "delay", "give exactly one of \"delay\" (after the failure) or \"time\" [s]");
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

}  // namespace hexmpc::io::sections
