#pragma once
// The controller seam: once per sample, thrusts = controller.control(t, measured_state). The
// closed loop does not know what is behind it; a controller switch is one controller replacing
// another.
#include <string>
#include <vector>

#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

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
};

}  // namespace hexmpc::sim
