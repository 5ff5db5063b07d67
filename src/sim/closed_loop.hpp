#pragma once
// The closed loop of Algorithm 1 seen from outside the controller: every sample, measure the
// state, ask the controller for thrusts, apply them through the actuators, integrate the plant
// over the sample with the thrusts held, and log the row.
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "sim/actuators.hpp"
#include "sim/controller.hpp"
#include "sim/metrics.hpp"
#include "sim/plant.hpp"
#include "sim/sensors.hpp"
#include "sim/trace_schema.hpp"

namespace hexmpc::sim {

struct ClosedLoopSettings {
  double duration = 20.0;  // [s]
  double dt = 1e-3;        // control sample period [s]
  IntegratorSettings integrator;
  SensorSettings sensors;                    // what the controller sees (default: the true state)
  std::vector<WindowMetrics::Spec> windows;  // figures over parts of the run (true state)
};

/// The control samples of a run: k = 0 .. sample_count(s), at t_k = k dt (products, not sums, so
/// the grid does not drift), the last one at the duration.
inline long sample_count(const ClosedLoopSettings& s) {
  return static_cast<long>(std::llround(s.duration / s.dt));
}
inline double sample_time(long k, long samples, const ClosedLoopSettings& s) {
  return k == samples ? s.duration : static_cast<double>(k) * s.dt;
}

enum class RunStatus { completed, diverged, singular, integrator_failed, interrupted };
const char* to_string(RunStatus s);

struct RunOutcome {
  RunStatus status = RunStatus::completed;
  double t = 0.0;  // time the run ended
  long step = 0;   // sample index the run ended at
  std::string message;
};

/// Receives the trace: the column names once, then one row per sample.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void begin(const TraceSchema& columns) = 0;
  virtual void row(const double* values, std::size_t count) = 0;
};

struct RunRecord {
  RunOutcome outcome;
  Controller::State final_state;
  long samples = 0;                        // control samples completed
  long plant_steps = 0;                    // CVODE internal steps over the run (all reinitialisations)
  long plant_reinits = 0;                  // restarts at input jumps
  double max_quaternion_norm_error = 0.0;  // CvodePlant::max_quaternion_norm_error at the end
  SaturationStats saturation;
  FlightMetrics metrics;
  std::vector<WindowMetrics> windows;  // one per ClosedLoopSettings::windows
};

/// The run's trace columns (sim/trace_schema.hpp): t, the 13 states, roll/pitch/yaw (A.8-A.10),
/// the rotors' thrusts u1..u6 (held over the sample; with a rotor lag, its state at t), commanded
/// thrusts u1_cmd..u6_cmd; then, with non-ideal sensors, the reading the controller got (x_meas ..
/// q3_meas); then, with a disturbance, its force (world frame) and torque (body frame) over the
/// sample (dist_fx .. dist_tz); then the controller's own columns.
TraceSchema trace_schema(const Controller& controller, const SensorSettings& sensors = {},
                         bool disturbance = false);
/// The same from the controller's own columns (as a specification gives them before it is built).
TraceSchema trace_schema(const TraceSchema& controller_columns, const SensorSettings& sensors,
                         bool disturbance);

/// The trace name of the first non-finite commanded thrust ("u3_cmd"), "" when all are finite.
/// The loop ends a run as diverged on one.
std::string first_non_finite(const Thrusts& commanded);

/// Runs the loop from x0 at t = 0 for settings.duration. The controller sees the sensors' reading
/// of the state (settings.sensors), never the state itself. Row k holds the true state at t_k and the
/// thrusts applied over [t_k, t_k+1); the last row (t = duration) holds the final state and the
/// command the controller gives there. A controller failure, a model singularity or a plant
/// failure ends the run early with its status; the rows up to then are all written. `interrupt`,
/// when set by another thread or a signal handler, ends the run after the current sample.
RunRecord run_closed_loop(const PlantSettings& plant, Actuators& actuators, Controller& controller,
                          const Controller::State& x0, const ClosedLoopSettings& settings,
                          const FlightMetrics::Reference& reference, TraceSink* trace,
                          const std::atomic<bool>* interrupt = nullptr);
/// The same with the ideal plant of an airframe (PlantSettings::ideal).
RunRecord run_closed_loop(const model::Airframe& airframe, Actuators& actuators, Controller& controller,
                          const Controller::State& x0, const ClosedLoopSettings& settings,
                          const FlightMetrics::Reference& reference, TraceSink* trace,
                          const std::atomic<bool>* interrupt = nullptr);

}  // namespace hexmpc::sim
