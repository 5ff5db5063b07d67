#include "equilibrium/local_solve.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hexmpc::equilibrium::detail {

namespace {

// Epigraph objective: minimise s (B.18 with s >= |u_i - u_mean|).
double objective(unsigned nv, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + nv, 0.0);
    grad[nv - 1] = 1.0;
  }
  return x[nv - 1];
}

// (B.16)-(B.17) as four equality constraints; grad is row-major m x nv.
void equalities(unsigned m, double* result, unsigned nv, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const EquilibriumProblem*>(data);
  const Eigen::VectorXd z = p.z_of(x);
  const Eigen::Vector4d r = p.c->residual(z);
  for (unsigned i = 0; i < m; ++i) result[i] = r[i];
  if (grad) {
    const Eigen::MatrixXd J = p.c->jacobian(z);
    const int skip = 3 - p.offset();
    for (unsigned i = 0; i < m; ++i) {
      for (unsigned j = 0; j + 1 < nv; ++j) grad[i * nv + j] = J(i, skip + static_cast<int>(j));
      grad[i * nv + nv - 1] = 0.0;
    }
  }
}

// Epigraph constraints u_i - u_mean - s <= 0 and u_mean - u_i - s <= 0.
void inequalities(unsigned m, double* result, unsigned nv, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const EquilibriumProblem*>(data);
  const int o = p.offset();
  const double s = x[nv - 1];
  if (grad) std::fill(grad, grad + m * nv, 0.0);
  for (int k = 0; k < p.n; ++k) {
    const double d = x[o + k] - p.u_mean;
    const unsigned up = static_cast<unsigned>(2 * k), lo = up + 1;
    result[up] = d - s;
    result[lo] = -d - s;
    if (grad) {
      grad[up * nv + static_cast<unsigned>(o + k)] = 1.0;
      grad[up * nv + nv - 1] = -1.0;
      grad[lo * nv + static_cast<unsigned>(o + k)] = -1.0;
      grad[lo * nv + nv - 1] = -1.0;
    }
  }
}

// Newton projection onto (B.16)-(B.17): minimum-norm steps over the variables not on a bound;
// a variable that would leave its box is clamped and frozen. Returns the final max |residual|.
double polish(const EquilibriumConstraints& c, const ThrustBox& b, bool level_static, Eigen::VectorXd& z) {
  const Eigen::Index nz = z.size();
  std::vector<bool> free(static_cast<std::size_t>(nz), true);
  if (level_static)
    for (int i = 0; i < 3; ++i) free[static_cast<std::size_t>(i)] = false;
  double best = c.residual(z).cwiseAbs().maxCoeff();
  for (int iter = 0; iter < 60 && best > 1e-15; ++iter) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < nz; ++i)
      if (free[static_cast<std::size_t>(i)]) idx.push_back(i);
    if (idx.empty()) break;
    const Eigen::MatrixXd J = c.jacobian(z);
    Eigen::MatrixXd JF(4, static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) JF.col(static_cast<Eigen::Index>(k)) = J.col(idx[k]);
    const Eigen::VectorXd step = JF.completeOrthogonalDecomposition().solve(-c.residual(z));
    Eigen::VectorXd trial = z;
    bool clamped = false;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const Eigen::Index i = idx[k];
      trial[i] += step[static_cast<Eigen::Index>(k)];
      if (trial[i] < b.lower[i] || trial[i] > b.upper[i]) {
        trial[i] = std::clamp(trial[i], b.lower[i], b.upper[i]);
        free[static_cast<std::size_t>(i)] = false;
        clamped = true;
      }
    }
    const double r = c.residual(trial).cwiseAbs().maxCoeff();
    if (r < best || clamped) {
      z = trial;
      best = r;
    } else {
      break;  // no progress: rounding level reached
    }
  }
  return c.residual(z).cwiseAbs().maxCoeff();
}

}  // namespace

double j_de_of(const Eigen::VectorXd& z, double u_mean) {
  return (z.tail(z.size() - 3).array() - u_mean).abs().maxCoeff();  // (B.18)
}

LocalResult solve_from(const EquilibriumProblem& p, const ThrustBox& b, const Settings& s,
                       const Eigen::VectorXd& z0) {
  const int nv = p.size();
  const int o = p.offset();
  std::vector<double> x(static_cast<std::size_t>(nv)), lb(x.size()), ub(x.size());
  for (int i = 0; i < o + p.n; ++i) {
    const Eigen::Index zi = 3 - o + i;
    const auto ui = static_cast<std::size_t>(i);
    x[ui] = std::clamp(z0[zi], b.lower[zi], b.upper[zi]);
    lb[ui] = b.lower[zi];
    ub[ui] = b.upper[zi];
  }
  const double u_span = b.upper[3] - b.lower[3];
  lb.back() = 0.0;
  ub.back() = u_span;
  x.back() = std::min(u_span, j_de_of(p.z_of(x.data()), p.u_mean));

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(nv));
  nlopt_set_min_objective(opt, objective, nullptr);
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  const double eq_tol[4] = {1e-12, 1e-12, 1e-12, 1e-12};
  nlopt_add_equality_mconstraint(opt, 4, equalities, const_cast<EquilibriumProblem*>(&p), eq_tol);
  const std::vector<double> in_tol(static_cast<std::size_t>(2 * p.n), 1e-12);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(2 * p.n), inequalities,
                                   const_cast<EquilibriumProblem*>(&p), in_tol.data());
  nlopt_set_xtol_rel(opt, s.xtol_rel);
  nlopt_set_ftol_abs(opt, s.ftol_abs);
  nlopt_set_maxeval(opt, s.max_evaluations);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);

  LocalResult r;
  r.z = p.z_of(x.data());
  for (Eigen::Index i = 0; i < r.z.size(); ++i) {
    if (!std::isfinite(r.z[i])) return r;
  }
  r.max_residual = polish(*p.c, b, p.level_static, r.z);
  r.j_de = j_de_of(r.z, p.u_mean);
  const bool stopped_on_criterion =
      (code > 0 && code != NLOPT_MAXEVAL_REACHED && code != NLOPT_MAXTIME_REACHED) ||
      code == NLOPT_ROUNDOFF_LIMITED;
  r.converged = stopped_on_criterion && r.max_residual <= s.residual_tolerance;
  return r;
}

}  // namespace hexmpc::equilibrium::detail
