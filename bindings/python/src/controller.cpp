// hexmpc.Controller and hexmpc.Plant: the closed loop of sim/closed_loop.cpp taken apart, so that a
// user's own simulator can fly the controller, or a Python loop can fly the CLI's plant. Both are
// built from a scenario by the same functions as `hexmpc run` (io/controller_factory.hpp).
//
// Each object computes with the GIL released and writes its members only once the GIL is back,
// so reading its properties never races with a computation; a second thread calling into the
// same object while it computes gets a RuntimeError, not a crash.
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "common.hpp"
#include "io/controller_factory.hpp"
#include "io/resource_limits.hpp"
#include "sim/actuators.hpp"
#include "sim/closed_loop.hpp"
#include "sim/disturbances.hpp"
#include "sim/failure_detector.hpp"
#include "sim/plant.hpp"
#include "sim/sensors.hpp"

namespace hexmpc::python {

namespace {

using State = sim::Controller::State;

const char* status_name(sim::ControllerStatus s) {
  switch (s) {
    case sim::ControllerStatus::ok:
      return "ok";
    case sim::ControllerStatus::diverged:
      return "diverged";
    case sim::ControllerStatus::singular:
      return "singular";
  }
  return "unknown";
}

/// Holds `busy` for a call that computes, or raises RuntimeError when another thread holds it.
std::unique_lock<std::mutex> claim(std::mutex& busy, const char* what) {
  std::unique_lock<std::mutex> lock(busy, std::try_to_lock);
  if (!lock) {
    PyErr_SetString(PyExc_RuntimeError, (std::string(what) + ": in use by another thread").c_str());
    throw py::error_already_set();
  }
  return lock;
}

std::string at_time(double t) {
  std::ostringstream os;
  os << "t = " << t << " s";
  return os.str();
}

/// The scenario's controller, one sample at a time (Algorithm 1).
class Controller {
 public:
  Controller(const py::object& scenario, const py::object& set, bool allow_large)
      : s_(load_scenario(scenario, set)) {
    io::require_within_limits(s_, false, allow_large);
    const io::RunPlan plan = io::resolve_run(s_);  // as `hexmpc run` resolves it
    for (const auto& w : plan.warnings) warn(s_.source + ": " + w);
    plan_ = plan.controller;
    controller_ = io::build_controller(plan_);
    columns_ = sim::column_names(controller_->trace_columns());
  }

  /// A fresh controller: the start-up solve of (17) at t0 from x0 (step 1) and its command.
  Thrusts reset(double t0, const State& x0, const std::optional<Vec3>& specific_force,
                const std::optional<Thrusts>& rotor_speeds) {
    const auto lock = claim(busy_, "Controller.reset");
    controller_ = io::build_controller(plan_);
    started_ = false;
    last_command_ = Thrusts::Zero();
    return step(t0, x0, specific_force, rotor_speeds);
  }

  /// The command for the sample starting at t from the measured state x (steps 2-4).
  Thrusts update(double t, const State& x, const std::optional<Vec3>& specific_force,
                 const std::optional<Thrusts>& rotor_speeds) {
    const auto lock = claim(busy_, "Controller.update");
    if (!started_)
      throw py::value_error(
          "Controller.update before Controller.reset(t0, x0), which runs the start-up solve");
    if (!(t > t_)) {
      throw py::value_error("Controller.update: " + at_time(t) + " is not after the last sample's " +
                            at_time(t_));
    }
    return step(t, x, specific_force, rotor_speeds);
  }

  const io::Scenario& scenario() const { return s_; }
  /// The detector's isolations so far (a list of dicts), None without a /detector.
  py::object isolations() {
    const auto lock = claim(busy_, "Controller.isolations");
    const sim::FailureDetector* d = controller_->detector();
    if (!d) return py::none();
    py::list out;
    for (const auto& iso : d->isolations()) out.append(isolation_dict(iso));
    return out;
  }
  const sim::ControlOutput& last() const { return out_; }
  double t() const { return t_; }
  bool started() const { return started_; }
  const std::string& name() const { return name_; }
  /// The controller's own trace column, None when it has none (an open-loop controller).
  py::object extra(const std::string& column) const {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (columns_[i] == column) return started_ ? py::cast(extra_[i]) : py::none();
    }
    return py::none();
  }
  py::dict extras() const {
    py::dict d;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      d[py::str(columns_[i])] = started_ ? extra_[i] : std::numeric_limits<double>::quiet_NaN();
    }
    return d;
  }
  py::object dummies() const {
    if (!started_ || columns_.empty() || columns_[0] != "u1_dummy") return py::none();
    return py::cast(Thrusts(Eigen::Map<const Thrusts>(extra_.data())));
  }

