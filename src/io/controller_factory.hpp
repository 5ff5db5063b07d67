#pragma once
// What a run builds from a validated scenario before it flies: the yaw-rate reference (22), the
// controller (through the registries of sim/registry.hpp), and the warnings of what the scenario
// allows but probably did not mean.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "equilibrium/dynamic_equilibrium.hpp"
#include "io/scenario.hpp"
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

/// The controller a scenario names. Throws InputError when its settings are invalid.
std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw);

/// What a scenario allows but probably did not mean, as documented warnings (configs/README.md,
/// "Warnings"); empty for every shipped config. Today one: a stopped set with no hover, static
/// or spinning, within the thrust bounds (the Appendix B search finds none, e.g. too little
/// thrust for m g). Flying it is a legitimate experiment (how the vehicle falls), so it is no error.
std::vector<std::string> feasibility_warnings(const Scenario& s, const std::optional<equilibrium::Result>& eq);
std::vector<std::string> feasibility_warnings(const Scenario& s);  // solves failure_equilibrium(s) itself

}  // namespace hexmpc::io
