#pragma once
// Runs one validated scenario: builds the controller and actuators it names, runs the closed
// loop, judges the outcome, and writes DIR/trace.csv and DIR/summary.json whole (or not at all).
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "io/scenario.hpp"
#include "sim/closed_loop.hpp"

namespace hexmpc::io {

struct RunOptions {
  std::optional<std::filesystem::path> out_dir;  // none: run without writing files
  bool write_trace = true;                       // overridden off by output.trace = false
  const std::atomic<bool>* interrupt = nullptr;
};

struct RunReport {
  sim::RunRecord record;
  std::string status;        // summary status: completed, recovered, not_recovered, diverged, ...
  nlohmann::json summary;
  std::filesystem::path trace_file, summary_file;
  std::vector<double> update_us;  // per-update solve times of a C/GMRES controller [us]
  std::vector<std::string> warnings;  // feasibility_warnings(), also in the summary's "warnings"
};

/// What a scenario allows but probably did not mean, as documented warnings (configs/README.md,
/// "Warnings"); empty for every shipped config. Today one: a stopped set with no hover, static
/// or spinning, within the thrust bounds (the Appendix B search finds none, e.g. too little
/// thrust for m g). Flying it is a legitimate experiment (how the vehicle falls), so it is no error.
std::vector<std::string> feasibility_warnings(const Scenario& s);

/// The yaw-rate reference (22) a run uses: the scenario's w3bar, or the Appendix B solution when
/// it asks for "equilibrium" (then `equilibrium` describes that solution).
struct ResolvedYawRate {
  bool enabled = false;
  double w3bar = 0.0, t_mid = 2.0;
  nlohmann::json equilibrium;  // null unless computed
};
ResolvedYawRate resolve_yaw_rate(const Scenario& s);

/// The controller a scenario names. Throws InputError when its settings are invalid.
std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw);

/// The p-quantile (0..1) of sorted, non-empty values, interpolated linearly between ranks.
double quantile_of_sorted(const std::vector<double>& sorted, double p);

/// mean, median, p99 and max of per-update times [us].
nlohmann::json timing_statistics(std::vector<double> us);

/// Whether the scenario's failure happens in flight (Sec. 5): a failure time > 0 or a switch.
bool has_in_flight_failure(const Scenario& s);

/// The two windows an in-flight failure is judged over: "after_failure" (loss of control within
/// failure_response.loss_window) and "hold" (from the switch, or the failure, for hold_window).
std::vector<sim::WindowMetrics::Spec> failure_windows(const Scenario& s);

/// Judges a finished run against the scenario's recovery criteria: a "recovery" JSON object with
/// each figure, its limit and whether it passed.
nlohmann::json judge_recovery(const Scenario& s, const sim::RunRecord& r, bool& recovered);

/// Runs it. Throws OutputError if the files cannot be written; numerical failures are statuses.
RunReport run_scenario(const Scenario& s, const RunOptions& options);

}  // namespace hexmpc::io
