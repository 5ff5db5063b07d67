#include "sim/closed_loop.hpp"

#include <cmath>
#include <sstream>

#include "sim/disturbances.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::completed:
      return "completed";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::singular:
      return "singular";
    case RunStatus::integrator_failed:
      return "integrator_failed";
    case RunStatus::interrupted:
      return "interrupted";
  }
  return "unknown";
}

TraceSchema trace_schema(const TraceSchema& controller_columns, const SensorSettings& sensors,
                         bool disturbance) {
  TraceSchema c = clock_columns();
  append(c, plant_state_columns());
  append(c, rotor_columns());
  append(c, sensor_columns(sensors));
  append(c, disturbance_columns(disturbance));
  append(c, controller_columns);
  return c;
}

TraceSchema trace_schema(const Controller& controller, const SensorSettings& sensors, bool disturbance) {
  return trace_schema(controller.trace_columns(), sensors, disturbance);
}

std::string first_non_finite(const Thrusts& u) {
  for (int i = 0; i < kRotorCount; ++i)
    if (!std::isfinite(u[i])) return "u" + std::to_string(i + 1) + "_cmd";
  return {};
}

namespace {

/// What a trace row holds besides the controller's own columns.
struct SampleRow {
  double t;
  const Controller::State& x;
  const Thrusts& thrust;             // what the rotors produce at t
  const Thrusts& command;            // the controller's command
  const Controller::State* reading;  // the sensors' reading, when not ideal
  const Vec3* specific_force;        // the accelerometer's reading, when there is one
  const Thrusts* rotor_speeds;       // the ESC telemetry's, when there is one
  const Disturbances* disturbances;  // when active
};

/// One row in the schema's order (sim/trace_schema.cpp): clock, plant, actuators, controller
/// command, sensors, disturbances, then the controller's own columns.
void write_row(TraceSink& trace, std::vector<double>& row, const SampleRow& sample,
               const Controller& controller) {
  RowCursor out(row.data(), row.size());
  out.put(sample.t);                                  // clock
  for (int i = 0; i < 13; ++i) out.put(sample.x[i]);  // plant: the state (1)
  const Vec3 eta = model::quaternion_to_euler(sample.x.segment<4>(9));
  for (int i = 0; i < 3; ++i) out.put(eta[i]);                       // (A.8)-(A.10)
  for (int i = 0; i < kRotorCount; ++i) out.put(sample.thrust[i]);   // actuators
  for (int i = 0; i < kRotorCount; ++i) out.put(sample.command[i]);  // controller
  if (sample.reading) {
    for (int i = 0; i < 13; ++i) out.put((*sample.reading)[i]);  // sensors
  }
  if (sample.specific_force) {
    for (int i = 0; i < 3; ++i) out.put((*sample.specific_force)[i]);
  }
  if (sample.rotor_speeds) {
    for (int i = 0; i < kRotorCount; ++i) out.put((*sample.rotor_speeds)[i]);
  }
  if (sample.disturbances) {
    for (int i = 0; i < 3; ++i) out.put(sample.disturbances->force()[i]);  // disturbances
    for (int i = 0; i < 3; ++i) out.put(sample.disturbances->torque()[i]);
  }
  controller.trace_values(out);
  out.finish();
  trace.row(row.data(), row.size());
}

/// Whether the command ends the run: the controller failed, or a thrust is not finite.
bool command_failed(const ControlOutput& cmd, const Controller& controller, RunOutcome& outcome) {
  if (cmd.status != ControllerStatus::ok) {
    outcome.status = cmd.status == ControllerStatus::singular ? RunStatus::singular : RunStatus::diverged;
    outcome.message = cmd.message;
    return true;
  }
  if (const auto bad = first_non_finite(cmd.thrusts); !bad.empty()) {
    outcome.status = RunStatus::diverged;
    outcome.message = "controller " + controller.name() + " commanded a non-finite thrust (" + bad + ")";
    return true;
  }
  return false;
}

}  // namespace

RunRecord run_closed_loop(const model::Airframe& airframe, Actuators& actuators, Controller& controller,
                          const Controller::State& x0, const ClosedLoopSettings& s,
                          const FlightMetrics::Reference& reference, TraceSink* trace,
                          const std::atomic<bool>* interrupt) {
  return run_closed_loop(PlantSettings::ideal(airframe.parameters()), actuators, controller, x0, s, reference,
                         trace, interrupt);
}

