#pragma once
// The method seam: every real-time method a scenario can name (/controller/type) is one entry of
// a table (io/controller_registry.hpp) that reads, writes and documents its settings, builds it
// behind sim::Controller, and says, from its specification alone (before anything is allocated),
// which trace columns it writes and how many bytes it allocates. The scenario reader and writer,
// the run, the nominal controller and the switch of Sec. 5, the judge, the resource limits and the
// Python module ask this table, never a method's type.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "io/scenario_schema.hpp"
#include "ocp/cost_weights.hpp"
#include "sim/controller.hpp"
#include "sim/esc_detector.hpp"
#include "sim/trace_schema.hpp"
#include "sim/wrench_detector.hpp"

namespace hexmpc::io {

/// One controller to build: the method and its settings, the vehicle model it is designed for
/// (the airframe and the stopped rotors), its cost and references (21)-(22), and where in the
/// scenario its settings are (for errors). A copy: building reads nothing else.
struct ControllerSpec {
  ControllerType type = ControllerType::open_loop;
  std::string source;          // the scenario file
  std::string path;            // "/controller" or "/nominal_controller"
  ControllerSection settings;  // dt, open-loop thrusts or schedule, C/GMRES settings (alpha as flown)
  model::AirframeParameters airframe;
  model::RotorFailure rotors;  // designed for these stopped
  ocp::CostWeights weights;
  ocp::References references;
  long updates = 0;  // control samples of the run, for records reserved up front
};

/// What a method's reader of /controller is given: the vehicle model the scenario designs the
/// controller for, where relative paths resolve and which form the document has.
struct ControllerReadContext {
  const model::AirframeParameters& airframe;
  const model::RotorFailure& rotors;  // stopped by /failure
  const std::filesystem::path& base_dir;
  ReadForm form;
};

/// A method: its entry in the table (io/controller_registry.hpp lists them), written in its
/// io/method_NAME.cpp.
struct ControllerMethod {
  ControllerType type = ControllerType::open_loop;

  // --- the scenario: its keys of /controller (beside type and dt) -----------------------------
  /// Reads them into `section` (section.type and section.dt already read).
  void (*read)(ObjectReader& r, const ControllerReadContext& context, ControllerSection& section) = nullptr;
  /// Writes them in the resolved form, which `read` reads back.
  void (*write)(const ControllerSection& section, nlohmann::json& out) = nullptr;
  /// Whether `key` is one of them (to name the type an unknown key of another type belongs to).
  bool (*owns_key)(const std::string& key) = nullptr;
  /// configs/README.md's rows of them, under /controller.
  void (*document)(std::vector<SettingDoc>& rows) = nullptr;
  /// Checks a cost designed for `rotors` stopped against the settings (throws InputError at
  /// `cost_path`).
  void (*check_cost)(const ControllerSection& section, const CostSection& cost,
                     const model::RotorFailure& rotors, const std::string& file,
                     const std::string& cost_path) = nullptr;
  /// A completed run is judged recovered or not_recovered (else its status is completed).
  bool judged = false;
  /// It can be the six-rotor controller that flies first (Sec. 5, /nominal_controller).
  bool flies_nominal = false;

  // --- a controller: built from a ControllerSpec ----------------------------------------------
  /// The controller's own trace columns (sim::Controller::trace_columns of what make() builds).
  sim::TraceSchema (*trace_columns)(const ControllerSpec& spec) = nullptr;
  /// The heap bytes the controller allocates, including its per-update records.
  double (*memory_bytes)(const ControllerSpec& spec) = nullptr;
  /// The settings that size memory_bytes, for a refusal ("N = 50, kmax = 5"; "" when none), and
  /// what a user lowers to shrink it.
  std::string (*size_figures)(const ControllerSpec& spec) = nullptr;
  const char* size_advice = "";
  /// Builds it. Throws InputError (at spec.path) when its settings are invalid for the problem.
  std::unique_ptr<sim::Controller> (*make)(const ControllerSpec& spec) = nullptr;
};

/// The entry of a method (every ControllerType has one).
const ControllerMethod& controller_method(ControllerType type);

/// What flies: one controller, or (Sec. 5) a six-rotor nominal controller first and, with a
/// switch, the controller designed for the failure from `switch_time` on.
/// A failure detector and what its isolations fly (issue 27).
struct DetectorPlan {
  /// wrench: the accelerometer and gyro against the commands' wrench; esc: each rotor's speed
  /// against its command; oracle: the failure known at once, told `events`.
  enum class Kind { wrench, esc, oracle };
  model::AirframeParameters model;  // the controller's model of the vehicle
  Kind kind = Kind::wrench;
  std::vector<sim::FailureEvent> events;  // (the oracle's only)
  sim::WrenchDetectorSettings settings;
  sim::EscDetectorSettings esc;
  double dt = 1e-3;
  /// The readings its observe() needs besides the gyro.
  bool needs_specific_force() const { return kind == Kind::wrench; }
  bool needs_rotor_speeds() const { return kind == Kind::esc; }
  /// The controller for an isolated set of stopped rotors; empty: the detector only watches.
  std::function<ControllerSpec(const model::RotorFailure&, double t)> spec_for;  // t: the isolation's
};

/// The plan's detector: the oracle told the events, or the wrench or ESC detector in the controller's model.
std::unique_ptr<sim::FailureDetector> build_detector(const DetectorPlan& plan);

struct ControllerPlan {
  ControllerSpec primary;                 // the controller designed for the failure
  std::optional<ControllerSpec> nominal;  // flies first (NO: throughout)
  std::optional<double> switch_time;      // FTO: when `primary` takes over from `nominal`
  std::optional<DetectorPlan> detector;   // reconfigures on isolation instead of a switch time
};

/// Builds the plan's controller (a sim::SwitchingController across a switch).
std::unique_ptr<sim::Controller> build_controller(const ControllerPlan& plan);

/// The trace columns of what build_controller(plan) builds, without building it.
sim::TraceSchema controller_trace_columns(const ControllerPlan& plan);

/// The bytes build_controller(plan) allocates: every controller that exists during the run.
double controller_memory_bytes(const ControllerPlan& plan);

}  // namespace hexmpc::io
