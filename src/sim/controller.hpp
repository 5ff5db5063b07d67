#pragma once
// The controller seam: once per sample, thrusts = controller.control(t, measured_state). The
// closed loop does not know what is behind it; a controller switch is one controller replacing
// another.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "model/quaternion_model.hpp"
#include "sim/trace_schema.hpp"

namespace hexmpc::sim {

/// One figure of a method's report: its name, a '/'-separated path inside the controller's
/// summary object ("safeguard/threshold"); its unit ("" for a count, a flag or a pure number);
/// and its value (null: not defined in this run, e.g. the time of a first restart that never came).
using ReportValue = std::variant<std::nullptr_t, bool, long, double, std::string>;
struct ReportEntry {
  std::string name;
  std::string unit;
  ReportValue value;
};
using Report = std::vector<ReportEntry>;

/// What a controller reports of itself for the summary: one phase per controller that flew (two
/// across a controller switch), each over [from, to) of the run.
struct ControllerPhase {
  std::string name;
  Report figures;                                  // the method's own figures (none for open loop)
  const std::vector<double>* update_us = nullptr;  // the time of each timed update [us], if timed
  std::optional<double> from;                      // none: the run ended before this phase began
  std::optional<double> to;                        // none: it flew to the end of the run
  /// The work of each timed update in the method's own unit (C/GMRES: evaluations of F (13)),
  /// beside update_us; null when the method does not count it.
  const std::vector<std::int32_t>* update_work = nullptr;
  /// Figures read off the clock, which differ between runs of the same input (the summary puts
  /// them under "timing", apart from the figures above).
  Report timing;
};

/// A controller switch in flight (Sec. 5): when it happened and the commands around it.
struct SwitchEvent {
  bool switched = false;
  double switched_at = 0.0;                  // the sample the second controller took over at [s]
  Thrusts command_before = Thrusts::Zero();  // the last sample before it (first controller)
  Thrusts command_after = Thrusts::Zero();   // the first sample after it (second controller)
};

enum class ControllerStatus { ok, diverged, singular };

struct ControlOutput {
  Thrusts thrusts = Thrusts::Zero();  // commanded thrusts of all six rotors [N]
  ControllerStatus status = ControllerStatus::ok;
  std::string message;  // why, when status is not ok
};

class FailureDetector;  // sim/failure_detector.hpp

class Controller {
 public:
  using State = model::QuaternionModel::State;
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// The command for the sample starting at t, from the measured (quaternion) state.
  virtual ControlOutput control(double t, const State& measured) = 0;
  /// The controller's own trace columns (its per-sample report: e.g. dummy inputs, opt_error,
  /// update_us), fixed for the run.
  virtual TraceSchema trace_columns() const { return {}; }
  /// Their values for the last control() call, in that order.
  virtual void trace_values(RowCursor& /*out*/) const {}
  /// Its phases (the summary's controller figures): by default one, with no figures of its own.
  virtual std::vector<ControllerPhase> phases() const {
    return {{name(), {}, nullptr, 0.0, std::nullopt, nullptr, {}}};
  }
  /// A switch's event, for a controller that switches; none for the others.
  virtual std::optional<SwitchEvent> switch_event() const { return std::nullopt; }
  /// The failure detector that decides this controller's reconfiguration (issue 27), if any: the
  /// closed loop shows it the sensors' readings before each control() call.
  virtual FailureDetector* detector() { return nullptr; }
  virtual const FailureDetector* detector() const { return nullptr; }
};

}  // namespace hexmpc::sim
