#pragma once
// The readers and the writer of the scenario's sections, for io/scenario.cpp's parse_scenario:
// the vehicle and its environment (io/scenario_read_vehicle.cpp), the controller, the cost and
// the run (io/scenario_read_control.cpp), and the resolved form (io/scenario_write.cpp).
#include <filesystem>
#include <string>

#include "io/json_reader.hpp"
#include "io/scenario.hpp"

namespace hexmpc::io::sections {

model::AirframeParameters read_airframe(ObjectReader r);
/// The true vehicle: the airframe's fields default to the controller's (/airframe).
sim::PlantSettings read_plant(ObjectReader r, const model::AirframeParameters& model_airframe);
FailureSection read_failure(ObjectReader r, ReadForm form);
/// /failures (issue 27): events in time order, a rotor failing once, at most 3 stopped; a stuck
/// thrust within [0, u_max]. Their times are checked against the duration by parse_scenario.
FailureSection read_failure_events(const json& list, const std::string& file, double u_max);
InitialStateSection read_initial_state(ObjectReader r, ReadForm form);
/// Sec. 5.1. `section` absent or null: the controller sees the true state.
sim::SensorSettings read_sensors(ObjectReader r, const json* section);

ControllerSection read_controller(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f,
                                  const std::filesystem::path& base_dir, ReadForm form);
/// The cost of a controller designed for the rotors of `f` (defaults: Tables 1-3 for its case).
CostSection read_cost(ObjectReader r, const model::AirframeParameters& a, const FailureSection& f);
/// /simulation; fills the recovery and failure-response criteria, `rec` holding the case's defaults.
sim::ClosedLoopSettings read_simulation(ObjectReader r, RecoveryCriteria& rec, FailureResponseCriteria& resp);
/// Issue 4's recovery thresholds for a paper case (0: any other rotor set).
RecoveryCriteria default_recovery(int paper_case);
/// /nominal_controller (Sec. 5), after /controller, /failure and /cost: s.nominal_cost.
void read_nominal_controller(const json& section, const std::string& file, Scenario& s);
/// /controller_switch (Sec. 5 FTO), after /nominal_controller and /simulation: s.controller_switch.
void read_controller_switch(const json& section, const std::string& file, ReadForm form, Scenario& s);

/// /detector (issue 27), after /sensors and /controller_switch: s.detector.
void read_detector(const json& section, const std::string& file, Scenario& s);

/// Every resolved value (Scenario::resolved), which ReadForm::resolved reads back.
json resolved_json(const Scenario& s);

}  // namespace hexmpc::io::sections
