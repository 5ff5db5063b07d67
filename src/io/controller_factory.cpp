#include "io/controller_factory.hpp"

#include <cmath>

#include "io/errors.hpp"
#include "model/errors.hpp"
#include "sim/cgmres_controller.hpp"
#include "sim/open_loop.hpp"
#include "sim/registry.hpp"
#include "sim/switching_controller.hpp"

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
  const equilibrium::Result eq =
      solution ? *solution
               : equilibrium::solve_dynamic_equilibrium(model::Airframe(s.airframe), rotors, equilibrium::Settings{});
  y.equilibrium = {{"status", equilibrium::to_string(eq.status)}, {"message", eq.message}};
  if (eq.status != equilibrium::Status::found) {
    throw InputError(s.source, "/cost/yaw_rate_reference/w3bar",
                     "\"equilibrium\" asked for, but the Appendix B solver found none: " + eq.message);
  }
  y.w3bar = eq.w3bar;
  y.equilibrium["w3bar"] = eq.w3bar;
  y.equilibrium["roll"] = eq.phi;
  y.equilibrium["pitch"] = eq.theta;
  y.equilibrium["psi_dot"] = eq.psi_dot;
  y.equilibrium["J_de"] = eq.j_de;
  y.equilibrium["thrusts"] = std::vector<double>(eq.thrusts.data(), eq.thrusts.data() + 6);
  return y;
}

/// One C/GMRES controller for `rotors` stopped, with the cost `k` and the scenario's solver
/// settings (the horizon growing at `alpha`).
std::unique_ptr<sim::Controller> make_cgmres(const Scenario& s, const CostSection& k, const model::RotorFailure& rotors,
                                             const ResolvedYawRate& yaw, const std::string& path, double alpha) {
  const CgmresSection& c = s.controller.cgmres;
  const model::Airframe airframe(s.airframe);
  ocp::CostWeights w;
  w.state = to_vector<13, ocp::StateWeights>(k.state_weights);
  w.terminal_state = to_vector<13, ocp::StateWeights>(k.terminal_state_weights);
  w.input = to_vector<6, Thrusts>(k.input_weights);
  w.dummy = to_vector<6, Thrusts>(k.dummy_weights);
  ocp::References r;
  r.x_ref = to_vector<9, ocp::TranslationalReference>(k.state_reference);
  r.q_ref = to_vector<4, Vec4>(k.quaternion_reference);
  r.u_ref = to_vector<6, Thrusts>(k.input_reference);
  r.yaw_rate.enabled = yaw.enabled;
  r.yaw_rate.w3bar = yaw.w3bar;
  r.yaw_rate.t_mid = yaw.t_mid;
  solver::SolverSettings g = c.solver;
  g.alpha = alpha;
  const long updates = std::lround(s.simulation.duration / s.controller.dt) + 1;
  // The attitude model and the bound formulation are compile-time choices of the problem: one
  // instantiation per pair of registry entries.
  try {
    return sim::BoundPolicies::dispatch(c.bounds, [&](auto bound_entry) {
      using Bounds = typename decltype(bound_entry)::Type;
      const Bounds bounds(c.bound_settings);
      return sim::AttitudeModels::dispatch(c.model, [&](auto model_entry) -> std::unique_ptr<sim::Controller> {
        using Model = typename decltype(model_entry)::Type;
        return std::make_unique<sim::CgmresController<Model, Bounds>>(airframe, rotors, w, r, g, updates, bounds,
                                                                       c.model_settings);
      });
    });
  } catch (const ParameterError& e) {
    throw InputError(s.source, path, std::string(e.field()) + ": " + e.what());
  }
}

}  // namespace

std::optional<equilibrium::Result> failure_equilibrium(const Scenario& s) {
  if (s.failure.rotors.working_count() == kRotorCount) return std::nullopt;
  return equilibrium::solve_dynamic_equilibrium(model::Airframe(s.airframe), s.failure.rotors, equilibrium::Settings{});
}

ResolvedYawRate resolve_yaw_rate(const Scenario& s, const std::optional<equilibrium::Result>& eq) {
  return resolve(s, s.cost.yaw_rate, s.failure.rotors, eq ? &*eq : nullptr);
}

std::vector<std::string> feasibility_warnings(const Scenario& s, const std::optional<equilibrium::Result>& eq) {
  std::vector<std::string> out;
  if (eq && eq->status == equilibrium::Status::no_equilibrium_within_bounds) {
    out.push_back("/failure/stopped_rotors: no hover within the thrust bounds for stopped rotors " +
                  s.failure.rotors.describe() + " (Appendix B search: " + eq->message +
                  "); the run can show how the vehicle falls, not a recovery");
  }
  return out;
}

std::vector<std::string> feasibility_warnings(const Scenario& s) { return feasibility_warnings(s, failure_equilibrium(s)); }

std::unique_ptr<sim::Controller> make_controller(const Scenario& s, const ResolvedYawRate& yaw) {
  const auto& c = s.controller;
  if (c.type == ControllerType::open_loop) {
    if (c.open_loop.schedule_file) return std::make_unique<sim::ScheduledThrusts>(c.open_loop.schedule);
    return std::make_unique<sim::ConstantThrusts>(*c.open_loop.thrusts);
  }
  const double alpha = c.cgmres.solver.alpha;
  if (!s.nominal_cost) return make_cgmres(s, s.cost, s.failure.rotors, yaw, "/controller", alpha);
  // Sec. 5: the six-rotor controller flies first (NO: throughout; FTO: until the switch).
  const CostSection& n = *s.nominal_cost;
  // (The parser refuses "equilibrium" here: a six-rotor vehicle hovers without spinning.)
  const ResolvedYawRate nominal_yaw = resolve(s, n.yaw_rate, model::RotorFailure{}, nullptr);
  auto nominal = make_cgmres(s, n, model::RotorFailure{}, nominal_yaw, "/nominal_controller", alpha);
  if (!s.controller_switch.enabled) return nominal;
  // The controller switched to starts as at t = 0 (Algorithm 1, step 1), its horizon (16)
  // growing from zero at controller_switch.alpha.
  auto fault = make_cgmres(s, s.cost, s.failure.rotors, yaw, "/controller", s.controller_switch.alpha);
  return std::make_unique<sim::SwitchingController>(std::move(nominal), std::move(fault), s.controller_switch.time);
}

}  // namespace hexmpc::io
