// configs/README.md's settings table: the field lists' rows (path, type from the range, default
// from the struct, meaning from the field's doc), and the rows of the keys read by hand.
#include "io/scenario_schema.hpp"

#include "io/controller_methods.hpp"
#include "io/scenario_fields.hpp"

namespace hexmpc::io {

namespace {

class Table {
 public:
  /// A section's heading row ("**name**").
  Table& section(const std::string& name, const std::string& type, const std::string& value,
                 const std::string& meaning) {
    rows_.push_back({"**" + name + "**", type, value, meaning});
    return *this;
  }
  /// A key read by hand (structure of its own), documented here.
  Table& key(const std::string& path, const std::string& type, const std::string& value,
             const std::string& meaning) {
    rows_.push_back({path, type, value, meaning});
    return *this;
  }
  /// Every field of a list, under `prefix`.
  template <class S, std::size_t N>
  Table& fields(const std::string& prefix, const FieldList<S, N>& list) {
    append_field_docs(rows_, prefix, list);
    return *this;
  }
  /// The rows of every method's settings, in the order of /controller/type.
  Table& methods() {
    for (const auto method : kControllerMethods) method().document(rows_);
    return *this;
  }
  std::vector<SettingDoc> rows() && { return std::move(rows_); }

 private:
  std::vector<SettingDoc> rows_;
};

void vehicle(Table& t) {
  t.key("/name", "string", "file stem", "name used in messages and the default output directory")
      .key("/description", "string", "\"\"", "free text")
      .section("airframe", "", "", "Table 4")
      .fields("/airframe", fields::kAirframe)
      .key("/airframe/inertia", "3x3 array, or object `{Ixx, Iyy, Izz, Ixy, Iyz, Izx}`", "Table 4",
           "symmetric positive definite; products entered as matrix entries (`[[Ixx, Ixy, Izx], [Ixy, Iyy, "
           "Iyz], "
           "[Izx, Iyz, Izz]]`)")
      .section(
          "plant", "object or null", "none",
          "the true vehicle the simulation flies, when it differs from the controller's model "
          "(`/airframe`). Absent or null: the model itself with instant thrust (the paper's simulation). "
          "Every `/airframe` key is accepted here and defaults to `/airframe`'s value; u_min, u_max here are "
          "the true rotors' range the actuators clip to (the controller's bounds (18) stay `/airframe`'s); "
          "the summary's `saturation` and the recovery's `thrust_bound_tolerance` check measure the commands "
          "against this range")
      .key("/plant/mass`, `/plant/inertia`, ... `/plant/u_max", "as `/airframe`", "`/airframe`'s",
           "the true vehicle's Table 4 parameters")
      .fields("/plant", fields::kPlant)
      .fields("/plant", fields::kRotorDynamics)
      .key("/plant/disturbance", "object", "none",
           "external force and torque, held over each control sample: constant parts plus seeded Gaussian "
           "noise. "
           "With a disturbance the trace gets `dist_fx` ... `dist_tz` (the values over [t_k, t_k+1))")
      .fields("/plant/disturbance", fields::kDisturbance)
      .section("failure", "", "",
               "Sec. 2.2; give `case` or `stopped_rotors`, or neither for six working rotors")
      .key("/failure/case", "integer 1..7", "none",
           "1 = {6}, 2 = {3, 6}, 3 = {2, 6}, 4 = {1, 6}, 5 = {2, 4, 6}, 6 = {1, 3, 6}, 7 = {1, 5, 6}")
      .key("/failure/stopped_rotors", "list of rotor numbers 1..6", "[]",
           "any other set of at most 3 rotors (the paper's cases stop 1-3; `hexmpc equilibrium --stopped` "
           "explores larger sets)")
      .fields("/failure", fields::kFailure)
      .section(
          "failures", "list of events or null", "none",
          "issue 27: failures as events in time order, instead of `failure`; a rotor fails once, at most 3 "
          "stop. The controller told of the failure is designed for the rotors they stop (a set equal to "
          "a paper case takes its defaults)")
      .key("/failures", "list of objects", "none",
           "the events `{time, rotors, kind, efficiency or thrust}`, below; `/failures/K` is event K")
      .key("/failures/K/time", "number >= 0, < duration", "-",
           "when the event acts: from the first control sample at or after it [s]")
      .key("/failures/K/rotors", "list of rotor numbers 1..6", "-", "the rotors it fails")
      .key("/failures/K/kind", "\"stop\", \"efficiency\" or \"stuck\"", "\"stop\"",
           "stop: no thrust; efficiency: the rotor gives `efficiency` times its clipped command; stuck: it "
           "gives `thrust` whatever it is commanded")
      .key("/failures/K/efficiency", "number in [0, 1)", "-", "kind efficiency only (0 counts as a stop)")
      .key("/failures/K/thrust", "number in [0, /plant/u_max]", "-", "kind stuck only [N]");
}

void controllers(Table& t) {
  t.section("nominal_controller", "object or null", "none",
            "Sec. 5: a six-rotor C/GMRES controller that flies first (needs `/controller/type` = "
            "`\"cgmres\"`; it uses the same solver settings)")
      .key("/nominal_controller/cost", "as `/cost`",
           "six-rotor defaults: Table 7/9's six-rotor row (u_ref = mg/6, r = 1, r' = 0.01) and Table 2's "
           "case 1 "
           "state weights (Table 8's six-rotor row is cut off)",
           "the nominal controller's cost; its yaw-rate reference cannot be `\"equilibrium\"`")
      .section(
          "controller_switch", "object or null", "none",
          "Sec. 5 FTO: from this time the controller of `/cost` (designed for `/failure`) replaces the "
          "nominal one. Without it, the nominal controller flies throughout (NO). Needs `nominal_controller`")
      .key("/controller_switch/delay", "number >= 0", "-",
           "the switch comes this long after `/failure/time` [s] (the detection delay; give this or `time`)")
      .key("/controller_switch/time", "number >= failure time", "-",
           "the switch time [s] (instead of `delay`)")
      .key("/controller_switch/alpha", "number > 0", "`/controller/alpha`",
           "horizon growth (16) of the controller switched to: it starts as Algorithm 1 does at t = 0 "
           "(Newton on "
           "(17) at the state it is shown at the switch), its horizon T growing from 0 at this rate")
      .section(
          "detector", "object or null", "none",
          "issue 27: a rotor-failure detector that sees only what the controller sees (the sensors, the "
          "commands, the controller's model). With `nominal_controller` it decides the switch: at each "
          "isolation the controller for the isolated rotors takes over (`/cost`'s when they are the rotors "
          "`/failure` or `/failures` stop, else that set's defaults), in place of `controller_switch`. "
          "Without one it only watches. The wrench detector needs `/sensors/accelerometer`, the ESC detector "
          "`/sensors/esc`. The summary's `detection` and the trace's `det_*` columns report it")
      .key("/detector/type", "`\"wrench\"`, `\"esc\"` or `\"oracle\"`", "`\"wrench\"`",
           "wrench: the measured thrust and torque against those the commands predict through (3) and (8); "
           "isolation by least squares over every set of 1 to 3 rotors. esc (PX4-style): each rotor's "
           "speed from the ESC telemetry against the speed its command predicts, each rotor isolated on its "
           "own; it takes threshold, persistence, rotor_time_constant and stop_below as the wrench detector "
           "and the esc-only keys below. oracle: the failure known at once "
           "(told "
           "the events; isolates each at its first sample with the truth), the reference of the experiments. "
           "A "
           "default reference (22) of an isolated set rises from the isolation; `/cost`'s is taken as given")
      .fields("/detector", fields::kWrenchDetector)
      .fields("/detector", fields::kEscDetector)
      .key("/detector/alpha", "number > 0", "`/controller/alpha`",
           "horizon growth (16) of the controller an isolation starts, as `/controller_switch/alpha`")
      .section("initial_state", "", "", "Sec. 4.2")
      .key("/initial_state/position", "3 numbers", "[0, 0, 0]", "xi [m]")
      .key("/initial_state/velocity", "3 numbers", "[1, 0, -2]", "xi_dot [m/s]")
      .key("/initial_state/angular_velocity", "3 numbers", "[0, 2, 0]", "body rates w [rad/s]")
      .key("/initial_state/quaternion", "4 numbers", "[0.697, 0, 0.717, 0]",
           "q, scalar first; normalised (the summary says when it was not of unit norm)")
      .key("/initial_state/euler_angles", "3 numbers", "-",
           "ZYX [roll, pitch, yaw] [rad], instead of `quaternion`")
      .section("controller", "", "", "`type` and `dt`; the other keys depend on the type")
      .fields("/controller", fields::kController)
      .methods();
}

void cost(Table& t) {
  t.section(
       "cost", "", "",
       "Eq. (21); defaults from Tables 1-3 for the failure case (six rotors: Table 7/9's six-rotor row with "
       "Table 2's case 1 state weights; any other set of stopped rotors: those of the paper case it is a "
       "symmetry image of, each rotor's values on the rotor that plays its part, "
       "`src/model/rotor_symmetry.hpp`; "
       "the recovery rule is the case's too)")
      .fields("/cost", fields::kCost)
      .fields("/cost", fields::kTerminalCost)
      .key("/cost/yaw_rate_reference", "object or null", "cases 4, 6, 7 and their images only",
           "Eq. (22): x_ref9(t) = w3bar / (1 + exp(-(t - t_mid)))")
      .key("/cost/yaw_rate_reference/w3bar", "number or `\"equilibrium\"`",
           "-11.2 (case 4), `\"equilibrium\"` (cases 6, 7); an image: its case's value, negated for a mirror "
           "image",
           "final yaw rate [rad/s]; `\"equilibrium\"` solves Appendix B at start-up for the set given (the "
           "default of an image solves it for the case's own set: the image's own solve may land on another "
           "branch)")
      .key("/cost/yaw_rate_reference/t_mid", "number", "2", "the sigmoid's midpoint [s]");
}

void sensors(Table& t) {
  t.section(
       "sensors", "object or null", "null",
       "Sec. 5.1: what the controller sees. null: the true state at every control sample. An object: "
       "each channel samples the true state on its own clock (linear interpolation between control samples; "
       "quaternions normalised), holds it until the next sample and may add white Gaussian noise; the trace "
       "gets `x_meas` ... `q3_meas`")
      .key("/sensors/position", "object", "ideal",
           "the position channel: noise [m] per axis; the paper: 20 Hz")
      .fields("/sensors/position", fields::kSensorChannel)
      .key("/sensors/velocity", "object", "`true_state`", "the velocity the controller sees")
      .fields("/sensors/velocity", fields::kSensorVelocity)
      .key("/sensors/attitude", "object", "ideal",
           "IMU attitude; noise and bias are added to roll, pitch, yaw [rad] before the conversion to a "
           "quaternion "
           "(A.7), whose sign follows the previous reading; the paper: 700 Hz")
      .fields("/sensors/attitude", fields::kSensorChannel)
      .fields("/sensors/attitude", fields::kSensorBias)
      .key("/sensors/attitude/saturation", "number > 0", "none",
           "the sensor's range: a component beyond +-saturation reads +-saturation (roll and pitch [rad], "
           "not the "
           "heading, which a spinning vehicle sweeps through +-pi). Applied after noise and bias")
      .key("/sensors/body_rates", "object", "ideal", "IMU body rates [rad/s]; the paper: 700 Hz")
      .fields("/sensors/body_rates", fields::kSensorChannel)
      .fields("/sensors/body_rates", fields::kSensorBias)
      .key("/sensors/body_rates/saturation", "number > 0", "none",
           "a gyro's full scale [rad/s] per body rate, e.g. 300 deg/s = 5.24 rad/s: a rate beyond it reads "
           "it. "
           "Applied after noise and bias")
      .key("/sensors/accelerometer", "object or null", "none",
           "issue 27: the specific force in body axes [m/s^2] for a failure detector (it does not enter the "
           "state the controller sees): (e3 sum(T) + R^T f_ext) / m of the true vehicle just before each "
           "sample, held over the accelerometer's own clock; its noise has a stream of its own. The trace "
           "gets "
           "`acc_x`, `acc_y`, `acc_z`. The MPU-6000's noise density, 400 ug/sqrt(Hz), is 0.073 m/s^2 sampled "
           "at 700 Hz (a 350 Hz band)")
      .fields("/sensors/accelerometer", fields::kSensorChannel)
      .fields("/sensors/accelerometer", fields::kSensorBias)
      .key("/sensors/accelerometer/saturation", "number > 0", "none",
           "the full scale [m/s^2] per axis (e.g. 16 g = 157 m/s^2). Applied after noise and bias")
      .key("/sensors/esc", "object or null", "none",
           "issue 27: ESC telemetry, each rotor's speed [rad/s] for the ESC detector (it does not enter the "
           "state the controller sees): sqrt(T / k_T) of the true rotor's thrust just before each sample, "
           "held over its own clock, plus noise, never below 0; its noise has a stream of its own. The "
           "trace gets `esc_w1` ... `esc_w6`")
      .fields("/sensors/esc", fields::kSensorChannel)
      .fields("/sensors/esc", fields::kEscTelemetry)
      .fields("/sensors", fields::kSensors);
}

void run(Table& t) {
  t.section("simulation", "", "", "")
      .fields("/simulation", fields::kSimulation)
      .fields("/simulation/integrator", fields::kIntegrator)
      .fields("/simulation/recovery", fields::kRecovery)
      .fields("/simulation/failure_response", fields::kFailureResponse)
      .section("output", "", "", "")
      .fields("/output", fields::kOutput);
}

std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::vector<SettingDoc> scenario_settings() {
  Table t;
  vehicle(t);
  controllers(t);
  cost(t);
  sensors(t);
  run(t);
  return std::move(t).rows();
}

std::string settings_table_markdown() {
  std::string md = "| path | type | default | meaning |\n|---|---|---|---|\n";
  for (const auto& r : scenario_settings()) {
    const std::string path = r.path.rfind("**", 0) == 0 ? r.path : "`" + r.path + "`";  // a heading: bold
    md += "|";
    for (const std::string& c : {path, cell(r.type), cell(r.value), cell(r.meaning)})
      md += c.empty() ? " |" : " " + c + " |";
    md += "\n";
  }
  return md;
}

}  // namespace hexmpc::io
