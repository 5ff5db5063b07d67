#include "sim/cgmres_report.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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

/// The median of v (NaN when empty); v is a copy, reordered.
double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

ReportValue finite_or_null(double v) { return std::isfinite(v) ? ReportValue(v) : ReportValue(nullptr); }

/// The run's median time per evaluation of F over its updates on `path` (NaN without any).
double median_us_per_evaluation(const CgmresReport& r, solver::UpdatePath path) {
  std::vector<double> per;
  per.reserve(r.update_us.size());
  for (std::size_t k = 0; k < r.update_us.size(); ++k) {
    if (r.update_path[k] == path && r.update_evaluations[k] > 0)
      per.push_back(r.update_us[k] / r.update_evaluations[k]);
  }
  return median_of(std::move(per));
}

/// The time per evaluation a path's figures are read at: its own updates' median where it ran,
/// else that of the run's common path (continuation; converged for the converged reference),
/// which underestimates the corrections' paths: their longer GMRES orthogonalises against more
/// vectors per evaluation. NaN when neither ran. `from` gets the path it came from.
double rate_for(const CgmresReport& r, solver::UpdatePath path, solver::UpdatePath& from) {
  from = path;
  const double own = median_us_per_evaluation(r, path);
  if (std::isfinite(own)) return own;
  from = r.settings.method == solver::Method::converged ? solver::UpdatePath::converged
                                                        : solver::UpdatePath::continuation;
  return median_us_per_evaluation(r, from);
}

/// The updates that took `path`: their times, and the most evaluations one took.
struct PathUpdates {
  std::vector<double> us;
  long most_evaluations = 0;
};
PathUpdates updates_on(const CgmresReport& r, solver::UpdatePath path) {
  PathUpdates out;
  for (std::size_t k = 0; k < r.update_us.size(); ++k) {
    if (r.update_path[k] != path) continue;
    out.us.push_back(r.update_us[k]);
    out.most_evaluations = std::max<long>(out.most_evaluations, r.update_evaluations[k]);
  }
  return out;
}

/// paths/NAME/... for every path the settings allow (report_figures()).
void add_paths(const CgmresReport& r, Report& out) {
  for (const auto& [path, path_name] : solver::kUpdatePathNames) {
    if (!solver::path_possible(r.settings, path)) continue;
    const PathUpdates on = updates_on(r, path);
    const solver::PathCap cap = solver::path_cap(r.settings, path);
    const std::string at = "paths/" + std::string(path_name) + "/";
    const long count = static_cast<long>(on.us.size());
    out.insert(out.end(),
               {{at + "updates", "", count},
                {at + "evaluations_max", "", count > 0 ? ReportValue(on.most_evaluations) : nullptr},
                {at + "cap_evaluations", "", cap.evaluations}});
    if (cap.stage_newton_iterations > 0)
      out.push_back({at + "cap_stage_newton", "", cap.stage_newton_iterations});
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
  add_paths(r, out);
  return out;
}

Report report_timing(const CgmresReport& r) {
  Report out;
  for (const auto& [path, path_name] : solver::kUpdatePathNames) {
    if (!solver::path_possible(r.settings, path)) continue;
    const PathUpdates on = updates_on(r, path);
    solver::UpdatePath from = path;
    const double rate = rate_for(r, path, from);
    const double estimate = static_cast<double>(solver::path_cap(r.settings, path).evaluations) * rate;
    const double largest = on.us.empty() ? std::nan("") : *std::max_element(on.us.begin(), on.us.end());
    const std::string at = "paths/" + std::string(path_name) + "/";
    out.insert(out.end(),
               {{at + "median_us", "us", finite_or_null(median_of(on.us))},
                {at + "max_us", "us", finite_or_null(largest)},
                {at + "us_per_evaluation", "us", finite_or_null(rate)},
                {at + "us_per_evaluation_from", "",
                 std::isfinite(rate) ? name(name_of(solver::kUpdatePathNames, from)) : ReportValue(nullptr)},
                {at + "cap_estimate_us", "us", finite_or_null(estimate)},
                {at + "cap_fits_dt", "",
                 std::isfinite(estimate) ? ReportValue(estimate < r.settings.dt * 1e6) : nullptr}});
  }
  if (r.largest_update_index < 0) return out;
  const auto k = static_cast<std::size_t>(r.largest_update_index);
  const double evaluations = r.update_evaluations[k];
  solver::UpdatePath from = r.update_path[k];
  const double rate = rate_for(r, r.update_path[k], from);
  out.insert(out.end(),
             {{"largest_update/us", "us", r.update_us[k]},
              {"largest_update/t", "s", r.largest_update_t},
              {"largest_update/path", "", name(name_of(solver::kUpdatePathNames, r.update_path[k]))},
              {"largest_update/evaluations", "", static_cast<long>(evaluations)},
              {"largest_update/us_per_evaluation", "us", finite_or_null(rate)},
              {"largest_update/unexplained_us", "us", finite_or_null(r.update_us[k] - evaluations * rate)}});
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