 private:
  Thrusts step(double t, const State& x, const std::optional<Vec3>& specific_force,
               const std::optional<Thrusts>& rotor_speeds) {
    sim::FailureDetector* detector = controller_->detector();
    if (plan_.detector && plan_.detector->needs_specific_force() && !specific_force) {
      throw py::value_error(
          "this scenario's controller reconfigures on its /detector's isolations: pass "
          "specific_force=plant.accelerometer (the accelerometer's reading at this sample)");
    }
    if (plan_.detector && plan_.detector->needs_rotor_speeds() && !rotor_speeds) {
      throw py::value_error(
          "this scenario's controller reconfigures on its ESC detector's isolations: pass "
          "rotor_speeds=plant.rotor_speeds (the ESC telemetry's reading at this sample)");
    }
    sim::ControlOutput out;
    std::vector<double> extra(columns_.size(), 0.0);
    {
      py::gil_scoped_release release;
      // As the closed loop does (sim/closed_loop.cpp): the detector sees this sample's readings and
      // the command of the sample that ended here, before the controller is asked.
      const Vec3 none = Vec3::Zero();
      if (detector)
        detector->observe({t, &x, specific_force ? &*specific_force : &none, &last_command_,
                           rotor_speeds ? &*rotor_speeds : nullptr});
      out = controller_->control(t, x);
      sim::RowCursor cursor(extra.data(), extra.size());
      controller_->trace_values(cursor);
      cursor.finish();
    }
    out_ = std::move(out);
    last_command_ = out_.thrusts;
    extra_ = std::move(extra);
    started_ = true;
    t_ = t;
    name_ = controller_->name();
    // As the closed loop ends a run (sim/closed_loop.cpp): a failed update, or a non-finite command.
    if (out_.status == sim::ControllerStatus::ok) {
      if (const std::string bad = sim::first_non_finite(out_.thrusts); !bad.empty()) {
        out_.status = sim::ControllerStatus::diverged;
        out_.message = "controller " + name_ + " commanded a non-finite thrust (" + bad + ")";
      }
    }
    if (out_.status != sim::ControllerStatus::ok) {
      raise_with_result(errors().numerical, name_ + " at " + at_time(t) + ": " + out_.message, py::none());
    }
    return out_.thrusts;
  }

  io::Scenario s_;
  io::ControllerPlan plan_;
  std::unique_ptr<sim::Controller> controller_;
  std::vector<std::string> columns_;
  std::mutex busy_;
  // Written with the GIL held, after each computation:
  std::vector<double> extra_;
  sim::ControlOutput out_;
  std::string name_;
  bool started_ = false;
  double t_ = -std::numeric_limits<double>::infinity();
  Thrusts last_command_ = Thrusts::Zero();
};

/// The scenario's true vehicle (/plant) under the actuators' saturation, with its sensors and
/// disturbances, one control sample at a time, exactly as `hexmpc run` steps it.
class Plant {
 public:
  Plant(const py::object& scenario, const py::object& set, const std::optional<State>& x0)
      : s_(load_scenario(scenario, set)), vehicle_(io::resolve_vehicle(s_)) {
    samples_ = sim::sample_count(vehicle_.loop);
    reset(x0);
  }

