#include "io/scenario.hpp"

#include "io/controller_methods.hpp"
#include "io/json_reader.hpp"
#include "io/paper_tables.hpp"
#include "io/scenario_fields.hpp"
#include "io/scenario_sections.hpp"

namespace hexmpc::io {

using namespace sections;

model::AirframeParameters parse_airframe(const json& object, const std::string& file,
                                         const std::string& path) {
  return read_airframe(ObjectReader(object, file, path));
}

Scenario parse_scenario(const json& doc, const std::string& file, const std::filesystem::path& base_dir,
                        ReadForm form) {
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
  if (const json* events = top.get("failures"); events && !events->is_null()) {
    if (const json* one = top.get("failure"); one && !one->is_null())
      top.fail("failures", "give either \"failure\" (one set of rotors) or \"failures\" (events), not both");
    s.failure = read_failure_events(*events, file, s.plant.airframe.u_max);
  } else {
    s.failure = read_failure(top.object("failure"), form);
  }
  s.initial_state = read_initial_state(top.object("initial_state"), form);
  s.controller = read_controller(top.object("controller"), s.airframe, s.failure, base_dir, form);
  s.cost = read_cost(top.object("cost"), s.airframe, s.failure);
  controller_method(s.controller.type).check_cost(s.controller, s.cost, s.failure.rotors, file, "/cost");
  // The thresholds of the case the set is (an image of): io/paper_tables.hpp's set_design.
  s.recovery =
      default_recovery(set_design(s.failure.rotors, s.airframe.mass, s.airframe.gravity).symmetry.paper_case);
  s.simulation = read_simulation(top.object("simulation"), s.recovery, s.failure_response);
  s.simulation.dt = s.controller.dt;
  if (s.controller.dt > s.simulation.duration) {
    throw InputError(file, "/controller/dt", "expected a sample period no longer than the duration");
  }
  for (std::size_t k = 0; s.failure.from_events && k < s.failure.events.size(); ++k) {
    if (s.failure.events[k].time >= s.simulation.duration) {
      throw InputError(file, "/failures/" + std::to_string(k) + "/time",
                       "expected a time before the end of the run (/simulation/duration " +
                           json(s.simulation.duration).dump() + " s), got " +
                           json(s.failure.events[k].time).dump());
    }
  }
  if (s.failure.time >= s.simulation.duration) {
    throw InputError(file, "/failure/time",
                     "expected a failure time before the end of the run (duration " +
                         std::to_string(s.simulation.duration) + " s)");
  }
  // Sec. 5: a six-rotor controller flying first, and the switch to the failure's controller.
  if (const json* n = top.get("nominal_controller"); n && !n->is_null()) read_nominal_controller(*n, file, s);
  if (const json* w = top.get("controller_switch"); w && !w->is_null())
    read_controller_switch(*w, file, form, s);
  s.simulation.sensors = read_sensors(top.object("sensors"), top.get("sensors"));
  if (const json* d = top.get("detector"); d && !d->is_null()) read_detector(*d, file, s);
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
