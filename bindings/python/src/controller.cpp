// hexmpc.Controller and hexmpc.Plant: the closed loop of sim/closed_loop.cpp taken apart, so that a
// user's own simulator can fly the controller, or a Python loop can fly the CLI's plant. Both are
// built from a scenario by the same functions as `hexmpc run` (io/controller_factory.hpp).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "common.hpp"
#include "io/controller_factory.hpp"
#include "sim/actuators.hpp"
#include "sim/disturbances.hpp"
#include "sim/plant.hpp"
#include "sim/sensors.hpp"

namespace hexmpc::python {

namespace {

using State = sim::Controller::State;

const char* status_name(sim::ControllerStatus s) {
  switch (s) {
    case sim::ControllerStatus::ok: return "ok";
    case sim::ControllerStatus::diverged: return "diverged";
    case sim::ControllerStatus::singular: return "singular";
  }
  return "unknown";
}

/// The scenario's controller, one sample at a time (Algorithm 1).
class Controller {
 public:
  Controller(const py::object& scenario, const py::object& set) : s_(load_scenario(scenario, set)) {
    const auto eq = io::failure_equilibrium(s_);
    for (const auto& w : io::feasibility_warnings(s_, eq)) warn(s_.source + ": " + w);
    yaw_ = io::resolve_yaw_rate(s_, eq);
    controller_ = io::make_controller(s_, yaw_);
    columns_ = controller_->extra_columns();
  }

  /// A fresh controller: the start-up solve of (17) at t0 from x0 (step 1) and its command.
  py::array_t<double> reset(double t0, const py::object& x0) {
    controller_ = io::make_controller(s_, yaw_);
    started_ = false;
    return step(t0, x0);
  }

  /// The command for the sample starting at t from the measured state x (steps 2-4).
  py::array_t<double> update(double t, const py::object& x) {
    if (!started_) throw py::value_error("Controller.update before Controller.reset(t0, x0), which runs the start-up solve");
    if (!(t > t_)) {
      throw py::value_error("Controller.update: t = " + std::to_string(t) + " s is not after the last sample's " +
                            std::to_string(t_) + " s");
    }
    return step(t, x);
  }

  const io::Scenario& scenario() const { return s_; }
  const sim::ControlOutput& last() const { return out_; }
  double t() const { return t_; }
  bool started() const { return started_; }
  const std::string name() const { return controller_->name(); }
  /// The controller's own trace column, None when it has none (an open-loop controller).
  py::object extra(const std::string& column) const {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (columns_[i] == column) return started_ ? py::cast(extra_[i]) : py::none();
    }
    return py::none();
  }
  py::dict extras() const {
    py::dict d;
    for (std::size_t i = 0; i < columns_.size(); ++i) d[py::str(columns_[i])] = started_ ? extra_[i] : std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  py::object dummies() const {
    if (!started_ || columns_.empty() || columns_[0] != "u1_dummy") return py::none();
    py::array_t<double> a(6);
    for (int i = 0; i < 6; ++i) a.mutable_at(i) = extra_[static_cast<std::size_t>(i)];
    return a;
  }

 private:
  py::array_t<double> step(double t, const py::object& x_arg) {
    const State x = from_numpy<State>(x_arg, "x");
    {
      py::gil_scoped_release release;
      out_ = controller_->control(t, x);
    }
    started_ = true;
    t_ = t;
    extra_.assign(columns_.size(), 0.0);
    controller_->extra_values(extra_.data());
    if (out_.status != sim::ControllerStatus::ok) {
      raise_with_result(errors().numerical, controller_->name() + " at t = " + std::to_string(t) + " s: " + out_.message,
                        py::none());
    }
    return to_numpy(out_.thrusts);
  }

  io::Scenario s_;
  io::ResolvedYawRate yaw_;
  std::unique_ptr<sim::Controller> controller_;
  std::vector<std::string> columns_;
  std::vector<double> extra_;
  sim::ControlOutput out_;
  bool started_ = false;
  double t_ = -std::numeric_limits<double>::infinity();
};

/// The scenario's true vehicle (/plant) under the actuators' saturation, with its sensors and
/// disturbances, one control sample at a time, exactly as `hexmpc run` steps it.
class Plant {
 public:
  Plant(const py::object& scenario, const py::object& set, const py::object& x0) : s_(load_scenario(scenario, set)) {
    samples_ = std::llround(s_.simulation.duration / s_.simulation.dt);
    reset(x0);
  }