  State reset(const std::optional<State>& x0) {
    const auto lock = claim(busy_, "Plant.reset");
    const State x = x0 ? *x0 : vehicle_.x0;
    actuators_.emplace(io::build_actuators(vehicle_.actuators));
    plant_ = std::make_unique<sim::CvodePlant>(vehicle_.plant, vehicle_.loop.integrator, 0.0, x);
    disturbances_.emplace(vehicle_.plant.disturbance, vehicle_.loop.dt);
    sensors_.emplace(vehicle_.loop.sensors, vehicle_.loop.dt);
    k_ = 0;
    measured_ = false;
    applied_ = Thrusts::Zero();
    true_specific_force_ = Vec3::Zero();
    specific_force_ = Vec3::Zero();
    rotor_speeds_ = Thrusts::Zero();
    true_thrusts_ = Thrusts::Zero();
    snapshot();
    return state_;
  }

  /// The sample time t_k = k dt (the last one: the duration).
  double time(long k) const { return sim::sample_time(k, samples_, vehicle_.loop); }
  double t() const { return time(k_); }
  long k() const { return k_; }
  bool done() const { return k_ >= samples_; }
  const io::Scenario& scenario() const { return s_; }
  const State& state() const { return state_; }
  const Thrusts& applied() const { return applied_; }
  const Thrusts& thrusts() const { return thrusts_; }
  const Vec3& force() const { return force_; }
  const Vec3& torque() const { return torque_; }
  long integrator_steps() const { return steps_; }
  long saturated_samples() const { return saturated_; }

  /// The sensors' reading at this sample (the true state with ideal sensors). Once per sample.
  State measure() {
    const auto lock = claim(busy_, "Plant.measure");
    if (measured_ && !vehicle_.loop.sensors.ideal) {
      throw py::value_error(
          "Plant.measure: already measured at this sample (the sensors draw their noise once per sample)");
    }
    measured_ = true;
    const State& reading = sensors_->measure(t(), state_);
    // As the closed loop (sim/closed_loop.cpp): at t = 0 the accelerometer and the ESC read the
    // rotors spun up to their first set-points, so their first readings come in step().
    if (k_ > 0) {
      specific_force_ = sensors_->measure_specific_force(t(), true_specific_force_);
      rotor_speeds_ = sensors_->measure_rotor_speeds(t(), true_thrusts_);
    }
    return reading;
  }
  /// The ESC telemetry's rotor speeds at this sample (after measure(); at t = 0 after step()),
  /// None without /sensors/esc.
  py::object rotor_speeds() const {
    if (!vehicle_.loop.sensors.has_esc) return py::none();
    return py::cast(Thrusts(rotor_speeds_));
  }
  /// The accelerometer's reading at this sample (after measure(); at t = 0 after step()), None
  /// without one.
  py::object accelerometer() const {
    if (!vehicle_.loop.sensors.has_accelerometer) return py::none();
    return py::cast(Vec3(specific_force_));
  }

  /// Applies the command through the actuators at t_k, holds it with the sample's disturbance
  /// and integrates to t_k+1. Returns the true state there.
  State step(const Thrusts& command) {
    const auto lock = claim(busy_, "Plant.step");
    if (done()) throw py::value_error("Plant.step: the scenario's duration is over (Plant.done)");
    if (const std::string bad = sim::first_non_finite(command); !bad.empty()) {
      throw py::value_error("Plant.step: a non-finite command (" + bad + ")");
    }
    if (!measured_ && !vehicle_.loop.sensors.ideal) {
      throw py::value_error(
          "Plant.step: call Plant.measure() first at every sample (the sensors keep a history)");
    }
    if (!measured_) sensors_->measure(t(), state_);  // ideal: the history all the same
    applied_ = actuators_->apply(t(), command);
    if (vehicle_.plant.disturbance.active()) disturbances_->next();
    if (k_ == 0) {  // the t = 0 readings of the accelerometer and the ESC, under the first set-points
      if (vehicle_.loop.sensors.has_accelerometer)
        specific_force_ =
            sensors_->measure_specific_force(t(), plant_->specific_force(applied_, disturbances_->force()));
      if (vehicle_.loop.sensors.has_esc)
        rotor_speeds_ = sensors_->measure_rotor_speeds(t(), plant_->rotor_thrusts(applied_));
    }
    try {
      py::gil_scoped_release release;
      plant_->advance(time(k_ + 1), applied_, disturbances_->force(), disturbances_->torque());
    } catch (const sim::IntegratorError& e) {
      raise_with_result(errors().integrator, e.what(), py::none());
    }
    ++k_;
    measured_ = false;
    if (vehicle_.loop.sensors.has_accelerometer)
      true_specific_force_ = plant_->specific_force(applied_, disturbances_->force());
    if (vehicle_.loop.sensors.has_esc) true_thrusts_ = plant_->rotor_thrusts(applied_);
    snapshot();
    return state_;
  }

