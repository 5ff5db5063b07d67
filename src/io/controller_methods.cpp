#include "io/controller_methods.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "io/errors.hpp"
#include "model/errors.hpp"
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
  const std::string_view dummy_unit =
      sim::BoundPolicies::dispatch(cgmres.bounds, [](auto entry) { return decltype(entry)::Type::dummy_unit; });
  return sim::cgmres_trace_columns(cgmres.solver, dummy_unit);
}

// The horizon's reference parameters (ocp::StageReference) per stage, with room to spare.
constexpr double kStageReferenceBytes = 256.0;

double cgmres_memory(const ControllerSpec& spec) {
  const solver::SolverSettings& solver = spec.settings.cgmres.solver;
  const double nw = spec.rotors.working_count();
  const double N = solver.N, kmax = solver.kmax;
  const double m = 3.0 * nw;   // stage dimension ([u, u', mu] or [u, nu_lo, nu_hi] of the working rotors)
  const double dim = N * m;    // dim U
  double doubles = 0.0;
  doubles += dim * (kmax + 1.0);          // the Krylov basis V of GMRES
  doubles += (kmax + 1.0) * kmax;         // its Hessenberg matrix H
  doubles += 4.0 * kmax + 1.0;            // Givens rotations, g, y
  doubles += 9.0 * dim;                   // U, U_dot, U_trial, U_shifted, F, F_shifted, r0; GMRES w and r0
  doubles += 2.0 * 13.0 * (N + 1.0);      // predicted states and costates on the horizon
  doubles += (6.0 + 13.0 + 7.0) * N;      // per stage: thrusts, state-cost gradient, kinematics
  if (solver.preconditioner == solver::Preconditioner::stage_block) {
    doubles += dim * kmax;                // the preconditioned basis Z = M^-1 V of GMRES
    doubles += 9.0 * N * nw;              // the inverse 3x3 rotor blocks of M
  }
  if (solver::corrections_enabled(solver)) {
    const double kc = solver.correction_kmax;  // the Newton-GMRES corrections' own GMRES and buffers
    doubles += dim * (kc + 1.0) + (kc + 1.0) * kc + 4.0 * kc + 1.0 + 6.0 * dim;
    if (solver.preconditioner == solver::Preconditioner::stage_block) doubles += dim * kc;
  }
  doubles += static_cast<double>(spec.updates);  // update_us: one time per update, reserved up front
  return doubles * kDoubleBytes + 2.0 * (N + 1.0) * kStageReferenceBytes;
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
      return sim::AttitudeModels::dispatch(cgmres.model, [&](auto model_entry) -> std::unique_ptr<sim::Controller> {
        using Model = typename decltype(model_entry)::Type;
        return std::make_unique<sim::CgmresController<Model, Bounds>>(
            airframe, spec.rotors, spec.weights, spec.references, cgmres.solver, spec.updates, bounds, cgmres.model_settings);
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
  return std::make_unique<sim::SwitchingController>(std::move(nominal), make(plan.primary), *plan.switch_time);
}

sim::TraceSchema controller_trace_columns(const ControllerPlan& plan) {
  const ControllerSpec& first = plan.nominal ? *plan.nominal : plan.primary;
  sim::TraceSchema columns = controller_method(first.type).trace_columns(first);
  if (plan.nominal && plan.switch_time) columns.push_back(sim::SwitchingController::switch_column());
  return columns;
}

double controller_memory_bytes(const ControllerPlan& plan) {
  const auto bytes = [](const ControllerSpec& spec) { return controller_method(spec.type).memory_bytes(spec); };
  if (!plan.nominal) return bytes(plan.primary);
  if (!plan.switch_time) return bytes(*plan.nominal);  // NO: the nominal controller alone
  return bytes(*plan.nominal) + bytes(plan.primary);   // both controllers of a switch exist for the whole run
}

}  // namespace hexmpc::io
