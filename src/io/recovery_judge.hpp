#pragma once
// The verdict on a finished run: did the vehicle recover, by the scenario's criteria (issue 4's
// thresholds, Sec. 5's hold after an in-flight failure)?
#include <nlohmann/json.hpp>
#include <vector>

#include "io/scenario.hpp"
#include "model/named_enum.hpp"
#include "sim/closed_loop.hpp"

namespace hexmpc::io {

/// A run's status, as the summary and a sweep's results.csv name it. The closed loop's outcome
/// (sim::RunStatus) judged: a completed C/GMRES run is recovered or not_recovered, a completed
/// open-loop run completed. The last three are a sweep's: a run that could not be set up.
enum class RunVerdict {
  completed,
  recovered,
  not_recovered,
  diverged,
  singular,
  integrator_failed,
  interrupted,
  input_error,
  output_error,
  error,
};
inline constexpr NameTable<RunVerdict, 10> kRunVerdictNames{
    {{RunVerdict::completed, "completed"},
     {RunVerdict::recovered, "recovered"},
     {RunVerdict::not_recovered, "not_recovered"},
     {RunVerdict::diverged, "diverged"},
     {RunVerdict::singular, "singular"},
     {RunVerdict::integrator_failed, "integrator_failed"},
     {RunVerdict::interrupted, "interrupted"},
     {RunVerdict::input_error, "input_error"},
     {RunVerdict::output_error, "output_error"},
     {RunVerdict::error, "error"}}};
inline std::string_view to_string(RunVerdict v) { return name_of(kRunVerdictNames, v); }

/// Neither completed nor recovered.
inline bool is_failure(RunVerdict v) { return v != RunVerdict::completed && v != RunVerdict::recovered; }

/// Whether the scenario's failure happens in flight (Sec. 5): a failure time > 0 or a switch.
bool has_in_flight_failure(const Scenario& s);

/// How a finished run is judged (stage 4 of a run), resolved from the scenario once.
struct JudgePlan {
  RecoveryCriteria recovery;
  FailureResponseCriteria failure_response;
  bool in_flight = false;  // has_in_flight_failure: the hold after the switch is judged too
  double dt = 1e-3;        // the control sample: a window is complete when it holds all its samples
  bool judged = true;      // the method's (ControllerMethod::judged): recovered or not, else completed
};
JudgePlan judge_plan(const Scenario& s);

/// The two windows an in-flight failure is judged over: "after_failure" (loss of control within
/// failure_response.loss_window) and "hold" (from the switch, or the failure, for hold_window).
std::vector<sim::WindowMetrics::Spec> failure_windows(const Scenario& s);

/// Judges a finished run against the plan's recovery criteria: a "recovery" JSON object with
/// each figure, its limit and whether it passed.
nlohmann::json judge_recovery(const JudgePlan& plan, const sim::RunRecord& r, bool& recovered);

/// The run's verdict from its outcome and the judge's `recovered`.
RunVerdict verdict(const JudgePlan& plan, const sim::RunRecord& r, bool recovered);

}  // namespace hexmpc::io