 private:
  void snapshot() {
    state_ = plant_->state();
    thrusts_ = plant_->rotor_thrusts(applied_);
    force_ = disturbances_->force();
    torque_ = disturbances_->torque();
    steps_ = plant_->steps();
    saturated_ = actuators_->saturation().saturated_samples;
  }

  io::Scenario s_;
  io::VehiclePlan vehicle_;
  long samples_ = 0, k_ = 0;
  std::mutex busy_;
  std::optional<sim::Actuators> actuators_;
  std::unique_ptr<sim::CvodePlant> plant_;
  std::optional<sim::Disturbances> disturbances_;
  std::optional<sim::Sensors> sensors_;
  bool measured_ = false;
  // Written with the GIL held, after each step:
  State state_ = State::Zero();
  Thrusts applied_ = Thrusts::Zero(), thrusts_ = Thrusts::Zero();
  Vec3 force_ = Vec3::Zero(), torque_ = Vec3::Zero();
  Vec3 true_specific_force_ = Vec3::Zero(), specific_force_ = Vec3::Zero();
  Thrusts true_thrusts_ = Thrusts::Zero(), rotor_speeds_ = Thrusts::Zero();  // the ESC's truth and reading
  long steps_ = 0, saturated_ = 0;
};

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<Controller>(m, "Controller", R"(The scenario's controller, stepped by your own simulator.

    c = hexmpc.Controller("configs/recommended/case1.json")
    u = c.reset(0.0, x0)          # the start-up solve (17) and the command at t0
    u = c.update(t0 + dt, x)      # every control sample after that (dt = c.dt)

x is the 13-element state [x y z vx vy vz wx wy wz q0 q1 q2 q3] of (8), whatever the controller's
attitude model. It is the same solver `hexmpc run` flies. A failed update, or a non-finite
command, raises NumericalError.)")
      .def(py::init<const py::object&, const py::object&, bool>(), py::arg("scenario"),
           py::arg("set") = py::none(), py::arg("allow_large") = false)
      .def("reset", &Controller::reset, py::arg("t0"), py::arg("x0"), py::arg("specific_force") = py::none(),
           py::arg("rotor_speeds") = py::none(),
           "A fresh controller: the start-up solve at t0 from x0; returns the six thrusts [N]. With a "
           "/detector, specific_force is the accelerometer's reading (Plant.accelerometer) and, for an "
           "ESC detector, rotor_speeds the ESC telemetry's (Plant.rotor_speeds)")
      .def("update", &Controller::update, py::arg("t"), py::arg("x"), py::arg("specific_force") = py::none(),
           py::arg("rotor_speeds") = py::none(),
           "The six commanded thrusts [N] for the sample starting at t, from the measured state x (one "
           "C/GMRES update). With a /detector, its detector first sees x, specific_force (rotor_speeds) "
           "and the last command, and an isolation reconfigures the controller, as in `hexmpc run`")
      .def_property_readonly(
          "isolations", &Controller::isolations,
          "The detector's isolations so far: dicts {t, stopped_rotors, efficiency, statistic, residual_left, "
          "runner_up_stopped_rotors, runner_up_left, ambiguous_for} as the summary's detection/isolations; "
          "None without a /detector")
      .def_property_readonly("name", &Controller::name)
      .def_property_readonly(
          "dt", [](const Controller& c) { return c.scenario().controller.dt; },
          "The control sample period [s] the solver advances by at every update")
      .def_property_readonly("t", &Controller::t, "The last sample's time [s]")
      .def_property_readonly(
          "thrusts", [](const Controller& c) { return Thrusts(c.last().thrusts); }, "The last command [N]")
      .def_property_readonly(
          "status",
          [](const Controller& c) { return c.started() ? status_name(c.last().status) : "not_started"; },
          "ok, diverged or singular (the last update); not_started before reset")
      .def_property_readonly("message", [](const Controller& c) { return c.last().message; })
      .def_property_readonly(
          "opt_error", [](const Controller& c) { return c.extra("opt_error"); },
          "||F|| of the last update (the trace's opt_error), None for an open-loop controller")
      .def_property_readonly(
          "update_us", [](const Controller& c) { return c.extra("update_us"); },
          "The last update's solve time [us] (the trace's update_us)")
      .def_property_readonly("dummies", &Controller::dummies,
                             "The six dummy inputs of (19) at the last update, or None")
      .def_property_readonly("extras", &Controller::extras,
                             "Every column the controller adds to the trace, for the last update")
      .def_property_readonly(
          "scenario", [](const Controller& c) { return pyjson::from_json(c.scenario().resolved); },
          "The resolved scenario (a dict)");

  py::class_<Plant>(m, "Plant",
                    R"(The scenario's true vehicle (/plant, integrated by CVODE), with the actuators'
saturation, the sensors and the disturbances, one control sample at a time, as `hexmpc run` flies it.

    p = hexmpc.Plant(scenario)
    while not p.done:
        u = controller(p.t, p.measure())   # once per sample, before step
        p.step(u)                          # to t + dt; returns the true state)")
      .def(py::init<const py::object&, const py::object&, const std::optional<State>&>(), py::arg("scenario"),
           py::arg("set") = py::none(), py::arg("x0") = py::none())
      .def("reset", &Plant::reset, py::arg("x0") = py::none(),
           "Back to t = 0 at x0 (default: the scenario's); returns the state")
      .def("measure", &Plant::measure,
           "The sensors' reading at this sample (the true state with ideal sensors)")
      .def("step", &Plant::step, py::arg("command"),
           "Applies the six commanded thrusts through the actuators, integrates to the next sample, returns "
           "the true state")
      .def_property_readonly("t", &Plant::t, "The current sample time t_k = k dt [s]")
      .def_property_readonly("k", &Plant::k, "The current sample index")
      .def_property_readonly("dt", [](const Plant& p) { return p.scenario().simulation.dt; })
      .def_property_readonly("duration", [](const Plant& p) { return p.scenario().simulation.duration; })
      .def_property_readonly("done", &Plant::done, "The scenario's duration is reached")
      .def_property_readonly(
          "state", [](const Plant& p) { return State(p.state()); }, "The true state (13)")
      .def_property_readonly(
          "applied", [](const Plant& p) { return Thrusts(p.applied()); },
          "The rotors' set-points of the last step: the command clipped, stopped rotors at their thrust")
      .def_property_readonly(
          "thrusts", [](const Plant& p) { return Thrusts(p.thrusts()); },
          "What the rotors produce now (at t) for the last set-points (efficiency, rotor lag)")
      .def_property_readonly(
          "disturbance_force", [](const Plant& p) { return Vec3(p.force()); },
          "The last step's external force (world frame) [N]")
      .def_property_readonly(
          "disturbance_torque", [](const Plant& p) { return Vec3(p.torque()); },
          "The last step's external torque (body frame) [N m]")
      .def_property_readonly(
          "accelerometer", &Plant::accelerometer,
          "The accelerometer's reading of this sample's measure() [m/s^2, body axes] (at t = 0: after the "
          "first step(), as the closed loop reads it with the first set-points), None without "
          "/sensors/accelerometer")
      .def_property_readonly(
          "rotor_speeds", &Plant::rotor_speeds,
          "The ESC telemetry's six rotor speeds of this sample's measure() [rad/s] (at t = 0: after the "
          "first step(), as the closed loop reads it with the first set-points), None without /sensors/esc")
      .def_property_readonly("integrator_steps", &Plant::integrator_steps, "CVODE's internal steps so far")
      .def_property_readonly("saturated_samples", &Plant::saturated_samples,
                             "Steps in which the actuators clipped a working rotor's command");
}

}  // namespace hexmpc::python
