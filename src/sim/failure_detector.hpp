#pragma once
// The detector seam (issue 27): once per sample the closed loop shows a detector what the
// controller could know (the sensors' readings, the command of the sample that just ended) and
// nothing of the true vehicle; the detector says when it raises an alarm and which rotors it
// isolates, with what efficiency each keeps. A controller that reconfigures (sim/reconfiguring_
// controller.hpp) then flies the isolated set. The paper assumes the failure known (Sec. 2.2) and
// names detection as future work (Sec. 6).
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "model/rotors.hpp"
#include "sim/controller.hpp"
#include "sim/trace_schema.hpp"

namespace hexmpc::sim {

/// What a detector sees at control sample t.
struct DetectorInput {
  double t = 0.0;
  const Controller::State* reading = nullptr;  // the state the controller sees (its gyro: w)
  const Vec3* specific_force = nullptr;        // the accelerometer's reading [m/s^2]
  const Thrusts* command = nullptr;            // the command over the sample that ends at t
  const Thrusts* rotor_speeds = nullptr;       // the ESC telemetry's reading [rad/s]; none: no ESC
};

/// A decision: from `t` the rotors of `stopped` are taken as stopped (every isolation so far, so
/// a second failure adds to the first) and each rotor keeps `efficiency` of its thrust.
struct Isolation {
  double t = 0.0;
  model::RotorFailure stopped;
  std::array<double, kRotorCount> efficiency{1, 1, 1, 1, 1, 1};
  double statistic = 0.0;      // the test statistic that decided it
  double residual_left = 0.0;  // of the chosen hypothesis, in the statistic's units
  /// The next-best hypothesis of as many rotors (none: every rotor it could name is in `stopped`)
  /// and what it left; a runner-up close to residual_left is a set the data could not tell apart.
  model::RotorFailure runner_up;
  double runner_up_left = std::numeric_limits<double>::quiet_NaN();
  double ambiguous_for = 0.0;  // [s] how long the decision waited for the two to separate
  bool revises = false;        // it replaces the previous isolation's guess (not adds to it)
};

/// An alarm: the statistic crossed the threshold (`cleared`: it fell back before the persistence
/// ran out, so no isolation followed).
struct Alarm {
  double t = 0.0;
  double statistic = 0.0;
  bool cleared = false;
};

class FailureDetector {
 public:
  virtual ~FailureDetector() = default;
  virtual std::string name() const = 0;
  /// One sample; true when a new isolation was decided at it. Allocates nothing.
  virtual bool observe(const DetectorInput& in) = 0;
  /// Every isolation so far, the latest last.
  virtual const std::vector<Isolation>& isolations() const = 0;
  virtual const std::vector<Alarm>& alarms() const = 0;
  /// Its per-sample statistics, through the trace schema (source "detector").
  virtual TraceSchema trace_columns() const = 0;
  virtual void trace_values(RowCursor& out) const = 0;
  /// Its own figures for the summary (settings, the largest statistic and when).
  virtual Report figures() const = 0;
};

}  // namespace hexmpc::sim
