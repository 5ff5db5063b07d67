#include "io/controller_methods.hpp"

#include <stdexcept>

#include "sim/oracle_detector.hpp"
#include "sim/reconfiguring_controller.hpp"
#include "sim/switching_controller.hpp"

namespace hexmpc::io {

const ControllerMethod& controller_method(ControllerType type) {
  for (const auto method : kControllerMethods) {
    if (method().type == type) return method();
  }
  throw std::logic_error("controller_method: no entry for this controller type");
}

std::unique_ptr<sim::FailureDetector> build_detector(const DetectorPlan& d) {
  switch (d.kind) {
    case DetectorPlan::Kind::oracle:
      return std::make_unique<sim::OracleDetector>(d.events);
    case DetectorPlan::Kind::esc:
      return std::make_unique<sim::EscDetector>(model::Airframe(d.model), d.esc, d.dt);
    case DetectorPlan::Kind::wrench:
      break;
  }
  return std::make_unique<sim::WrenchDetector>(model::Airframe(d.model), d.settings, d.dt);
}

std::unique_ptr<sim::Controller> build_controller(const ControllerPlan& plan) {
  const auto make = [](const ControllerSpec& spec) { return controller_method(spec.type).make(spec); };
  if (plan.detector) {
    // Issue 27: the first controller flies until the detector isolates; then the isolated set's.
    const DetectorPlan& d = *plan.detector;
    sim::ReconfiguringController::Builder build;
    if (d.spec_for) {
      build = [make, spec_for = d.spec_for](const sim::Isolation& iso) {
        return make(spec_for(iso.stopped, iso.t));
      };
    }
    return std::make_unique<sim::ReconfiguringController>(make(plan.nominal ? *plan.nominal : plan.primary),
                                                          build_detector(d), std::move(build));
  }
  if (!plan.nominal) return make(plan.primary);
  // Sec. 5: the six-rotor controller flies first (NO: throughout; FTO: until the switch).
  auto nominal = make(*plan.nominal);
  if (!plan.switch_time) return nominal;
  // The controller switched to starts as at t = 0 (Algorithm 1, step 1), its horizon (16)
  // growing from zero at controller_switch.alpha.
  return std::make_unique<sim::SwitchingController>(std::move(nominal), make(plan.primary),
                                                    *plan.switch_time);
}

sim::TraceSchema controller_trace_columns(const ControllerPlan& plan) {
  const ControllerSpec& first = plan.nominal ? *plan.nominal : plan.primary;
  sim::TraceSchema columns = controller_method(first.type).trace_columns(first);
  if (plan.nominal && plan.switch_time) columns.push_back(sim::SwitchingController::switch_column());
  if (plan.detector) {
    columns.push_back(sim::SwitchingController::switch_column());
    if (plan.detector->kind == DetectorPlan::Kind::wrench)
      sim::append(columns, sim::WrenchDetector::columns());
    if (plan.detector->kind == DetectorPlan::Kind::esc) sim::append(columns, sim::EscDetector::columns());
  }
  return columns;
}

double controller_memory_bytes(const ControllerPlan& plan) {
  const auto bytes = [](const ControllerSpec& spec) {
    return controller_method(spec.type).memory_bytes(spec);
  };
  if (plan.detector && plan.nominal && plan.detector->spec_for) {
    // The nominal controller and one for each isolation (at most three stopped rotors, so three).
    ControllerSpec largest = plan.primary;  // one rotor stopped: the largest decision layout
    largest.rotors = model::RotorFailure::stopped({6});
    return bytes(*plan.nominal) + 3.0 * bytes(largest);
  }
  if (!plan.nominal) return bytes(plan.primary);
  if (!plan.switch_time) return bytes(*plan.nominal);  // NO: the nominal controller alone
  return bytes(*plan.nominal) + bytes(plan.primary);   // both controllers of a switch exist for the whole run
}

}  // namespace hexmpc::io
