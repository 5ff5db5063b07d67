#pragma once
// A scenario file, strictly validated into typed, immutable settings. Defaults are the paper's:
// Table 4 for the airframe, Tables 1-3 for the cost of a named failure case, Table 5 for the
// solver, Sec. 4.2 for the initial state.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/controller_registry.hpp"
#include "model/airframe.hpp"
#include "model/named_enum.hpp"
#include "model/rotors.hpp"
#include "ocp/bound_formulations.hpp"
#include "sim/actuators.hpp"
#include "sim/closed_loop.hpp"
#include "sim/esc_detector.hpp"
#include "sim/registry.hpp"
#include "sim/wrench_detector.hpp"
#include "solver/solver_settings.hpp"

namespace hexmpc::io {

/// The most rotors a scenario may stop: the paper's cases stop 1 to 3 (Sec. 2.2).
inline constexpr int kMaxStoppedRotors = 3;

/// The failure: /failure (one set of rotors stopping at one time) or /failures (events, issue 27).
struct FailureSection {
  int paper_case = 0;          // 1..7 when named by "case" (or, of events, when their stops equal it), else 0
  model::RotorFailure rotors;  // the stopped rotors a controller told of the failure is designed for
  sim::StoppedThrust stopped_thrust = sim::StoppedThrust::zero;
  double time = 0.0;                      // [s] the (first) failure; 0: stopped from the start (Sec. 4)
  std::vector<sim::FailureEvent> events;  // in time order; /failure gives one stop event
  bool from_events = false;               // given as /failures
};

struct InitialStateSection {
  sim::Controller::State x;  // quaternion normalised
  double given_quaternion_norm = 1.0;
  bool quaternion_normalised = false;  // true when the file's quaternion was not of unit norm
};

struct YawRateReference {
  bool enabled = false;
  bool from_equilibrium = false;  // "equilibrium": computed at start-up by the Appendix B solver
  double w3bar = 0.0;             // final value of Eq. (22) [rad/s]
  double t_mid = 2.0;             // the sigmoid's midpoint in Eq. (22) [s]
  /// The default of a set that is the image of case 6 or 7 (io/paper_tables.hpp's set_design):
  /// w3bar is that case's own Appendix B solution, negated when the image is a mirror one. (The
  /// set's own solve can land on another branch: 42 rad/s for rotors 3 and 4 against case 4's -11.8.)
  int equilibrium_of_case = 0;
  bool reversed = false;
};

struct CostSection {
  std::array<double, 13> state_weights{};           // s1..s13 of (21), Table 2
  std::array<double, 13> terminal_state_weights{};  // default: the stage weights
  std::array<double, 6> input_weights{};            // r_i, Table 3
  std::array<double, 6> dummy_weights{};            // r'_i, Table 3
  std::array<double, 9> state_reference{};          // x_ref1..9
  std::array<double, 4> quaternion_reference{1, 0, 0, 0};
  std::array<double, 6> input_reference{};  // u_ref, Table 1
  YawRateReference yaw_rate;
};

struct RecoveryCriteria {
  double window = 2.0;                   // judged over the last `window` seconds
  double max_horizontal_error = 0.3;     // [m]
  double max_vertical_error = 0.3;       // [m]
  double max_tilt_deg = 15.0;            // body z from vertical
  double max_mean_drift = 0.1;           // [m/s]
  double thrust_bound_tolerance = 0.05;  // commanded thrusts within bounds to this after t_settle [N]
  double t_settle = 1.0;                 // [s]
};

/// How an in-flight failure is judged (issue 6, Sec. 5.2): after the failure, did the vehicle
/// lose control (altitude drop or tilt over a limit within `loss_window`); after the controller
/// switch (or the failure, without one), did it hold its position for `hold_window`.
struct FailureResponseCriteria {
  double loss_window = 3.0;         // [s]
  double loss_altitude_drop = 2.0;  // [m]
  double loss_tilt_deg = 60.0;
  double hold_window = 10.0;               // [s]
  double hold_max_vertical_error = 0.5;    // [m]
  double hold_max_horizontal_error = 1.0;  // [m]
};

/// A controller switch in flight (Sec. 5, FTO): the nominal controller flies until
/// `time` = failure time + delay, then the controller of `cost` takes over.
struct ControllerSwitch {
  bool enabled = false;
  bool by_delay = true;  // given as a delay after the failure (else as an absolute time)
  double delay = 0.0;    // [s]
  double time = 0.0;     // [s] resolved switch time
  double alpha = 0.5;    // horizon growth (16) of the controller switched to (default: /controller/alpha)
};

/// A failure detector (issue 27): it watches the sensors (it needs /sensors/accelerometer) and,
/// with a nominal controller flying first, its isolation reconfigures the controller to the
/// rotors it isolated (in place of /controller_switch). Without a nominal controller it only
/// watches: its statistics, alarms and isolations are reported.
/// `esc`: each rotor's speed from ESC telemetry against its command (it needs /sensors/esc;
/// sim/esc_detector.hpp). `oracle`: the failure known at once (the experiments' reference,
/// sim/oracle_detector.hpp).
enum class DetectorType { wrench, oracle, esc };
inline constexpr NameTable<DetectorType, 3> kDetectorTypeNames{
    {{DetectorType::wrench, "wrench"}, {DetectorType::oracle, "oracle"}, {DetectorType::esc, "esc"}}};
struct DetectorSection {
  bool enabled = false;
  DetectorType type = DetectorType::wrench;
  sim::WrenchDetectorSettings wrench;
  sim::EscDetectorSettings
      esc;             // type esc: threshold, persistence, rotor_time_constant, stop_below as wrench's
  double alpha = 0.5;  // horizon growth (16) of a controller an isolation starts (default: /controller/alpha)
};

struct OutputSection {
  bool trace = true;
  int trace_every = 1;  // write every k-th sample (the last sample is always written)
};

struct Scenario {
  std::string source;  // the file it came from
  std::string name;
  std::string description;
  model::AirframeParameters airframe;  // the controller's model of the vehicle
  sim::PlantSettings plant;            // the true vehicle (default: the ideal plant of `airframe`)
  bool plant_given = false;            // /plant was given
  FailureSection failure;
  InitialStateSection initial_state;
  ControllerSection controller;
  CostSection cost;                         // the controller designed for the failure
  std::optional<CostSection> nominal_cost;  // a six-rotor controller flying first (Sec. 5)
  ControllerSwitch controller_switch;
  sim::ClosedLoopSettings simulation;  // includes the sensors (Sec. 5.1)
  DetectorSection detector;
  RecoveryCriteria recovery;
  FailureResponseCriteria failure_response;
  OutputSection output;
  nlohmann::json resolved;  // every resolved value, echoed in the summary
};

/// Loads and validates a scenario file after applying `--set /json/pointer=VALUE` overrides.
/// Throws InputError naming the file, the JSON path and what was expected.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// How a document is read:
///  - file: a scenario as written by a user (every shipped config);
///  - resolved: what validate --print and the summary's "scenario" write (Scenario::resolved).
///    It also names derived values (working_rotors, given_quaternion_norm, quaternion_normalised,
///    schedule_rows, both case and stopped_rotors, both delay and time of a switch); they are
///    accepted when they agree with the rest. Reading it gives back the same Scenario.
enum class ReadForm { file, resolved };

/// Validates an already parsed document; relative paths inside it resolve against `base_dir`.
Scenario parse_scenario(const nlohmann::json& doc, const std::string& file,
                        const std::filesystem::path& base_dir, ReadForm form = ReadForm::file);

/// Reads an airframe object (the /airframe section, or a whole airframe file when path is "").
model::AirframeParameters parse_airframe(const nlohmann::json& object, const std::string& file,
                                         const std::string& path);

/// Applies one "--set /json/pointer=VALUE" override; VALUE is JSON, or a plain string when it
/// does not parse as JSON.
void apply_override(nlohmann::json& doc, const std::string& assignment, const std::string& file);
/// The same with the value given as JSON (the Python module's set={pointer: value}): NaN stays
/// a number, which the reader then refuses.
void apply_override(nlohmann::json& doc, const std::string& pointer, nlohmann::json value,
                    const std::string& file);

}  // namespace hexmpc::io
