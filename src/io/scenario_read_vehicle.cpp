// The readers of the vehicle and its environment: /airframe, /plant, /failure, /initial_state and
// /sensors (io/scenario_sections.hpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "io/scenario_fields.hpp"
#include "io/scenario_sections.hpp"
#include "model/errors.hpp"

namespace hexmpc::io::sections {

namespace {

// The inertia of an airframe object, as a 3x3 array or {Ixx, Iyy, Izz, Ixy, Iyz, Izx}.
void read_inertia(ObjectReader& r, model::AirframeParameters& p) {
  const json* I = r.get("inertia");
  if (!I) return;
  const std::string path = r.child_path("inertia");
  if (I->is_object()) {
    ObjectReader ir(*I, r.file(), path);
    const Mat3 d = p.inertia;
    const double Ixx = ir.number("Ixx", d(0, 0)), Iyy = ir.number("Iyy", d(1, 1)),
                 Izz = ir.number("Izz", d(2, 2));
    const double Ixy = ir.number("Ixy", d(0, 1)), Iyz = ir.number("Iyz", d(1, 2)),
                 Izx = ir.number("Izx", d(0, 2));
    ir.finish();
    p.inertia << Ixx, Ixy, Izx, Ixy, Iyy, Iyz, Izx, Iyz, Izz;
  } else if (I->is_array() && I->size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const json& row = (*I)[static_cast<std::size_t>(i)];
      const std::string rp = path + "/" + std::to_string(i);
      if (!row.is_array() || row.size() != 3)
        throw InputError(r.file(), rp, "expected 3 numbers, got " + describe(row));
      for (int k = 0; k < 3; ++k)
        p.inertia(i, k) =
            finite_number(row[static_cast<std::size_t>(k)], r.file(), rp + "/" + std::to_string(k));
    }
  } else {
    throw InputError(
        r.file(), path,
        "expected a 3x3 array of numbers or an object {Ixx, Iyy, Izz, Ixy, Iyz, Izx}, got " + describe(*I));
  }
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

// A list of distinct rotor numbers 1..6 at `key` (required when `required`).
std::vector<int> read_rotor_list(ObjectReader& r, const std::string& key, bool required = false) {
  const json* s = r.get(key);
  if (!s && required) r.fail(key, "expected a list of rotor numbers 1..6");
  if (!s) return {};
  if (!s->is_array()) r.fail(key, "expected a list of rotor numbers 1..6, got " + describe(*s));
  std::vector<int> rotors;
  for (std::size_t i = 0; i < s->size(); ++i) {
    const json& v = (*s)[i];
    const std::string p = r.child_path(key) + "/" + std::to_string(i);
    if (!v.is_number_integer() && !v.is_number_unsigned())
      throw InputError(r.file(), p, "expected a rotor number 1..6, got " + describe(v));
    rotors.push_back(v.get<int>());
  }
  try {
    (void)model::RotorFailure::stopped(rotors);  // 1..6, none twice
  } catch (const ParameterError& e) {
    throw InputError(r.file(), r.child_path(key) + e.field(), e.what());
  }
  return rotors;
}

void check_stopped_count(const ObjectReader& r, const std::string& key, const model::RotorFailure& rotors) {
  if (const int n = 6 - rotors.working_count(); n > kMaxStoppedRotors) {
    r.fail(key, "expected at most " + std::to_string(kMaxStoppedRotors) +
                    " stopped rotors (the paper's failure cases stop 1 to 3, Sec. 2.2; the controllers "
                    "are built and tested for those), got " +
                    std::to_string(n) + ": " + rotors.describe() +
                    ". `hexmpc equilibrium --stopped` tells whether any "
                    "hover exists for a larger set");
  }
}

}  // namespace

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
  if (c && s && form == ReadForm::file)
    r.fail("stopped_rotors", "give either \"case\" or \"stopped_rotors\", not both");
  if (c && s) {  // a resolved scenario names both: they must agree
    const int k = static_cast<int>(r.integer("case", 0, 1, 7));
    if (!s->is_array() || s->get<std::vector<int>>() != model::paper_case_stopped_rotors(k)) {
      r.fail("stopped_rotors",
             "expected the stopped rotors of case " + std::to_string(k) + ", got " + s->dump());
    }
    f.paper_case = k;
    f.rotors = model::RotorFailure::paper_case(k);
  } else if (c) {
    f.paper_case = static_cast<int>(r.integer("case", 0, 1, 7));
    f.rotors = model::RotorFailure::paper_case(f.paper_case);
  } else if (s) {
    if (!s->is_array())
      r.fail("stopped_rotors", "expected a list of rotor numbers 1..6, got " + describe(*s));
    f.rotors = model::RotorFailure::stopped(read_rotor_list(r, "stopped_rotors"));
  }
  check_stopped_count(r, "stopped_rotors", f.rotors);
  read_fields(r, f, fields::kFailure);
  if (f.rotors.working_count() < kRotorCount)
    f.events = {sim::FailureEvent{f.time, f.rotors.stopped_rotors(), sim::FailureKind::stop, 0.0, 0.0}};
  if (form == ReadForm::resolved) {  // the echo of the rotors not stopped must agree
    const json* w = r.get("working_rotors");
    if (w && (!w->is_array() || w->get<std::vector<int>>() != f.rotors.working_rotors())) {
      r.fail("working_rotors", "expected the rotors not stopped, " + json(f.rotors.working_rotors()).dump() +
                                   ", got " + w->dump());
    }
  }
  r.finish();
  return f;
}

