// The resolved form of a scenario (Scenario::resolved): every value after the defaults, written
// through the same field lists that read it (io/scenario_sections.hpp).
#include <cmath>
#include <vector>

#include "io/controller_methods.hpp"
#include "io/scenario_fields.hpp"
#include "io/scenario_sections.hpp"

namespace hexmpc::io::sections {

namespace {

json inertia_json(const Mat3& I) {
  json j = json::array();
  for (int i = 0; i < 3; ++i) j.push_back({I(i, 0), I(i, 1), I(i, 2)});
  return j;
}

json plant_json(const sim::PlantSettings& p) {
  json j = json::object();
  write_fields(j, p.airframe, fields::kAirframe);
  j["inertia"] = inertia_json(p.airframe.inertia);
  write_fields(j, p, fields::kPlant);
  write_fields(j, p.rotors, fields::kRotorDynamics);
  j["disturbance"] = json::object();
  write_fields(j["disturbance"], p.disturbance, fields::kDisturbance);
  return j;
}

json failure_json(const FailureSection& f) {
  json j = {{"stopped_rotors", f.rotors.stopped_rotors()}, {"working_rotors", f.rotors.working_rotors()}};
  write_fields(j, f, fields::kFailure);
  if (f.paper_case) j["case"] = f.paper_case;
  return j;
}

json failure_events_json(const FailureSection& f) {
  json list = json::array();
  for (const auto& e : f.events) {
    json j = {{"time", e.time}, {"rotors", e.rotors}, {"kind", name_of(sim::kFailureKindNames, e.kind)}};
    if (e.kind == sim::FailureKind::efficiency) j["efficiency"] = e.efficiency;
    if (e.kind == sim::FailureKind::stuck) j["thrust"] = e.thrust;
    list.push_back(j);
  }
  return list;
}

json initial_state_json(const InitialStateSection& s) {
  const auto& x = s.x;
  return {{"position", {x[0], x[1], x[2]}},
          {"velocity", {x[3], x[4], x[5]}},
          {"angular_velocity", {x[6], x[7], x[8]}},
          {"quaternion", {x[9], x[10], x[11], x[12]}},
          {"given_quaternion_norm", s.given_quaternion_norm},
          {"quaternion_normalised", s.quaternion_normalised}};
}

json controller_json(const ControllerSection& c) {
  json j = json::object();
  write_fields(j, c, fields::kController);
  controller_method(c.type).write(c, j);
  return j;
}

json cost_json(const CostSection& k) {
  json j = json::object();
  write_fields(j, k, fields::kCost);
  write_fields(j, k, fields::kTerminalCost);
  if (k.yaw_rate.enabled) {
    j["yaw_rate_reference"] = {{"t_mid", k.yaw_rate.t_mid}};
    // The default of an image of case 6 or 7 is written without w3bar: re-read, it is the same default.
    if (k.yaw_rate.equilibrium_of_case == 0) {
      if (k.yaw_rate.from_equilibrium)
        j["yaw_rate_reference"]["w3bar"] = "equilibrium";
      else
        j["yaw_rate_reference"]["w3bar"] = k.yaw_rate.w3bar;
    }
  } else {
    j["yaw_rate_reference"] = nullptr;
  }
  return j;
}

json simulation_json(const Scenario& s) {
  json j = json::object();
  write_fields(j, s.simulation, fields::kSimulation);
  j["integrator"] = json::object();
  write_fields(j["integrator"], s.simulation.integrator, fields::kIntegrator);
  j["recovery"] = json::object();
  write_fields(j["recovery"], s.recovery, fields::kRecovery);
  if (s.failure.time > 0.0 || s.controller_switch.enabled) {
    j["failure_response"] = json::object();
    write_fields(j["failure_response"], s.failure_response, fields::kFailureResponse);
  }
  return j;
}

json channel_json(const sim::SensorChannel& c) {
  json j = json::object();
  write_fields(j, c, fields::kSensorChannel);
  if (c.limited()) {  // (attitude and body rates only)
    write_fields(j, c, fields::kSensorBias);
    if (std::isfinite(c.saturation)) j["saturation"] = c.saturation;
  }
  return j;
}

json sensors_json(const sim::SensorSettings& n) {
  if (n.ideal) return nullptr;
  json j = {{"position", channel_json(n.position)},
            {"velocity", json::object()},
            {"attitude", channel_json(n.attitude)},
            {"body_rates", channel_json(n.body_rates)}};
  write_fields(j["velocity"], n, fields::kSensorVelocity);
  if (n.has_accelerometer) j["accelerometer"] = channel_json(n.accelerometer);
  if (n.has_esc) {
    j["esc"] = channel_json(n.esc);
    write_fields(j["esc"], n, fields::kEscTelemetry);
  }
  write_fields(j, n, fields::kSensors);
  return j;
}

}  // namespace

json resolved_json(const Scenario& s) {
  json j;
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["airframe"] = json::object();
  write_fields(j["airframe"], s.airframe, fields::kAirframe);
  j["airframe"]["inertia"] = inertia_json(s.airframe.inertia);
  if (s.plant_given) j["plant"] = plant_json(s.plant);
  if (s.failure.from_events)
    j["failures"] = failure_events_json(s.failure);
  else
    j["failure"] = failure_json(s.failure);
  j["initial_state"] = initial_state_json(s.initial_state);
  j["controller"] = controller_json(s.controller);
  j["cost"] = cost_json(s.cost);
  if (s.nominal_cost) j["nominal_controller"] = {{"cost", cost_json(*s.nominal_cost)}};
  if (s.controller_switch.enabled) {
    j["controller_switch"] = {{"time", s.controller_switch.time}, {"alpha", s.controller_switch.alpha}};
    if (s.controller_switch.by_delay) j["controller_switch"]["delay"] = s.controller_switch.delay;
  }
  j["simulation"] = simulation_json(s);
  j["sensors"] = sensors_json(s.simulation.sensors);
  if (s.detector.enabled) {
    j["detector"] = {{"type", name_of(kDetectorTypeNames, s.detector.type)}};
    if (s.detector.type == DetectorType::esc) {
      write_fields(j["detector"], s.detector.esc, fields::kEscDetectorShared);
      write_fields(j["detector"], s.detector.esc, fields::kEscDetector);
    } else {
      write_fields(j["detector"], s.detector.wrench, fields::kWrenchDetector);
    }
    j["detector"]["alpha"] = s.detector.alpha;
  }
  j["output"] = json::object();
  write_fields(j["output"], s.output, fields::kOutput);
  return j;
}

}  // namespace hexmpc::io::sections
