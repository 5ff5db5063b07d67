#include "io/controller_factory.hpp"

#include <cmath>

#include "io/errors.hpp"
#include "io/paper_tables.hpp"
#include "io/recovery_judge.hpp"
#include "io/scenario_sections.hpp"
#include "model/errors.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

template <std::size_t N, class V>
V to_vector(const std::array<double, N>& a) {
  V v;
  for (std::size_t i = 0; i < N; ++i) v[static_cast<Eigen::Index>(i)] = a[i];
  return v;
}

// Eq. (22) for a controller with the reference `in`, designed for `rotors` stopped; `solution` is
// their Appendix B solution when already solved (needed only for "equilibrium").
ResolvedYawRate resolve(const Scenario& s, const YawRateReference& in, const model::RotorFailure& rotors,
                        const equilibrium::Result* solution) {
  ResolvedYawRate y;
  y.enabled = in.enabled;
  y.w3bar = in.w3bar;
  y.t_mid = in.t_mid;
  if (!in.enabled || !in.from_equilibrium) return y;
  // An image of case 6 or 7 takes the case's own solution (scenario.hpp's YawRateReference).
  const bool of_case = in.equilibrium_of_case > 0;
  const model::RotorFailure solved_for =
      of_case ? model::RotorFailure::paper_case(in.equilibrium_of_case) : rotors;
  const equilibrium::Result eq = solution && !of_case
                                     ? *solution
                                     : equilibrium::solve_dynamic_equilibrium(
                                           model::Airframe(s.airframe), solved_for, equilibrium::Settings{});
  y.equilibrium = {{"status", equilibrium::to_string(eq.status)}, {"message", eq.message}};
  if (of_case) {
    y.equilibrium["of_case"] = in.equilibrium_of_case;
    y.equilibrium["reversed"] = in.reversed;
  }
  if (eq.status != equilibrium::Status::found) {
    throw InputError(s.source, "/cost/yaw_rate_reference/w3bar",
                     "\"equilibrium\" asked for, but the Appendix B solver found none: " + eq.message);
  }
  y.w3bar = in.reversed ? -eq.w3bar : eq.w3bar;
  y.equilibrium["w3bar"] = y.w3bar;
  y.equilibrium["roll"] = eq.phi;
  y.equilibrium["pitch"] = eq.theta;
  y.equilibrium["psi_dot"] = in.reversed ? -eq.psi_dot : eq.psi_dot;  // roll, pitch, thrusts: of_case's
  y.equilibrium["J_de"] = eq.j_de;
  y.equilibrium["thrusts"] = std::vector<double>(eq.thrusts.data(), eq.thrusts.data() + 6);
  return y;
}

ocp::CostWeights cost_weights(const CostSection& cost) {
  ocp::CostWeights w;
  w.state = to_vector<13, ocp::StateWeights>(cost.state_weights);
  w.terminal_state = to_vector<13, ocp::StateWeights>(cost.terminal_state_weights);
  w.input = to_vector<6, Thrusts>(cost.input_weights);
  w.dummy = to_vector<6, Thrusts>(cost.dummy_weights);
  return w;
}

ocp::References references(const CostSection& cost, const ResolvedYawRate& yaw) {
  ocp::References r;
  r.x_ref = to_vector<9, ocp::TranslationalReference>(cost.state_reference);
  r.q_ref = to_vector<4, Vec4>(cost.quaternion_reference);
  r.u_ref = to_vector<6, Thrusts>(cost.input_reference);
  r.yaw_rate.enabled = yaw.enabled;
  r.yaw_rate.w3bar = yaw.w3bar;
  r.yaw_rate.t_mid = yaw.t_mid;
  return r;
}

/// One controller of the scenario's type for `rotors` stopped, with the cost `cost` and the
/// scenario's settings (a C/GMRES horizon growing at `alpha`).
ControllerSpec controller_spec(const Scenario& s, const CostSection& cost, const model::RotorFailure& rotors,
                               const ResolvedYawRate& yaw, const std::string& path, double alpha) {
  ControllerSpec spec;
  spec.type = s.controller.type;
  spec.source = s.source;
  spec.path = path;
  spec.settings = s.controller;
  spec.settings.cgmres.solver.alpha = alpha;
  spec.airframe = s.airframe;
  spec.rotors = rotors;
  spec.weights = cost_weights(cost);
  spec.references = references(cost, yaw);
  spec.updates = sim::sample_count(s.simulation) + 1;
  return spec;
}

}  // namespace

std::optional<equilibrium::Result> failure_equilibrium(const Scenario& s) {
  if (s.failure.rotors.working_count() == kRotorCount) return std::nullopt;
  return equilibrium::solve_dynamic_equilibrium(model::Airframe(s.airframe), s.failure.rotors,
                                                equilibrium::Settings{});
}

ResolvedYawRate resolve_yaw_rate(const Scenario& s, const std::optional<equilibrium::Result>& eq) {
  return resolve(s, s.cost.yaw_rate, s.failure.rotors, eq ? &*eq : nullptr);
}

std::vector<std::string> feasibility_warnings(const Scenario& s,
                                              const std::optional<equilibrium::Result>& eq) {
  std::vector<std::string> out;
  if (eq && eq->status == equilibrium::Status::no_equilibrium_within_bounds) {
    out.push_back("/failure/stopped_rotors: no hover within the thrust bounds for stopped rotors " +
                  s.failure.rotors.describe() + " (Appendix B search: " + eq->message +
                  "); the run can show how the vehicle falls, not a recovery");
  }
  return out;
}

std::vector<std::string> feasibility_warnings(const Scenario& s) {
  return feasibility_warnings(s, failure_equilibrium(s));
}

