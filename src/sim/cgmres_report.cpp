#include "sim/cgmres_report.hpp"

#include <algorithm>
#include <cmath>

namespace hexmpc::sim {

void CorrectionStats::add(double t, const solver::CorrectionResult& c) {
  ++samples;
  steps += c.steps;
  gmres_iterations += c.gmres_iterations;
  if (!c.converged) ++not_converged;
  max_steps = std::max(max_steps, c.steps);
  if (c.final_norm > max_final_norm || !std::isfinite(c.final_norm)) {
    max_final_norm = c.final_norm;
    max_final_norm_t = t;
  }
  if (first_t < 0.0) first_t = t;
  last_t = t;
}

void GmresStats::add(const solver::GmresResult& g) {
  if (updates == 0 || g.iterations < min_iterations) min_iterations = g.iterations;
  max_iterations = std::max(max_iterations, g.iterations);
  ++updates;
  iterations += g.iterations;
  if (!g.reached_tolerance) ++not_reached;  // (reported only with a tolerance)
}

namespace {

ReportValue time_or_null(long count, double t) { return count > 0 ? ReportValue(t) : ReportValue(nullptr); }
ReportValue name(std::string_view s) { return std::string(s); }

void add_corrections(const CgmresReport& r, Report& out) {
  const solver::SolverSettings& settings = r.settings;
  const CorrectionStats& k = r.corrections;
  const std::string at = settings.method == solver::Method::converged ? "solve/" : "safeguard/";
  out.insert(out.end(), {{at + "samples", "", k.samples},
                         {at + "steps", "", k.steps},
                         {at + "gmres_iterations", "", k.gmres_iterations},
                         {at + "max_steps", "", static_cast<long>(k.max_steps)},
                         {at + "not_converged", "", k.not_converged},
                         {at + "max_final_opt_error", "", k.max_final_norm},
                         {at + "max_final_opt_error_t", "s", k.max_final_norm_t},
                         {at + "first_t", "s", time_or_null(k.samples, k.first_t)},
                         {at + "last_t", "s", time_or_null(k.samples, k.last_t)}});
  if (settings.method == solver::Method::converged) {
    out.push_back({"solve/tolerance", "", settings.solve_tolerance});
  } else {
    out.push_back({"safeguard/threshold", "", settings.safeguard_threshold});
    out.push_back({"safeguard/max_corrections", "", static_cast<long>(settings.safeguard_corrections)});
  }
}

}  // namespace

Report report_figures(const CgmresReport& r) {
  const solver::SolverSettings& settings = r.settings;
  Report out = {{"model", "", r.model},
                {"layout", "", r.stage_layout},
                {"bounds", "", r.bounds},
                {"preconditioner", "", name(name_of(solver::kPreconditionerNames, settings.preconditioner))},
                {"working_rotors", "", static_cast<long>(r.working_rotors)},
                {"decision_dimension", "", static_cast<long>(r.decision_dimension)},
                {"initial_solve/status", "", std::string(solver::to_string(r.initial.status))},
                {"initial_solve/converged", "", r.initial.converged},
                {"initial_solve/iterations", "", static_cast<long>(r.initial.iterations)},
                {"initial_solve/residual_norm", "", r.initial.residual_norm},
                {"initial_solve/optimality_error", "", r.initial.optimality_error},
                {"updates", "", r.updates},
                {"max_opt_error", "", r.max_optimality_error},
                {"max_opt_error_t", "s", r.max_optimality_error_t},
                {"method", "", name(name_of(solver::kMethodNames, settings.method))},
                {"shooting", "", name(name_of(solver::kShootingNames, settings.shooting))}};
  const GmresStats& g = r.gmres;
  out.insert(out.end(), {{"gmres/kmax", "", static_cast<long>(settings.kmax)},
                         {"gmres/iterations_mean", "",
                          g.updates > 0 ? ReportValue(static_cast<double>(g.iterations) / g.updates)
                                        : ReportValue(nullptr)},
                         {"gmres/iterations_min", "", static_cast<long>(g.min_iterations)},
                         {"gmres/iterations_max", "", static_cast<long>(g.max_iterations)}});
  if (settings.gmres_tolerance > 0.0) {
    out.push_back({"gmres/tolerance", "", settings.gmres_tolerance});
    out.push_back({"gmres/not_reached", "", g.not_reached});
  }
  if (settings.shooting == solver::Shooting::multiple) {
    out.push_back({"max_defect", "", r.max_defect_norm});
    out.push_back({"max_defect_t", "s", r.max_defect_norm_t});
  }
  if (settings.step_limit > 0.0) {
    out.push_back({"step_limit/limit", "", settings.step_limit});
    out.push_back({"step_limit/limited_updates", "", r.step_limited});
  }
  if (settings.restart_threshold > 0.0) {
    out.insert(out.end(), {{"restart/threshold", "", settings.restart_threshold},
                           {"restart/restarts", "", r.restarts},
                           {"restart/first_t", "s", time_or_null(r.restarts, r.first_restart_t)},
                           {"restart/last_t", "s", time_or_null(r.restarts, r.last_restart_t)}});
  }
  if (solver::corrections_enabled(settings)) add_corrections(r, out);
  return out;
}

TraceSchema cgmres_trace_columns(const solver::SolverSettings& settings, std::string_view dummy_unit) {
  TraceSchema c;
  for (int i = 1; i <= kRotorCount; ++i)
    c.push_back({"u" + std::to_string(i) + "_dummy", std::string(dummy_unit), ""});
  c.push_back({"opt_error", "", ""});  // ||F(U, x, t)||_2 of (13) after the update
  c.push_back({"update_us", "us", ""});
  if (settings.gmres_tolerance > 0.0) c.push_back({"gmres_iterations", "", ""});  // of (15), <= kmax
  if (solver::corrections_enabled(settings)) {
    c.push_back({"newton_steps", "", ""});
    c.push_back({"corrected_opt_error", "", ""});
  }
  if (settings.shooting == solver::Shooting::multiple) c.push_back({"shooting_defect", "", ""});
  if (settings.prediction_diagnostics) {
    c.push_back({"horizon_T", "s", ""});
    c.push_back({"pred_q_norm_max", "", ""});
    c.push_back({"pred_q_norm_min", "", ""});
  }
  for (auto& column : c) column.source = "controller";
  return c;
}

}  // namespace hexmpc::sim