RunRecord run_closed_loop(const PlantSettings& p, Actuators& actuators, Controller& controller,
                          const Controller::State& x0, const ClosedLoopSettings& s,
                          const FlightMetrics::Reference& reference, TraceSink* trace,
                          const std::atomic<bool>* interrupt) {
  RunRecord rec;
  rec.final_state = x0;
  rec.metrics.reset(reference, s.duration);
  for (const auto& w : s.windows) rec.windows.emplace_back(w);
  Sensors sensors(s.sensors, s.dt);
  const bool log_reading = !s.sensors.ideal;
  const bool disturbed = p.disturbance.active();
  const TraceSchema schema = trace_schema(controller, s.sensors, disturbed);
  std::vector<double> row(schema.size());
  if (trace) trace->begin(schema);

  CvodePlant plant(p, s.integrator, 0.0, x0);
  Disturbances disturbances(p.disturbance, s.dt);
  const long samples = sample_count(s);
  Controller::State x = x0;
  Vec3 true_specific_force = Vec3::Zero();  // just before the next sample, under the held inputs
  const Vec3 no_force = Vec3::Zero();
  Vec3 first_force = Vec3::Zero();         // the accelerometer's reading at t = 0
  Thrusts true_thrusts = Thrusts::Zero();  // the rotors' just before the next sample (for the ESC)
  const Thrusts no_speeds = Thrusts::Zero();
  Thrusts first_speeds = Thrusts::Zero();  // the ESC's reading at t = 0
  FailureDetector* const detector = controller.detector();
  Thrusts last_command = Thrusts::Zero();
  for (long k = 0; k <= samples; ++k) {
    const double t = sample_time(k, samples, s);
    rec.metrics.add(t, x);
    for (auto& w : rec.windows) w.add(t, x);
    const Controller::State& reading = sensors.measure(t, x);
    // Before t = 0 the accelerometer reads the rotors spun up to their first command, as the
    // plant's rotors start (sim/plant.hpp); so at k = 0 it is read after the command, and the
    // detector's first call takes only its start from the gyro.
    const Vec3& specific_force = k == 0 ? no_force : sensors.measure_specific_force(t, true_specific_force);
    const Thrusts& rotor_speeds = k == 0 ? no_speeds : sensors.measure_rotor_speeds(t, true_thrusts);
    if (detector)
      detector->observe(
          {t, &reading, &specific_force, &last_command, s.sensors.has_esc ? &rotor_speeds : nullptr});
    const ControlOutput cmd = controller.control(t, reading);
    last_command = cmd.thrusts;
    const Thrusts applied = actuators.apply(t, cmd.thrusts);  // the rotors' set-points
    const Thrusts thrust = plant.rotor_thrusts(applied);      // what they produce at t
    if (disturbed) disturbances.next();
    if (k == 0 && s.sensors.has_accelerometer)
      first_force = sensors.measure_specific_force(t, plant.specific_force(applied, disturbances.force()));
    if (k == 0 && s.sensors.has_esc) first_speeds = sensors.measure_rotor_speeds(t, thrust);

    if (trace) {
      write_row(*trace, row,
                {t, x, thrust, cmd.thrusts, log_reading ? &reading : nullptr,
                 s.sensors.has_accelerometer ? (k == 0 ? &first_force : &specific_force) : nullptr,
                 s.sensors.has_esc ? (k == 0 ? &first_speeds : &rotor_speeds) : nullptr,
                 disturbed ? &disturbances : nullptr},
                controller);
    }

    rec.outcome.t = t;
    rec.outcome.step = k;
    if (command_failed(cmd, controller, rec.outcome)) break;
    if (k == samples) break;
    if (interrupt && interrupt->load()) {
      rec.outcome.status = RunStatus::interrupted;
      rec.outcome.message = "interrupted by a signal";
      break;
    }
    const double t_next = sample_time(k + 1, samples, s);
    try {
      plant.advance(t_next, applied, disturbances.force(), disturbances.torque());
    } catch (const IntegratorError& e) {
      rec.outcome.status = RunStatus::integrator_failed;
      rec.outcome.message = e.what();
      break;
    }
    x = plant.state();
    if (s.sensors.has_accelerometer)
      true_specific_force = plant.specific_force(applied, disturbances.force());
    if (s.sensors.has_esc) true_thrusts = plant.rotor_thrusts(applied);
    rec.samples = k + 1;
  }
  rec.final_state = x;
  rec.plant_steps = plant.steps();
  rec.plant_reinits = plant.reinitialisations();
  rec.max_quaternion_norm_error = plant.max_quaternion_norm_error();
  rec.saturation = actuators.saturation();
  return rec;
}

}  // namespace hexmpc::sim