  py::array_t<double> reset(const py::object& x0) {
    const State x = x0.is_none() ? s_.initial_state.x : from_numpy<State>(x0, "x0");
    actuators_.emplace(s_.failure.rotors, s_.plant.airframe.u_min, s_.plant.airframe.u_max, s_.failure.stopped_thrust,
                       s_.recovery.t_settle, s_.failure.time);
    plant_ = std::make_unique<sim::CvodePlant>(s_.plant, s_.simulation.integrator, 0.0, x);
    disturbances_.emplace(s_.plant.disturbance, s_.simulation.dt);
    sensors_.emplace(s_.simulation.sensors, s_.simulation.dt);
    k_ = 0;
    measured_ = false;
    applied_ = Thrusts::Zero();
    return to_numpy(x);
  }

  /// The sample time t_k = k dt (the last one: the duration).
  double time(long k) const { return k == samples_ ? s_.simulation.duration : static_cast<double>(k) * s_.simulation.dt; }
  double t() const { return time(k_); }
  long k() const { return k_; }
  bool done() const { return k_ >= samples_; }
  const io::Scenario& scenario() const { return s_; }
  const sim::CvodePlant& cvode() const { return *plant_; }
  const Thrusts& applied() const { return applied_; }
  const sim::Disturbances& disturbances() const { return *disturbances_; }
  const sim::Actuators& actuators() const { return *actuators_; }

  /// The sensors' reading at this sample (the true state with ideal sensors). Once per sample.
  py::array_t<double> measure() {
    if (measured_ && !s_.simulation.sensors.ideal) {
      throw py::value_error("Plant.measure: already measured at this sample (the sensors draw their noise once per sample)");
    }
    measured_ = true;
    return to_numpy(sensors_->measure(t(), plant_->state()));
  }

  /// Applies the command through the actuators at t_k, holds it with the sample's disturbance
  /// and integrates to t_k+1. Returns the true state there.
  py::array_t<double> step(const py::object& command) {
    if (done()) throw py::value_error("Plant.step: the scenario's duration is over (Plant.done)");
    if (!measured_ && !s_.simulation.sensors.ideal) {
      throw py::value_error("Plant.step: call Plant.measure() first at every sample (the sensors keep a history)");
    }
    if (!measured_) sensors_->measure(t(), plant_->state());  // ideal: keeps the history all the same
    const Thrusts u = from_numpy<Thrusts>(command, "command");
    applied_ = actuators_->apply(t(), u);
    if (s_.plant.disturbance.active()) disturbances_->next();
    try {
      py::gil_scoped_release release;
      plant_->advance(time(k_ + 1), applied_, disturbances_->force(), disturbances_->torque());
    } catch (const sim::IntegratorError& e) {
      raise_with_result(errors().integrator, e.what(), py::none());
    }
    ++k_;
    measured_ = false;
    return to_numpy(plant_->state());
  }

