#include "equilibrium/dynamic_equilibrium.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "model/errors.hpp"

namespace hexmpc::equilibrium {

const char* to_string(Status s) {
  switch (s) {
    case Status::found:
      return "found";
    case Status::no_equilibrium_within_bounds:
      return "no_equilibrium_within_bounds";
    case Status::static_hover_exists:
      return "static_hover_exists";
  }
  return "?";
}

const char* to_string(DragForm d) {
  switch (d) {
    case DragForm::yaw_rate_w3:
      return "omega3";
    case DragForm::euler_psi_dot:
      return "psidot";
  }
  return "?";
}

// (B.15): w_de = psi_dot [-sin theta, sin phi cos theta, cos phi cos theta].
Vec3 body_rates(double phi, double theta, double psi_dot) {
  return psi_dot * Vec3(-std::sin(theta), std::sin(phi) * std::cos(theta), std::cos(phi) * std::cos(theta));
}

EquilibriumConstraints::EquilibriumConstraints(const model::Airframe& airframe,
                                               const model::RotorFailure& failure, DragForm drag)
    : working_(failure.working_rotors()),
      T_w_(3, static_cast<Eigen::Index>(working_.size())),
      inertia_(airframe.inertia()),
      gamma_(airframe.drag_coefficient()),
      weight_(airframe.mass() * airframe.gravity()),
      drag_(drag) {
  for (std::size_t k = 0; k < working_.size(); ++k) {
    T_w_.col(static_cast<Eigen::Index>(k)) = airframe.thrust_to_torque().col(working_[k] - 1);
  }
}

Thrusts EquilibriumConstraints::thrusts(const Eigen::VectorXd& z) const {
  Thrusts u = Thrusts::Zero();  // stopped rotors give exactly 0 (Sec. 2.2)
  for (std::size_t k = 0; k < working_.size(); ++k) u[working_[k] - 1] = z[3 + static_cast<Eigen::Index>(k)];
  return u;
}

Eigen::Vector4d EquilibriumConstraints::residual(const Eigen::VectorXd& z) const {
  const double phi = z[0], theta = z[1], psi_dot = z[2];
  const Eigen::VectorXd u = z.tail(z.size() - 3);
  const Vec3 w = body_rates(phi, theta, psi_dot);                           // (B.15)
  const double yaw_rate = drag_ == DragForm::yaw_rate_w3 ? w[2] : psi_dot;  // tau_r3 = -gamma * this
  Eigen::Vector4d c;
  c.head<3>() = T_w_ * u - w.cross(inertia_ * w);              // (B.16): T u = w x I w - tau_r
  c[2] -= gamma_ * yaw_rate;                                   // + tau_r, tau_r = [0 0 -gamma yaw_rate]
  c[3] = u.sum() * std::cos(phi) * std::cos(theta) - weight_;  // (B.17)
  return c;
}

Eigen::MatrixXd EquilibriumConstraints::jacobian(const Eigen::VectorXd& z) const {
  const double phi = z[0], theta = z[1], psi_dot = z[2];
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  const Vec3 a(-st, sf * ct, cf * ct);  // w = psi_dot a (B.15)
  const Vec3 w = psi_dot * a;
  Mat3 dw;  // dw / d[phi, theta, psi_dot]
  dw.col(0) = psi_dot * Vec3(0.0, cf * ct, -sf * ct);
  dw.col(1) = psi_dot * Vec3(-ct, -sf * st, -cf * st);
  dw.col(2) = a;
  // d(w x I w)/dw = [w]x I - [I w]x.
  Mat3 skew_w, skew_Iw;
  const Vec3 Iw = inertia_ * w;
  skew_w << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  skew_Iw << 0, -Iw[2], Iw[1], Iw[2], 0, -Iw[0], -Iw[1], Iw[0], 0;
  const Mat3 dgyro = skew_w * inertia_ - skew_Iw;

  const Eigen::Index n = T_w_.cols();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4, 3 + n);
  J.block<3, 3>(0, 0) = -dgyro * dw;
  if (drag_ == DragForm::yaw_rate_w3) {
    J.block<1, 3>(2, 0) -= gamma_ * dw.row(2);
  } else {
    J(2, 2) -= gamma_;
  }
  J.block(0, 3, 3, n) = T_w_;
  const double sum_u = z.tail(n).sum();
  J(3, 0) = -sum_u * sf * ct;
  J(3, 1) = -sum_u * cf * st;
  J.block(3, 3, 1, n).setConstant(cf * ct);
  return J;
}

namespace {

// Data of the NLopt callbacks. Variables x = [phi, theta, psi_dot, u_w..., s] in the spinning
// problem, x = [u_w..., s] in the level static hover (phi = theta = psi_dot = 0).
struct Problem {
  const EquilibriumConstraints* c = nullptr;
  bool level_static = false;
  double u_mean = 0;
  int n = 0;  // working rotors