namespace {

/// The controller for a set of stopped rotors a detector isolated: /cost's when it is the set /cost
/// is designed for, else the set's defaults (the paper case it is an image of, io/paper_tables.hpp's
/// set_design) with the recommended yaw rate of configs/recommended/: case 6's class spins at -11.2
/// rad/s (negated for a mirror image), not at its Appendix B rate, which the forward-Euler prediction
/// at N = 50 does not follow (paper-notes). A yaw-rate reference that needs an Appendix B solution the
/// solver cannot find is left out (the controller then holds the yaw rate at 0); a default
/// reference's sigmoid (22) is shifted to rise from the isolation time t.
ControllerSpec isolated_set_spec(const Scenario& s, const ResolvedYawRate& yaw,
                                 const model::RotorFailure& rotors, double t) {
  const double alpha = s.detector.alpha;
  if (rotors.stopped_rotors() == s.failure.rotors.stopped_rotors())
    return controller_spec(s, s.cost, rotors, yaw, "/controller", alpha);
  FailureSection f;
  f.rotors = rotors;
  CostSection cost = sections::read_cost(ObjectReader(json::object(), s.source, "/cost"), s.airframe, f);
  const SetDesign sd = set_design(rotors, s.airframe.mass, s.airframe.gravity);
  if (sd.symmetry.paper_case == 6) {
    cost.yaw_rate.from_equilibrium = false;
    cost.yaw_rate.equilibrium_of_case = 0;
    cost.yaw_rate.w3bar = (sd.symmetry.yaw_reversed ? -1.0 : 1.0) * kRecommendedCase6YawRate;
  }
  ResolvedYawRate y;
  try {
    y = resolve(s, cost.yaw_rate, rotors, nullptr);
  } catch (const InputError&) {
    y = ResolvedYawRate{};
  }
  y.t_mid += t;  // the sigmoid (22) of a default reference rises from the isolation, as from t = 0
  return controller_spec(s, cost, rotors, y, "/controller", alpha);
}

}  // namespace

ControllerPlan plan_controllers(const Scenario& s, const ResolvedYawRate& yaw) {
  ControllerPlan plan;
  const double alpha = s.controller.cgmres.solver.alpha;
  if (s.detector.enabled) {
    DetectorPlan& d = plan.detector.emplace();
    d.model = s.airframe;
    d.kind = s.detector.type == DetectorType::oracle ? DetectorPlan::Kind::oracle
             : s.detector.type == DetectorType::esc  ? DetectorPlan::Kind::esc
                                                     : DetectorPlan::Kind::wrench;
    d.events = s.failure.events;
    d.settings = s.detector.wrench;
    d.esc = s.detector.esc;
    d.dt = s.controller.dt;
    if (s.nominal_cost) {
      plan.detector->spec_for = [s, yaw](const model::RotorFailure& rotors, double t) {
        return isolated_set_spec(s, yaw, rotors, t);
      };
    }
  }
  if (!s.nominal_cost) {
    plan.primary = controller_spec(s, s.cost, s.failure.rotors, yaw, "/controller", alpha);
    return plan;
  }
  // Sec. 5: the six-rotor controller flies first. (The parser refuses "equilibrium" in its yaw-rate
  // reference: a six-rotor vehicle hovers without spinning.)
  const ResolvedYawRate nominal_yaw = resolve(s, s.nominal_cost->yaw_rate, model::RotorFailure{}, nullptr);
  plan.nominal =
      controller_spec(s, *s.nominal_cost, model::RotorFailure{}, nominal_yaw, "/nominal_controller", alpha);
  // The controller designed for the failure flies from the switch, its horizon (16) growing from
  // zero at controller_switch.alpha.
  plan.primary = controller_spec(s, s.cost, s.failure.rotors, yaw, "/controller",
                                 s.controller_switch.enabled ? s.controller_switch.alpha : alpha);
  if (s.controller_switch.enabled) plan.switch_time = s.controller_switch.time;
  return plan;
}

std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw) {
  return build_controller(plan_controllers(s, yaw));
}

RunPlan resolve_run(const Scenario& s) {
  RunPlan plan;
  const auto eq = failure_equilibrium(s);  // one Appendix B solve for the warnings and Eq. (22)
  plan.warnings = feasibility_warnings(s, eq);
  plan.yaw = resolve_yaw_rate(s, eq);
  plan.controller = plan_controllers(s, plan.yaw);
  plan.vehicle = resolve_vehicle(s);
  plan.judge = judge_plan(s);
  plan.output = {s.failure, s.controller_switch, s.plant_given, s.output, s.resolved, s.source};
  return plan;
}

VehiclePlan resolve_vehicle(const Scenario& s) {
  VehiclePlan plan;
  plan.plant = s.plant;
  // The true rotors' range: the plant's (the controller's bounds (18) are /airframe's).
  plan.actuators = {s.failure.events, s.plant.airframe.u_min, s.plant.airframe.u_max,
                    s.failure.stopped_thrust, s.recovery.t_settle};
  plan.loop = s.simulation;
  if (has_in_flight_failure(s)) plan.loop.windows = failure_windows(s);
  plan.reference.position =
      Vec3(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  plan.reference.window = s.recovery.window;
  plan.x0 = s.initial_state.x;
  return plan;
}

sim::Actuators build_actuators(const ActuatorSpec& a) {
  return sim::Actuators(a.failures, a.u_min, a.u_max, a.stopped, a.settle_time);
}

sim::TraceSchema trace_schema(const ControllerPlan& controller, const sim::ClosedLoopSettings& loop,
                              const sim::PlantSettings& plant) {
  return sim::trace_schema(controller_trace_columns(controller), loop.sensors, plant.disturbance.active());
}

}  // namespace hexmpc::io
