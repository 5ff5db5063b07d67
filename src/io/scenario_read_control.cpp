// The readers of the controller, the cost and the run: /controller, /cost, /nominal_controller,
// /controller_switch and /simulation (io/scenario_sections.hpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "io/controller_methods.hpp"
#include "io/paper_tables.hpp"
#include "io/scenario_fields.hpp"
#include "io/scenario_sections.hpp"
#include "model/errors.hpp"

namespace hexmpc::io::sections {

ControllerSection read_controller(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f,
                                  const std::filesystem::path& base_dir, ReadForm form) {
  ControllerSection c;
  const bool type_given = r.has("type");
  read_fields(r, c, fields::kController);
  const ControllerMethod& method = controller_method(c.type);
  method.read(r, ControllerReadContext{a, f.rotors, base_dir, form}, c);
  if (!type_given) {
    // The type was left to its default: another method's setting here means its "type" was forgotten.
    r.finish("of type \"" + std::string(name_of(kControllerTypeNames, c.type)) + "\"",
             [&](const std::string& key) {
               for (const auto other : kControllerMethods) {
                 if (other().type != c.type && other().owns_key(key))
                   return "/controller/type = \"" + std::string(name_of(kControllerTypeNames, other().type)) +
                          "\"";
               }
               return std::string();
             });
  }
  r.finish();
  return c;
}

CostSection read_cost(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f) {
  CostSection c;
  // Tables 1-3 of the case, or of the case the set is an image of (io/paper_tables.hpp).
  const SetDesign sd = set_design(f.rotors, a.mass, a.gravity);
  const PaperCaseDesign& d = sd.design;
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

  // Eq. (22). Default: the paper's -11.2 rad/s for case 4; the Appendix B solution for 6 and 7; for an
  // image of one of them, the case's value, negated when the image is a mirror one (rotor_symmetry.hpp).
  YawRateReference& y = c.yaw_rate;
  const int design_case = sd.symmetry.paper_case;
  const double sign = sd.symmetry.yaw_reversed ? -1.0 : 1.0;
  y.enabled = d.spinning;
  y.from_equilibrium = y.enabled && design_case != 4;
  y.w3bar = design_case == 4 ? sign * kPaperCase4YawRate : 0.0;
  if (y.from_equilibrium && sd.image) {
    y.equilibrium_of_case = design_case;
    y.reversed = sd.symmetry.yaw_reversed;
  }
  if (const json* v = r.get("yaw_rate_reference")) {
    const std::string path = r.child_path("yaw_rate_reference");
    if (v->is_null()) {
      y.enabled = false;
    } else {
      ObjectReader yr(*v, r.file(), path);
      y.enabled = true;
      if (const json* w = yr.get("w3bar")) {
        y.equilibrium_of_case = 0;  // a w3bar given is of the set itself
        y.reversed = false;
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
  const ControllerMethod& method = controller_method(s.controller.type);
  if (!method.flies_nominal) {
    std::string types;  // the methods that can
    for (const auto m : kControllerMethods) {
      if (!m().flies_nominal) continue;
      if (!types.empty()) types += " or ";
      types += "\"" + std::string(name_of(kControllerTypeNames, m().type)) + "\"";
    }
    nr.fail("cost", "a nominal controller needs /controller/type = " + types);
  }
  FailureSection six;  // the nominal controller assumes every rotor works
  s.nominal_cost = read_cost(nr.object("cost"), s.airframe, six);
  method.check_cost(s.controller, *s.nominal_cost, six.rotors, file, "/nominal_controller/cost");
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

void read_detector(const json& section, const std::string& file, Scenario& s) {
  ObjectReader r(section, file, "/detector");
  DetectorSection& d = s.detector;
  d.enabled = true;
  d.type = r.named("type", DetectorType::wrench, kDetectorTypeNames);
  if (d.type == DetectorType::esc) {  // a key of the wrench detector's alone is an error (finish)
    read_fields(r, d.esc, fields::kEscDetectorShared);
    read_fields(r, d.esc, fields::kEscDetector);
  } else {
    read_fields(r, d.wrench, fields::kWrenchDetector);
  }
  d.alpha = r.positive("alpha", s.controller.cgmres.solver.alpha);
  r.finish(std::string("of type \"") + std::string(name_of(kDetectorTypeNames, d.type)) + "\"",
           [](const std::string& key) -> std::string {
             if (has_field(fields::kEscDetector, key)) return "/detector/type = \"esc\"";
             if (has_field(fields::kWrenchDetector, key)) return "/detector/type = \"wrench\"";
             return "";
           });
  try {
    if (d.type == DetectorType::esc)
      sim::validate(d.esc);
    else
      sim::validate(d.wrench);
  } catch (const ParameterError& e) {
    throw InputError(file, "/detector" + e.field(), e.what());
  }
  if (d.type == DetectorType::esc && !s.simulation.sensors.has_esc) {
    throw InputError(file, "/detector",
                     "the ESC detector compares each rotor's speed with its command: it needs "
                     "/sensors/esc (e.g. {\"rate\": 0}: a reading at every control sample, as it needs)");
  }
  if (d.type == DetectorType::wrench && !s.simulation.sensors.has_accelerometer) {
    throw InputError(file, "/detector",
                     "the wrench detector compares the thrust with the specific force: it needs "
                     "/sensors/accelerometer (e.g. {\"rate\": 700})");
  }
  if (s.controller_switch.enabled) {
    throw InputError(
        file, "/controller_switch",
        "with a /detector the detection decides the switch: give /controller_switch or /detector, "
        "not both");
  }
}

}  // namespace hexmpc::io::sections