 private:
  io::Scenario s_;
  long samples_ = 0, k_ = 0;
  std::optional<sim::Actuators> actuators_;
  std::unique_ptr<sim::CvodePlant> plant_;
  std::optional<sim::Disturbances> disturbances_;
  std::optional<sim::Sensors> sensors_;
  Thrusts applied_ = Thrusts::Zero();
  bool measured_ = false;
};

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<Controller>(m, "Controller", R"(The scenario's controller, stepped by your own simulator.

    c = hexmpc.Controller("configs/recommended/case1.json")
    u = c.reset(0.0, x0)          # the start-up solve (17) and the command at t0
    u = c.update(t0 + dt, x)      # every control sample after that (dt = c.dt)

x is the 13-element state [x y z vx vy vz wx wy wz q0 q1 q2 q3] of (8), whatever the controller's
attitude model. It is the same solver `hexmpc run` flies. A failed update raises NumericalError.)")
      .def(py::init<const py::object&, const py::object&>(), py::arg("scenario"), py::arg("set") = py::none())
      .def("reset", &Controller::reset, py::arg("t0"), py::arg("x0"),
           "A fresh controller: the start-up solve at t0 from x0; returns the six thrusts [N]")
      .def("update", &Controller::update, py::arg("t"), py::arg("x"),
           "The six commanded thrusts [N] for the sample starting at t, from the measured state x (one C/GMRES update)")
      .def_property_readonly("name", &Controller::name)
      .def_property_readonly("dt", [](const Controller& c) { return c.scenario().controller.dt; },
                             "The control sample period [s] the solver advances by at every update")
      .def_property_readonly("t", &Controller::t, "The last sample's time [s]")
      .def_property_readonly("thrusts", [](const Controller& c) { return to_numpy(c.last().thrusts); }, "The last command [N]")
      .def_property_readonly("status", [](const Controller& c) { return c.started() ? status_name(c.last().status) : "not_started"; },
                             "ok, diverged or singular (the last update); not_started before reset")
      .def_property_readonly("message", [](const Controller& c) { return c.last().message; })
      .def_property_readonly("opt_error", [](const Controller& c) { return c.extra("opt_error"); },
                             "||F|| of the last update (the trace's opt_error), None for an open-loop controller")
      .def_property_readonly("update_us", [](const Controller& c) { return c.extra("update_us"); },
                             "The last update's solve time [us] (the trace's update_us)")
      .def_property_readonly("dummies", &Controller::dummies, "The six dummy inputs of (19) at the last update, or None")
      .def_property_readonly("extras", &Controller::extras, "Every column the controller adds to the trace, for the last update")
      .def_property_readonly("scenario", [](const Controller& c) { return pyjson::from_json(c.scenario().resolved); },
                             "The resolved scenario (a dict)");

  py::class_<Plant>(m, "Plant", R"(The scenario's true vehicle (/plant, integrated by CVODE), with the actuators'
saturation, the sensors and the disturbances, one control sample at a time, as `hexmpc run` flies it.

    p = hexmpc.Plant(scenario)
    while not p.done:
        u = controller(p.t, p.measure())   # once per sample, before step
        p.step(u)                          # to t + dt; returns the true state)")
      .def(py::init<const py::object&, const py::object&, const py::object&>(), py::arg("scenario"),
           py::arg("set") = py::none(), py::arg("x0") = py::none())
      .def("reset", &Plant::reset, py::arg("x0") = py::none(), "Back to t = 0 at x0 (default: the scenario's); returns the state")
      .def("measure", &Plant::measure, "The sensors' reading at this sample (the true state with ideal sensors)")
      .def("step", &Plant::step, py::arg("command"),
           "Applies the six commanded thrusts through the actuators, integrates to the next sample, returns the true state")
      .def_property_readonly("t", &Plant::t, "The current sample time t_k = k dt [s]")
      .def_property_readonly("k", &Plant::k, "The current sample index")
      .def_property_readonly("dt", [](const Plant& p) { return p.scenario().simulation.dt; })
      .def_property_readonly("duration", [](const Plant& p) { return p.scenario().simulation.duration; })
      .def_property_readonly("done", &Plant::done, "The scenario's duration is reached")
      .def_property_readonly("state", [](const Plant& p) { return to_numpy(p.cvode().state()); }, "The true state (13)")
      .def_property_readonly("applied", [](const Plant& p) { return to_numpy(p.applied()); },
                             "The rotors' set-points of the last step: the command clipped, stopped rotors at their thrust")
      .def_property_readonly("thrusts", [](const Plant& p) { return to_numpy(p.cvode().rotor_thrusts(p.applied())); },
                             "What the rotors produce now for those set-points (efficiency, rotor lag)")
      .def_property_readonly("disturbance_force", [](const Plant& p) { return to_numpy(p.disturbances().force()); })
      .def_property_readonly("disturbance_torque", [](const Plant& p) { return to_numpy(p.disturbances().torque()); })
      .def_property_readonly("integrator_steps", [](const Plant& p) { return p.cvode().steps(); })
      .def_property_readonly("saturated_samples", [](const Plant& p) { return p.actuators().saturation().saturated_samples; });
}

}  // namespace hexmpc::python