  int offset() const { return level_static ? 0 : 3; }
  int size() const { return offset() + n + 1; }
  Eigen::VectorXd z_of(const double* x) const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(3 + n);
    for (int i = 0; i < offset() + n; ++i) z[3 - offset() + i] = x[i];
    return z;
  }
};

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
  const auto& p = *static_cast<const Problem*>(data);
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
  const auto& p = *static_cast<const Problem*>(data);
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

struct Bounds {
  Eigen::VectorXd lower, upper;  // over z = [phi, theta, psi_dot, u_w...]
};

// Newton projection onto (B.16)-(B.17): minimum-norm steps over the variables not on a bound;
// a variable that would leave its box is clamped and frozen. Returns the final max |residual|.
double polish(const EquilibriumConstraints& c, const Bounds& b, bool level_static, Eigen::VectorXd& z) {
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

struct LocalResult {
  Eigen::VectorXd z;
  double j_de = std::numeric_limits<double>::infinity();
  double max_residual = std::numeric_limits<double>::infinity();
  bool converged = false;
};

double j_de_of(const Eigen::VectorXd& z, double u_mean) {
  return (z.tail(z.size() - 3).array() - u_mean).abs().maxCoeff();  // (B.18)
}

LocalResult solve_from(const Problem& p, const Bounds& b, const Settings& s, const Eigen::VectorXd& z0) {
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
  nlopt_add_equality_mconstraint(opt, 4, equalities, const_cast<Problem*>(&p), eq_tol);
  const std::vector<double> in_tol(static_cast<std::size_t>(2 * p.n), 1e-12);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(2 * p.n), inequalities,
                                   const_cast<Problem*>(&p), in_tol.data());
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

void validate(const Settings& s) {
  if (s.starts < 1) throw ParameterError("/starts", "expected at least 1 start");
  if (!(s.max_psi_dot > 0) || !std::isfinite(s.max_psi_dot))
    throw ParameterError("/max_psi_dot", "expected a positive bound");
  if (!(s.min_psi_dot > 0) || !(s.min_psi_dot < s.max_psi_dot))
    throw ParameterError("/min_psi_dot", "expected 0 < min_psi_dot < max_psi_dot");
  if (!(s.start_psi_dot_min > 0) || !(s.start_psi_dot_max >= s.start_psi_dot_min))
    throw ParameterError("/start_psi_dot_min", "expected 0 < start_psi_dot_min <= start_psi_dot_max");
  if (!(s.residual_tolerance > 0)) throw ParameterError("/residual_tolerance", "expected > 0");
  if (s.max_evaluations < 1) throw ParameterError("/max_evaluations", "expected >= 1");
}

bool same(double a, double b, double tol) { return std::abs(a - b) <= tol * std::max(1.0, std::abs(b)); }

void fill_point(const EquilibriumConstraints& c, const Eigen::VectorXd& z, double u_mean, Result& out) {
  out.phi = z[0];
  out.theta = z[1];
  out.psi_dot = z[2];
  out.body_rates = body_rates(z[0], z[1], z[2]).array() + 0.0;  // (B.15); + 0.0 turns -0 into 0
  out.w3bar = out.body_rates[2];                                // w_de3, Eq. (22)'s reference
  out.tilt = std::acos(std::clamp(std::cos(z[0]) * std::cos(z[1]), -1.0, 1.0));
  out.thrusts = c.thrusts(z);
  out.j_de = j_de_of(z, u_mean);
  const Eigen::Vector4d r = c.residual(z);
  out.residual_b16 = r.head<3>();
  out.residual_b17 = r[3];
}

}  // namespace

