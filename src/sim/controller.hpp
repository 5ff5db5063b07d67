#pragma once
// The controller seam: once per sample, thrusts = controller.control(t, measured_state). The
// closed loop does not know what is behind it; a controller switch is one controller replacing
// another.
#include <optional>
#include <string>
#include <vector>

#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

struct CgmresReport;  // sim/cgmres_controller.hpp

/// What a controller reports of itself for the summary: one phase per controller that flew (two
/// across a controller switch), each over [from, to) of the run.
struct ControllerPhase {
  std::string name;
  const CgmresReport* cgmres = nullptr;  // a C/GMRES controller's figures, else null
  std::optional<double> from;            // none: the run ended before this phase began
  std::optional<double> to;              // none: it flew to the end of the run
};

/// A controller switch in flight (Sec. 5): when it happened and the commands around it.
struct SwitchEvent {
  bool switched = false;
  double switched_at = 0.0;        // the sample the second controller took over at [s]
  Thrusts command_before = Thrusts::Zero();  // the last sample before it (first controller)
  Thrusts command_after = Thrusts::Zero();   // the first sample after it (second controller)
};

enum class ControllerStatus { ok, diverged, singular };

struct ControlOutput {
  Thrusts thrusts = Thrusts::Zero();  // commanded thrusts of all six rotors [N]
  ControllerStatus status = ControllerStatus::ok;
  std::string message;                // why, when status is not ok
};

class Controller {
 public:
  using State = model::QuaternionModel::State;
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// The command for the sample starting at t, from the measured (quaternion) state.
  virtual ControlOutput control(double t, const State& measured) = 0;
  /// Names of the controller's own trace columns (e.g. dummy inputs, opt_error, update_us).
  virtual std::vector<std::string> extra_columns() const { return {}; }
  /// Values of those columns for the last control() call, written to out[0..extra_columns().size()).
  virtual void extra_values(double* /*out*/) const {}
  /// Its phases (the summary's controller figures): by default one, with no figures of its own.
  virtual std::vector<ControllerPhase> phases() const { return {{name(), nullptr, 0.0, std::nullopt}}; }
  /// A switch's event, for a controller that switches; none for the others.
  virtual std::optional<SwitchEvent> switch_event() const { return std::nullopt; }
};

}  // namespace hexmpc::sim