FailureSection read_failure_events(const json& list, const std::string& file, double u_max) {
  const std::string path = "/failures";
  if (!list.is_array() || list.empty())
    throw InputError(file, path, "expected a non-empty list of failure events, got " + describe(list));
  FailureSection f;
  f.from_events = true;
  std::vector<int> seen;
  for (std::size_t k = 0; k < list.size(); ++k) {
    ObjectReader r(list[k], file, path + "/" + std::to_string(k));
    sim::FailureEvent e;
    if (!r.has("time")) r.fail("time", "expected the event's time [s], a number >= 0");
    e.time = r.non_negative("time", 0.0);  // before the end of the run: checked by parse_scenario
    if (k > 0 && e.time < f.events.back().time) {
      r.fail("time", "expected the events in time order: " + json(e.time).dump() + " s comes before the " +
                         json(f.events.back().time).dump() + " s of /failures/" + std::to_string(k - 1));
    }
    e.rotors = read_rotor_list(r, "rotors", true);
    if (e.rotors.empty()) r.fail("rotors", "expected at least one rotor");
    for (int rotor : e.rotors) {
      if (std::find(seen.begin(), seen.end(), rotor) != seen.end()) {
        r.fail("rotors", "rotor " + std::to_string(rotor) +
                             " fails in an earlier event already (a rotor fails once: give its final "
                             "condition in one event)");
      }
      seen.push_back(rotor);
    }
    e.kind = r.named("kind", sim::FailureKind::stop, sim::kFailureKindNames);
    if (e.kind == sim::FailureKind::efficiency) {
      if (!r.has("efficiency"))
        r.fail("efficiency", "expected the fraction of its command the rotor still gives, in [0, 1)");
      e.efficiency = r.number("efficiency", 0.0);
      if (!(e.efficiency >= 0.0 && e.efficiency < 1.0)) {
        r.fail("efficiency",
               "expected a number in [0, 1) (1 is a working rotor), got " + json(e.efficiency).dump());
      }
    } else if (r.has("efficiency")) {
      r.fail("efficiency", "only an event of kind \"efficiency\" takes an efficiency");
    }
    if (e.kind == sim::FailureKind::stuck) {
      if (!r.has("thrust")) r.fail("thrust", "expected the thrust the rotor is stuck at [N]");
      e.thrust = r.number("thrust", 0.0);
      if (!(e.thrust >= 0.0 && e.thrust <= u_max)) {
        r.fail("thrust", "expected a thrust in [0, " + json(u_max).dump() + "] N (the plant's u_max), got " +
                             json(e.thrust).dump());
      }
    } else if (r.has("thrust")) {
      r.fail("thrust", "only an event of kind \"stuck\" takes a thrust");
    }
    r.finish();
    f.events.push_back(e);
    check_stopped_count(r, "rotors", sim::stopped_by(f.events));
  }
  f.rotors = sim::stopped_by(f.events);
  f.paper_case = f.rotors.matching_paper_case();
  f.time = f.events.front().time;
  return f;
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
    if (std::abs(s.given_quaternion_norm - 1.0) > 1e-12)
      r.fail("quaternion", "expected a unit quaternion in a resolved scenario");
    s.given_quaternion_norm = r.positive("given_quaternion_norm", 1.0);
    s.quaternion_normalised = r.boolean("quaternion_normalised", false);
  }
  s.x << p[0], p[1], p[2], v[0], v[1], v[2], w[0], w[1], w[2], q[0], q[1], q[2], q[3];
  r.finish();
  return s;
}

sim::SensorSettings read_sensors(ObjectReader r, const json* section) {
  sim::SensorSettings s;
  if (!section || section->is_null()) {
    r.finish();
    return s;
  }
  s.ideal = false;
  s.position = read_channel(r.object("position"), false);
  ObjectReader v = r.object("velocity");
  read_fields(v, s, fields::kSensorVelocity);
  if (s.velocity == sim::VelocitySource::position_difference && s.velocity_noise_std > 0.0) {
    v.fail("noise_std",
           "a differenced velocity carries the position noise; set /sensors/position/noise_std instead");
  }
  v.finish();
  s.attitude = read_channel(r.object("attitude"), true);
  s.body_rates = read_channel(r.object("body_rates"), true);
  if (const json* a = r.get("accelerometer"); a && !a->is_null()) {
    s.has_accelerometer = true;
    s.accelerometer = read_channel(ObjectReader(*a, r.file(), r.child_path("accelerometer")), true);
  }
  if (const json* e = r.get("esc"); e && !e->is_null()) {
    s.has_esc = true;
    ObjectReader er(*e, r.file(), r.child_path("esc"));
    read_fields(er, s.esc, fields::kSensorChannel);
    read_fields(er, s, fields::kEscTelemetry);
    er.finish();
  }
  read_fields(r, s, fields::kSensors);
  r.finish();
  return s;
}

}  // namespace hexmpc::io::sections
