#include "solver/solver_settings.hpp"

#include <cmath>
#include <string>

#include "model/errors.hpp"

namespace hexmpc::solver {
namespace {

void require_positive(double v, const char* field) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw ParameterError(std::string("/") + field, std::string(field) + " must be positive and finite");
  }
}

}  // namespace

void validate(const SolverSettings& s, int decision_dimension) {
  if (s.N < 1) throw ParameterError("/N", "N must be at least 1");
  require_positive(s.Tf, "Tf");
  require_positive(s.alpha, "alpha");
  require_positive(s.zeta, "zeta");
  require_positive(s.dt, "dt");
  require_positive(s.fd_step, "fd_step");
  require_positive(s.newton_tolerance, "newton_tolerance");
  require_positive(s.residual_limit, "residual_limit");
  if (s.newton_max_iterations < 1) {
    throw ParameterError("/newton_max_iterations", "newton_max_iterations must be at least 1");
  }
  require_positive(s.solve_tolerance, "solve_tolerance");
  require_positive(s.safeguard_threshold, "safeguard_threshold");
  if (!std::isfinite(s.step_limit) || s.step_limit < 0.0) {
    throw ParameterError("/step_limit", "step_limit must be finite and >= 0 (0: off)");
  }
  if (!std::isfinite(s.restart_threshold) || s.restart_threshold < 0.0) {
    throw ParameterError("/restart_threshold", "restart_threshold must be finite and >= 0 (0: off)");
  }
  if (!std::isfinite(s.gmres_tolerance) || s.gmres_tolerance < 0.0 || s.gmres_tolerance >= 1.0) {
    throw ParameterError("/gmres_tolerance", "gmres_tolerance must be 0 (off: kmax iterations) or in (0, 1)");
  }
  if (s.solve_max_iterations < 1) {
    throw ParameterError("/solve_max_iterations", "solve_max_iterations must be at least 1");
  }
  if (s.safeguard_corrections < 0) {
    throw ParameterError("/safeguard_corrections", "safeguard_corrections must be at least 0");
  }
  if (s.correction_kmax < 1 || s.correction_kmax > decision_dimension) {
    throw ParameterError("/correction_kmax", "correction_kmax must be between 1 and dim U = " +
                                                 std::to_string(decision_dimension));
  }
  if (s.kmax < 1 || s.kmax > decision_dimension) {
    throw ParameterError("/kmax", "kmax must be between 1 and dim U = " + std::to_string(decision_dimension));
  }
}

}  // namespace hexmpc::solver
