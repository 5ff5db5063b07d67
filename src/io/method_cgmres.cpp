// The C/GMRES method (io/method_cgmres.hpp, Algorithm 1): its settings read, written and
// documented through its field lists, the cost check of the dummy-input bounds (19), and the
// controller built for a pair of registry entries (attitude model, bound formulation).
#include "io/method_cgmres.hpp"

#include <algorithm>

#include "io/controller_methods.hpp"
#include "io/errors.hpp"
#include "model/errors.hpp"
#include "ocp/decision_layout.hpp"
#include "sim/cgmres_controller.hpp"

namespace hexmpc::io {

namespace {

// --- the scenario -------------------------------------------------------------------------------

// Defaults: Table 5 (solver/solver_settings.hpp). dim U bounds the Krylov dimensions.
void read(ObjectReader& r, const ControllerReadContext& context, ControllerSection& section) {
  CgmresSection& cgmres = section.cgmres;
  solver::SolverSettings& solver = cgmres.solver;
  read_fields(r, cgmres, fields::kCgmres);
  read_fields(r, solver, fields::kSolver);
  const long dim = 3L * solver.N * context.rotors.working_count();
  if (solver.kmax > dim)
    r.fail("kmax",
           "expected kmax <= dim U = " + std::to_string(dim) + ", got " + std::to_string(solver.kmax));
  if (solver.correction_kmax > dim) {
    r.fail("correction_kmax", "expected correction_kmax <= dim U = " + std::to_string(dim) + ", got " +
                                  std::to_string(solver.correction_kmax));
  }
  if (!(solver.gmres_tolerance >= 0.0 && solver.gmres_tolerance < 1.0)) {
    const json* given = r.get("gmres_tolerance");
    r.fail("gmres_tolerance", "expected 0 (off: kmax iterations) or a number in (0, 1), got " +
                                  (given ? given->dump() : std::to_string(solver.gmres_tolerance)));
  }
  read_fields(r, cgmres.bound_settings, fields::kBoundSettings);
  read_fields(r, cgmres.model_settings, fields::kModelSettings);
  solver.dt = section.dt;
}

void write(const ControllerSection& section, nlohmann::json& out) {
  const CgmresSection& cgmres = section.cgmres;
  write_fields(out, cgmres, fields::kCgmres);
  write_fields(out, cgmres.solver, fields::kSolver);
  write_fields(out, cgmres.bound_settings, fields::kBoundSettings);
  write_fields(out, cgmres.model_settings, fields::kModelSettings);
}

bool owns_key(const std::string& key) {
  return has_field(fields::kCgmres, key) || has_field(fields::kSolver, key) ||
         has_field(fields::kBoundSettings, key) || has_field(fields::kModelSettings, key);
}

void document(std::vector<SettingDoc>& rows) {
  append_field_docs(rows, "/controller", fields::kCgmres);
  append_field_docs(rows, "/controller", fields::kSolver);
  append_field_docs(rows, "/controller", fields::kBoundSettings);
  append_field_docs(rows, "/controller", fields::kModelSettings);
}

// The dummy-input bounds (19) fix each working rotor's multiplier by 2 mu u' = r' (dH/du' = 0), so
// r' = 0 gives mu u' = 0: mu = 0 while the bound is inactive, and a singular stage block
// (u' = mu = 0) when it becomes active. The weights of the stopped rotors are not used. The
// Fischer-Burmeister bounds need no weight (their 3x3 rotor block has a positive determinant for
// any r >= 0).
void check_cost(const ControllerSection& section, const CostSection& cost, const model::RotorFailure& rotors,
                const std::string& file, const std::string& cost_path) {
  if (section.cgmres.bounds != ocp::BoundFormulation::dummy) return;
  for (int i = 1; i <= kRotorCount; ++i) {
    const double r_dummy = cost.dummy_weights[static_cast<std::size_t>(i - 1)];
    if (rotors.is_working(i) && !(r_dummy > 0.0)) {
      throw InputError(file, cost_path + "/dummy_weights/" + std::to_string(i - 1),
                       "expected r'_" + std::to_string(i) + " > 0: rotor " + std::to_string(i) +
                           " works (stopped: " + rotors.describe() +
                           ") and the dummy-input bounds (19) set its multiplier by 2 mu u' = r', so r' = 0 "
                           "makes the update singular where the bound becomes active. Weights written for "
                           "another stopped set? Give r' > 0 for every working rotor, drop /cost to take the "
                           "defaults for this set, or use /controller/bounds = \"fischer_burmeister\"");
    }
  }
}

// --- the controller -----------------------------------------------------------------------------

sim::TraceSchema trace_columns(const ControllerSpec& spec) {
  const CgmresSection& cgmres = spec.settings.cgmres;
  const std::string_view dummy_unit = sim::BoundPolicies::dispatch(
      cgmres.bounds, [](auto entry) { return decltype(entry)::Type::dummy_unit; });
  return sim::cgmres_trace_columns(cgmres.solver, dummy_unit);
}

// The owners size the memory: the controller object, the solver's buffers
// (solver::CgmresSolver::required_bytes, which tests/solver/test_solver_memory.cpp checks against
// the bytes its construction really allocates) and the controller's per-update record (time,
// path, evaluations).
double memory_bytes(const ControllerSpec& spec) {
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
  // The report's per-update figures (time, path, evaluations), reserved up front.
  const double per_update =
      static_cast<double>(sim::kReportBytesPerUpdate * static_cast<std::size_t>(std::max(0L, spec.updates)));
  return static_cast<double>(solver_bytes) + per_update;
}

std::string size_figures(const ControllerSpec& spec) {
  const solver::SolverSettings& solver = spec.settings.cgmres.solver;
  return "N = " + std::to_string(solver.N) + ", kmax = " + std::to_string(solver.kmax);
}

std::unique_ptr<sim::Controller> make(const ControllerSpec& spec) {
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

ControllerMethod entry() {
  ControllerMethod m;
  m.type = ControllerType::cgmres;
  m.read = &read;
  m.write = &write;
  m.owns_key = &owns_key;
  m.document = &document;
  m.check_cost = &check_cost;
  m.judged = true;
  m.flies_nominal = true;
  m.trace_columns = &trace_columns;
  m.memory_bytes = &memory_bytes;
  m.size_figures = &size_figures;
  m.size_advice = "lower /controller/N or /controller/kmax";
  m.make = &make;
  return m;
}

}  // namespace

const ControllerMethod& cgmres_method() {
  static const ControllerMethod method = entry();
  return method;
}

}  // namespace hexmpc::io
