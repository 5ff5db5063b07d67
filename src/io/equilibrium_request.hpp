#pragma once
// `hexmpc equilibrium` and hexmpc.equilibrium() in Python: which stopped rotors, which airframe and
// which thrust bounds to solve Appendix B for, validated; the solution; and its JSON report.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "equilibrium/dynamic_equilibrium.hpp"
#include "model/airframe.hpp"
#include "model/rotors.hpp"

namespace hexmpc::io {

/// How messages name the request's options: the CLI's by default, the Python keywords there.
struct EquilibriumOptionNames {
  std::string failure_case = "--case", stopped = "--stopped", u_max = "--u-max", drag = "--drag", starts = "--starts";
  std::string give_one_of = "--case N or --stopped LIST";
};

/// What was asked. Errors name the option (`names`).
struct EquilibriumRequest {
  EquilibriumOptionNames names;
  std::optional<int> failure_case;          // --case 0..7
  std::optional<std::vector<int>> stopped;  // --stopped 1,6 (empty: none)
  std::string airframe_file;                // --airframe FILE (JSON object with /airframe's keys)
  std::optional<nlohmann::json> airframe;   // the same object in memory (Python), named "<airframe>"
  std::optional<double> u_max;              // --u-max
  std::string drag = "omega3";              // --drag omega3 | psidot
  int starts = equilibrium::Settings{}.starts;
};

struct EquilibriumReport {
  model::RotorFailure failure;
  model::AirframeParameters airframe;  // validated
  equilibrium::Settings settings;
  std::string u_max_source;  // where u_max came from
  equilibrium::Result result;
};

/// Validates the request and solves it. Throws InputError naming the option or the file and its
/// JSON path. A search that finds no equilibrium is a result (status), not an error.
EquilibriumReport solve_equilibrium(const EquilibriumRequest& request);

/// The --json report (docs: README "hexmpc equilibrium").
nlohmann::json to_json(const EquilibriumReport& report);

/// "--stopped LIST": comma-separated rotor numbers, or "none". Throws InputError.
std::vector<int> parse_rotor_list(const std::string& text);

}  // namespace hexmpc::io
