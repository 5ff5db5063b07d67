#include "io/controller_methods.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "io/errors.hpp"
#include "model/errors.hpp"
#include "ocp/decision_layout.hpp"
#include "sim/cgmres_controller.hpp"
#include "sim/open_loop.hpp"
#include "sim/registry.hpp"
#include "sim/switching_controller.hpp"

namespace hexmpc::io {

namespace {

constexpr double kDoubleBytes = 8.0;

// --- open loop: constant thrusts, or a schedule -------------------------------------------------

sim::TraceSchema open_loop_columns(const ControllerSpec&) { return {}; }

double open_loop_memory(const ControllerSpec& spec) {
  const auto& schedule = spec.settings.open_loop.schedule;
  return kDoubleBytes * static_cast<double>(schedule.t.size() * (1 + kRotorCount));  // its copy of the rows
}

std::string open_loop_size_figures(const ControllerSpec& spec) {
  return std::to_string(spec.settings.open_loop.schedule.t.size()) + " schedule rows";
}

std::unique_ptr<sim::Controller> make_open_loop(const ControllerSpec& spec) {
  const OpenLoopSection& o = spec.settings.open_loop;
  if (o.schedule_file) return std::make_unique<sim::ScheduledThrusts>(o.schedule);
  return std::make_unique<sim::ConstantThrusts>(*o.thrusts);
}

// --- C/GMRES (Algorithm 1) ----------------------------------------------------------------------

sim::TraceSchema cgmres_columns(const ControllerSpec& spec) {
  const CgmresSection& cgmres = spec.settings.cgmres;
  const std::string_view dummy_unit = sim::BoundPolicies::dispatch(
      cgmres.bounds, [](auto entry) { return decltype(entry)::Type::dummy_unit; });
  return sim::cgmres_trace_columns(cgmres.solver, dummy_unit);
}

// The owners size the memory: the controller object, the solver's buffers
// (solver::CgmresSolver::required_bytes, which tests/solver/test_solver_memory.cpp checks against
// the bytes its construction really allocates) and the controller's per-update record of times.
double cgmres_memory(const ControllerSpec& spec) {
  const CgmresSection& cgmres = spec.settings.cgmres;
  const ocp::DecisionLayout layout(spec.rotors);
  const std::size_t solver_bytes = sim::BoundPolicies::dispatch(cgmres.bounds, [&](auto bound_entry) {
    using Bounds = typename decltype(bound_entry)::Type;
    return sim::AttitudeModels::dispatch(cgmres.model, [&](auto model_entry) {
      using Model = typename decltype(model_entry)::Type;
      using Problem = ocp::Problem<Model, Bounds>;
      // The controller object (its problem and the solver's fixed-size parts) and the solver's buffers.
      return sizeof(sim::CgmresController<Model, Bounds>) +
             solver::CgmresSolver<Problem>::required_bytes(cgmres.solver, layout.stage_dimension(),
                                                           layout.working_count());
    });
  });
  const double update_times =
      kDoubleBytes * static_cast<double>(std::max(0L, spec.updates));  // reserved up front
  return static_cast<double>(solver_bytes) + update_times;
}

std::string cgmres_size_figures(const ControllerSpec& spec) {
  const solver::SolverSettings& solver = spec.settings.cgmres.solver;
  return "N = " + std::to_string(solver.N) + ", kmax = " + std::to_string(solver.kmax);
}

std::unique_ptr<sim::Controller> make_cgmres(const ControllerSpec& spec) {
  const CgmresSection& cgmres = spec.settings.cgmres;
  const model::Airframe airframe(spec.airframe);
  // The attitude model and the bound formulation are compile-time choices of the problem: one
  // instantiation per pair of registry entries.
  try {
    return sim::BoundPolicies::dispatch(cgmres.bounds, [&](auto bound_entry) {
      using Bounds = typename decltype(bound_entry)::Type;
      const Bounds bounds(cgmres.bound_settings);
      return sim::AttitudeModels::dispatch(cgmres.model,
                                           [&](auto model_entry) -> std::unique_ptr<sim::Controller> {
                                             using Model = typename decltype(model_entry)::Type;
                                             return std::make_unique<sim::CgmresController<Model, Bounds>>(
                                                 airframe, spec.rotors, spec.weights, spec.references,
                                                 cgmres.solver, spec.updates, bounds, cgmres.model_settings);
                                           });
    });
  } catch (const ParameterError& e) {
    throw InputError(spec.source, spec.path, std::string(e.field()) + ": " + e.what());
  }
}

// --- the table ----------------------------------------------------------------------------------

constexpr std::array<ControllerMethod, 2> kMethods{{
    {ControllerType::open_loop, &open_loop_columns, &open_loop_memory, &open_loop_size_figures,
     "use a schedule of fewer rows", &make_open_loop},
    {ControllerType::cgmres, &cgmres_columns, &cgmres_memory, &cgmres_size_figures,
     "lower /controller/N or /controller/kmax", &make_cgmres},
}};
static_assert(kMethods.size() == kControllerTypeNames.size(), "every /controller/type has a method entry");

}  // namespace

const ControllerMethod& controller_method(ControllerType type) {
  for (const auto& m : kMethods) {
    if (m.type == type) return m;
  }
  throw std::logic_error("controller_method: no entry for this controller type");
}

std::unique_ptr<sim::Controller> build_controller(const ControllerPlan& plan) {
  const auto make = [](const ControllerSpec& spec) { return controller_method(spec.type).make(spec); };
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
  return columns;
}

double controller_memory_bytes(const ControllerPlan& plan) {
  const auto bytes = [](const ControllerSpec& spec) {
    return controller_method(spec.type).memory_bytes(spec);
  };
  if (!plan.nominal) return bytes(plan.primary);
  if (!plan.switch_time) return bytes(*plan.nominal);  // NO: the nominal controller alone
  return bytes(*plan.nominal) + bytes(plan.primary);   // both controllers of a switch exist for the whole run
}

}  // namespace hexmpc::io