Result solve_dynamic_equilibrium(const model::Airframe& airframe, const model::RotorFailure& failure,
                                 const Settings& settings) {
  validate(settings);
  const EquilibriumConstraints c(airframe, failure, settings.drag);
  const int n = failure.working_count();
  const double u_min = airframe.u_min(), u_max = airframe.u_max();
  const double weight = airframe.mass() * airframe.gravity();
  Result out;
  out.u_mean = 0.5 * (u_min + u_max);  // (B.18)
  std::ostringstream msg;

  // (B.17) needs sum(u) = m g / (cos phi cos theta) >= m g: impossible when n u_max < m g.
  if (n * u_max < weight) {
    out.status = Status::no_equilibrium_within_bounds;
    msg << "no equilibrium: " << n << " working rotors give at most " << n * u_max << " N < m g = " << weight
        << " N, so (B.17) cannot hold at any attitude";
    out.message = msg.str();
    return out;
  }
  // cos phi >= cos phi cos theta = m g / sum(u) >= m g / (n u_max), likewise for theta.
  const double max_angle = std::min(std::acos(weight / (n * u_max)) + 1e-9, 0.5 * kPi - 1e-6);
  Bounds b;
  b.lower.resize(3 + n);
  b.upper.resize(3 + n);
  b.lower.head<3>() << -max_angle, -max_angle, -settings.max_psi_dot;
  b.upper.head<3>() << max_angle, max_angle, settings.max_psi_dot;
  b.lower.tail(n).setConstant(u_min);
  b.upper.tail(n).setConstant(u_max);

  // Level static hover: phi = theta = psi_dot = 0, T u = 0, sum(u) = m g. The problem is linear,
  // so one start decides it.
  {
    Problem p{&c, true, out.u_mean, n};
    Eigen::VectorXd z0 = Eigen::VectorXd::Zero(3 + n);
    z0.tail(n).setConstant(std::clamp(weight / n, u_min, u_max));
    const LocalResult r = solve_from(p, b, settings, z0);
    out.static_hover_feasible = r.max_residual <= settings.residual_tolerance;
    if (out.static_hover_feasible) {
      out.static_hover_thrusts = c.thrusts(r.z);
      out.static_hover_j_de = r.j_de;
      if (!settings.search_spinning_when_static) {
        out.status = Status::static_hover_exists;
        fill_point(c, r.z, out.u_mean, out);
        msg << "a level static hover exists (psi_dot = 0, zero body rates, T u = 0 inside the bounds); "
               "no spinning equilibrium is needed";
        out.message = msg.str();
        return out;
      }
    }
  }

  // Spinning search from deterministic seeded starts.
  Problem p{&c, false, out.u_mean, n};
  std::mt19937 rng(settings.seed);
  std::uniform_real_distribution<double> angle(-max_angle, max_angle);
  std::uniform_real_distribution<double> log_rate(
      std::log(settings.start_psi_dot_min),
      std::log(std::min(settings.start_psi_dot_max, settings.max_psi_dot)));
  std::uniform_real_distribution<double> thrust(u_min, u_max);
  std::bernoulli_distribution sign(0.5);
  std::vector<LocalResult> minima;
  std::vector<int> hits;
  for (int k = 0; k < settings.starts; ++k) {
    Eigen::VectorXd z0(3 + n);
    if (k < 2) {  // two plain starts: level, mid-range thrusts, spinning either way at 10 rad/s
      z0.head<3>() << 0.0, 0.0, k == 0 ? -10.0 : 10.0;
      z0.tail(n).setConstant(out.u_mean);
    } else {
      z0[0] = angle(rng);
      z0[1] = angle(rng);
      z0[2] = (sign(rng) ? 1.0 : -1.0) * std::exp(log_rate(rng));
      for (int i = 0; i < n; ++i) z0[3 + i] = thrust(rng);
    }
    ++out.starts_run;
    Bounds signed_bounds = b;  // one sign of psi_dot per start, |psi_dot| >= min_psi_dot
    if (z0[2] > 0) {
      signed_bounds.lower[2] = settings.min_psi_dot;
    } else {
      signed_bounds.upper[2] = -settings.min_psi_dot;
    }
    const LocalResult r = solve_from(p, signed_bounds, settings, z0);
    if (!r.converged) continue;
    if (std::abs(r.z[2]) <= settings.min_psi_dot * (1 + 1e-6)) continue;  // on the artificial bound
    ++out.starts_converged;
    bool merged = false;
    for (std::size_t m = 0; m < minima.size() && !merged; ++m) {
      const double tol = settings.distinct_tolerance;
      if (same(r.z[0], minima[m].z[0], tol) && same(r.z[1], minima[m].z[1], tol) &&
          same(r.z[2], minima[m].z[2], tol) && same(r.j_de, minima[m].j_de, tol)) {
        ++hits[m];
        if (r.j_de < minima[m].j_de) minima[m] = r;
        merged = true;
      }
    }
    if (!merged) {
      minima.push_back(r);
      hits.push_back(1);
    }
  }
  std::vector<std::size_t> order(minima.size());
  for (std::size_t m = 0; m < order.size(); ++m) order[m] = m;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t bb) { return minima[a].j_de < minima[bb].j_de; });
  for (std::size_t m : order) {
    const Eigen::VectorXd& z = minima[m].z;
    out.local_minima.push_back({z[0], z[1], z[2], body_rates(z[0], z[1], z[2])[2], minima[m].j_de, hits[m]});
  }

  if (minima.empty()) {
    out.status = Status::no_equilibrium_within_bounds;
    msg << "no equilibrium: none of " << out.starts_run
        << " starts reached a point satisfying (B.16)-(B.17) with " << u_min << " <= u_i <= " << u_max
        << " N and " << settings.min_psi_dot << " <= |psi_dot| <= " << settings.max_psi_dot
        << " rad/s (a multi-start search, not a proof), and no level static hover exists";
    out.message = msg.str();
    return out;
  }
  out.status = Status::found;
  fill_point(c, minima[order.front()].z, out.u_mean, out);
  msg << "spinning equilibrium: w3bar = " << out.w3bar << " rad/s, J_de = " << out.j_de << " N; "
      << out.starts_converged << " of " << out.starts_run << " starts converged to " << minima.size()
      << " distinct local minima";
  if (out.static_hover_feasible)
    msg << "; a level static hover also exists (J_de " << out.static_hover_j_de << " N)";
  out.message = msg.str();
  return out;
}

}  // namespace hexmpc::equilibrium
