#pragma once
// The first stage of a run, resolve -> build -> fly -> judge -> write: a validated scenario is
// resolved once into a plan (the Appendix B equilibrium, the yaw-rate reference (22), the warnings
// of what the scenario allows but probably did not mean, the controllers' specifications, the
// plant, the actuators and the loop), from which the later stages build and fly without reading
// the scenario again. `hexmpc run`, a sweep's runs and the Python module's Controller and Plant
// are built from the same plan.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "equilibrium/dynamic_equilibrium.hpp"
#include "io/controller_methods.hpp"
#include "io/recovery_judge.hpp"
#include "io/scenario.hpp"
#include "sim/actuators.hpp"
#include "sim/closed_loop.hpp"
#include "sim/controller.hpp"

namespace hexmpc::io {

/// The yaw-rate reference (22) a run uses: the scenario's w3bar, or the Appendix B solution when
/// it asks for "equilibrium" (then `equilibrium` describes that solution).
struct ResolvedYawRate {
  bool enabled = false;
  double w3bar = 0.0, t_mid = 2.0;
  nlohmann::json equilibrium;  // null unless computed
};
/// The Appendix B solution for the scenario's stopped rotors, solved once per run: none when all
/// six work (a level hover always exists).
std::optional<equilibrium::Result> failure_equilibrium(const Scenario& s);

/// `eq`: failure_equilibrium(s), used when the reference asks for "equilibrium".
ResolvedYawRate resolve_yaw_rate(const Scenario& s, const std::optional<equilibrium::Result>& eq);

/// The controllers a scenario names, with the yaw-rate reference `yaw` (a default one will do
/// for what does not depend on it: the trace columns and the memory).
ControllerPlan plan_controllers(const Scenario& s, const ResolvedYawRate& yaw);

/// build_controller(plan_controllers(s, yaw)). Throws InputError when its settings are invalid.
std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw);

/// The true rotors' saturation and failure (sim::Actuators' arguments).
struct ActuatorSpec {
  std::vector<sim::FailureEvent> failures;  // in time order
  double u_min = 0.0, u_max = 0.0;          // the plant's range [N]
  sim::StoppedThrust stopped = sim::StoppedThrust::zero;
  double settle_time = 0.0;  // saturation counted after it separately [s]
};

/// What the controllers fly: the true vehicle, its actuators, the loop and where it starts.
struct VehiclePlan {
  sim::PlantSettings plant;
  ActuatorSpec actuators;
  sim::ClosedLoopSettings loop;  // with the in-flight failure's windows
  sim::FlightMetrics::Reference reference;
  PlantState x0;
};

/// What the summary records of the scenario and how the outputs are written (stage 5): the
/// in-flight failure and the switch of its events, the plant's flags, the echo of every resolved
/// value (Scenario::resolved) and the output options.
struct OutputPlan {
  FailureSection failure;
  ControllerSwitch controller_switch;
  bool plant_given = false;
  OutputSection options;    // /output: the trace and its decimation
  nlohmann::json scenario;  // Scenario::resolved
  std::string scenario_file;
};

/// Everything a run builds, flies, judges and writes from, resolved once.
struct RunPlan {
  std::vector<std::string> warnings;  // feasibility_warnings
  ResolvedYawRate yaw;
  ControllerPlan controller;
  VehiclePlan vehicle;
  JudgePlan judge;
  OutputPlan output;
};

/// Stage 1: resolves the scenario (one Appendix B solve). Throws InputError as make_controller.
RunPlan resolve_run(const Scenario& s);
/// Its vehicle part alone (no solve; the Python module's Plant).
VehiclePlan resolve_vehicle(const Scenario& s);

/// The actuators of a plan (stage 2, with build_controller).
sim::Actuators build_actuators(const ActuatorSpec& spec);

/// The trace columns a run of these specifications writes (sim::trace_schema of what it builds).
sim::TraceSchema trace_schema(const ControllerPlan& controller, const sim::ClosedLoopSettings& loop,
                              const sim::PlantSettings& plant);

/// What a scenario allows but probably did not mean, as documented warnings (configs/README.md,
/// "Warnings"); empty for every shipped config. Today one: a stopped set with no hover, static
/// or spinning, within the thrust bounds (the Appendix B search finds none, e.g. too little
/// thrust for m g). Flying it is a legitimate experiment (how the vehicle falls), so it is no error.
std::vector<std::string> feasibility_warnings(const Scenario& s,
                                              const std::optional<equilibrium::Result>& eq);
std::vector<std::string> feasibility_warnings(const Scenario& s);  // solves failure_equilibrium(s) itself

}  // namespace hexmpc::io
