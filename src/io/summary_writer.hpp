#pragma once
// summary.json of one run: its verdict, where it ended, the flight metrics, the judge's checks,
// the controller's report (through the Controller seam's phases and switch event), events of an
// in-flight failure, timing, and the resolved scenario.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/controller_factory.hpp"
#include "io/recovery_judge.hpp"
#include "sim/closed_loop.hpp"
#include "sim/controller.hpp"

namespace hexmpc::io {

/// The p-quantile (0..1) of sorted, non-empty values, interpolated linearly between ranks.
double quantile_of_sorted(const std::vector<double>& sorted, double p);

/// mean, median, p99 and max of per-update times [us].
nlohmann::json timing_statistics(std::vector<double> us);

/// What the summary is made of.
struct RunFacts {
  const RunPlan& plan;  // the warnings, the yaw-rate reference, the judge's and the output's parts
  const sim::RunRecord& record;
  const sim::Controller& controller;
  RunVerdict verdict;
  const nlohmann::json& recovery;  // judge_recovery()
  double wall_s;
  const std::vector<sim::ControllerPhase>& phases;  // controller.phases(), asked once
  const std::vector<double>& update_us;             // update_times(phases)
};

/// Every per-update time of the controller's C/GMRES phases, in flight order [us].
std::vector<double> update_times(const std::vector<sim::ControllerPhase>& phases);
/// The work of each of those updates (ControllerPhase::update_work), in the same order; empty
/// unless every timed phase counts it.
std::vector<std::int32_t> update_work(const std::vector<sim::ControllerPhase>& phases);

/// The summary, without its "trace" section (the run adds it once the trace is committed).
nlohmann::json run_summary(const RunFacts& facts);

}  // namespace hexmpc::io
