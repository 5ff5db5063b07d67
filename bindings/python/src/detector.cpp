// hexmpc.Detector: the scenario's failure detector (/detector) alone, fed sample by sample by the
// user's own loop, beside a Controller or any other controller (issue 27). It is built by the same
// function as the one `hexmpc run` reconfigures on (io::build_detector), in the controller's model.
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <type_traits>
#include <variant>

#include "common.hpp"
#include "io/controller_factory.hpp"
#include "io/run_scenario.hpp"

namespace hexmpc::python {

using State = sim::Controller::State;

py::dict isolation_dict(const sim::Isolation& iso) {
  py::dict e;
  e["t"] = iso.t;
  e["stopped_rotors"] = iso.stopped.stopped_rotors();
  e["efficiency"] = std::vector<double>(iso.efficiency.begin(), iso.efficiency.end());
  e["statistic"] = iso.statistic;
  e["residual_left"] = iso.residual_left;  // as the summary's detection/isolations
  e["runner_up_stopped_rotors"] =
      iso.runner_up.working_count() == kRotorCount ? py::none() : py::cast(iso.runner_up.stopped_rotors());
  e["runner_up_left"] = std::isnan(iso.runner_up_left) ? py::none() : py::cast(iso.runner_up_left);
  e["ambiguous_for"] = iso.ambiguous_for;
  e["revises"] = iso.revises;
  return e;
}

namespace {

class Detector {
 public:
  Detector(const py::object& scenario, const py::object& set) : s_(load_scenario(scenario, set)) {
    const io::RunPlan plan = io::resolve_run(s_);
    if (!plan.controller.detector) {
      throw py::value_error(
          s_.source + ": /detector: this scenario has none (give /detector, e.g. {\"type\": \"wrench\"})");
    }
    plan_ = *plan.controller.detector;
    reset();
  }

  void reset() {
    const std::lock_guard<std::mutex> lock(busy_);
    detector_ = io::build_detector(plan_);
    columns_ = sim::column_names(detector_->trace_columns());
    values_.assign(columns_.size(), std::numeric_limits<double>::quiet_NaN());
    t_ = -std::numeric_limits<double>::infinity();
  }

  bool observe(double t, const State& x, const std::optional<Vec3>& specific_force, const Thrusts& command,
               const std::optional<Thrusts>& rotor_speeds) {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock) throw std::runtime_error("Detector.observe: in use by another thread");
    if (!(t > t_)) {
      throw py::value_error("Detector.observe: t = " + std::to_string(t) +
                            " s is not after the last sample's");
    }
    if (plan_.needs_specific_force() && !specific_force)
      throw py::value_error("the wrench detector needs specific_force=plant.accelerometer");
    if (plan_.needs_rotor_speeds() && !rotor_speeds)
      throw py::value_error("the ESC detector needs rotor_speeds=plant.rotor_speeds");
    const Vec3 none = Vec3::Zero();
    bool isolated = false;
    std::vector<double> values(columns_.size(), 0.0);
    {
      py::gil_scoped_release release;
      isolated = detector_->observe({t, &x, specific_force ? &*specific_force : &none, &command,
                                     rotor_speeds ? &*rotor_speeds : nullptr});
      sim::RowCursor cursor(values.data(), values.size());
      detector_->trace_values(cursor);
      cursor.finish();
    }
    values_ = std::move(values);
    t_ = t;
    return isolated;
  }

  py::list isolations() const {
    py::list out;
    for (const auto& iso : detector_->isolations()) out.append(isolation_dict(iso));
    return out;
  }
  py::list alarms() const {
    py::list out;
    for (const auto& a : detector_->alarms()) {
      py::dict e;
      e["t"] = a.t;
      e["statistic"] = a.statistic;
      e["cleared"] = a.cleared;
      out.append(e);
    }
    return out;
  }
  py::dict values() const {
    py::dict d;
    for (std::size_t i = 0; i < columns_.size(); ++i) d[py::str(columns_[i])] = values_[i];
    return d;
  }
  py::dict figures() const {
    py::dict d;
    for (const auto& e : detector_->figures())
      std::visit(
          [&](const auto& v) {
            if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::nullptr_t>)
              d[py::str(e.name)] = py::none();
            else
              d[py::str(e.name)] = v;
          },
          e.value);
    return d;
  }
  std::string name() const { return detector_->name(); }
  double dt() const { return plan_.dt; }

 private:
  io::Scenario s_;
  io::DetectorPlan plan_;
  std::unique_ptr<sim::FailureDetector> detector_;
  std::vector<std::string> columns_;
  std::vector<double> values_;
  double t_ = -std::numeric_limits<double>::infinity();
  std::mutex busy_;
};

}  // namespace

void bind_detector(py::module_& m) {
  py::class_<Detector>(m, "Detector", R"(The scenario's failure detector (/detector) alone, sample by sample.

    d = hexmpc.Detector("configs/detection/fto.json")
    isolated = d.observe(t, x, specific_force, command)   # every control sample
    # (an ESC detector: d.observe(t, x, command=command, rotor_speeds=plant.rotor_speeds))

x is the state the controller sees (its gyro: x[6:9]), specific_force the accelerometer's reading
(Plant.accelerometer), command the six thrusts commanded over the sample that ends at t. It only
watches: what flies on an isolation is yours to decide (Controller reconfigures by itself). The
detector of `hexmpc run`, in the controller's model of the vehicle (/airframe, not /plant).)")
      .def(py::init<const py::object&, const py::object&>(), py::arg("scenario"), py::arg("set") = py::none())
      .def("reset", &Detector::reset, "A fresh detector: no alarm, no isolation")
      .def("observe", &Detector::observe, py::arg("t"), py::arg("x"), py::arg("specific_force") = py::none(),
           py::arg("command") = Thrusts::Zero(), py::arg("rotor_speeds") = py::none(),
           "One sample; True when it isolated a failure at it. t must increase from call to call")
      .def_property_readonly("isolations", &Detector::isolations,
                             "dicts {t, stopped_rotors, efficiency, statistic, residual_left, "
                             "runner_up_stopped_rotors, runner_up_left, ambiguous_for}, as the summary's")
      .def_property_readonly("alarms", &Detector::alarms, "dicts {t, statistic, cleared}")
      .def_property_readonly("values", &Detector::values,
                             "The last sample's trace columns (det_statistic, det_r_thrust, ...): a dict")
      .def_property_readonly("figures", &Detector::figures,
                             "Its settings and statistics, as the summary's detection block")
      .def_property_readonly("name", &Detector::name)
      .def_property_readonly("dt", &Detector::dt, "The sample period it was built for [s]");
}

}  // namespace hexmpc::python
