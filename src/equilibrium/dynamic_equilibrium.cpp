#include "equilibrium/dynamic_equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "equilibrium/local_solve.hpp"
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

using detail::EquilibriumProblem;
using detail::j_de_of;
using detail::LocalResult;
using detail::ThrustBox;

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

// The box of z = [phi, theta, psi_dot, u_w...]: |phi|, |theta| <= max_angle, |psi_dot| <= max_psi_dot
// and u_min <= u_i <= u_max.
ThrustBox variable_box(int n, double max_angle, double max_psi_dot, double u_min, double u_max) {
  ThrustBox b;
  b.lower.resize(3 + n);
  b.upper.resize(3 + n);
  b.lower.head<3>() << -max_angle, -max_angle, -max_psi_dot;
  b.upper.head<3>() << max_angle, max_angle, max_psi_dot;
  b.lower.tail(n).setConstant(u_min);
  b.upper.tail(n).setConstant(u_max);
  return b;
}

// Level static hover: phi = theta = psi_dot = 0, T u = 0, sum(u) = m g. The problem is linear,
// so one start decides it. Fills out's static-hover fields; returns true when the search ends
// here (a hover exists and no spinning search is asked for), with out's status and message set.
bool try_static_hover(const EquilibriumConstraints& c, const ThrustBox& b, const Settings& settings,
                      double weight, int n, Result& out) {
  const EquilibriumProblem p{&c, true, out.u_mean, n};
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(3 + n);
  z0.tail(n).setConstant(std::clamp(weight / n, b.lower[3], b.upper[3]));
  const LocalResult r = solve_from(p, b, settings, z0);
  out.static_hover_feasible = r.max_residual <= settings.residual_tolerance;
  if (!out.static_hover_feasible) return false;
  out.static_hover_thrusts = c.thrusts(r.z);
  out.static_hover_j_de = r.j_de;
  if (settings.search_spinning_when_static) return false;
  out.status = Status::static_hover_exists;
  fill_point(c, r.z, out.u_mean, out);
  std::ostringstream msg;
  msg << "a level static hover exists (psi_dot = 0, zero body rates, T u = 0 inside the bounds); "
         "no spinning equilibrium is needed";
  out.message = msg.str();
  return true;
}

// Deterministic seeded starts of the spinning search.
class StartPoints {
 public:
  StartPoints(const Settings& settings, double max_angle, double u_min, double u_max, double u_mean, int n)
      : rng_(settings.seed),
        angle_(-max_angle, max_angle),
        log_rate_(std::log(settings.start_psi_dot_min),
                  std::log(std::min(settings.start_psi_dot_max, settings.max_psi_dot))),
        thrust_(u_min, u_max),
        u_mean_(u_mean),
        n_(n) {}

  Eigen::VectorXd operator()(int k) {
    Eigen::VectorXd z0(3 + n_);
    if (k < 2) {  // two plain starts: level, mid-range thrusts, spinning either way at 10 rad/s
      z0.head<3>() << 0.0, 0.0, k == 0 ? -10.0 : 10.0;
      z0.tail(n_).setConstant(u_mean_);
    } else {
      z0[0] = angle_(rng_);
      z0[1] = angle_(rng_);
      z0[2] = (sign_(rng_) ? 1.0 : -1.0) * std::exp(log_rate_(rng_));
      for (int i = 0; i < n_; ++i) z0[3 + i] = thrust_(rng_);
    }
    return z0;
  }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> angle_, log_rate_, thrust_;
  std::bernoulli_distribution sign_{0.5};
  double u_mean_;
  int n_;
};

// The distinct local minima the starts reached, and how many starts reached each.
struct Minima {
  std::vector<LocalResult> points;
  std::vector<int> hits;

  void add(const LocalResult& r, double tol) {
    for (std::size_t m = 0; m < points.size(); ++m) {
      if (same(r.z[0], points[m].z[0], tol) && same(r.z[1], points[m].z[1], tol) &&
          same(r.z[2], points[m].z[2], tol) && same(r.j_de, points[m].j_de, tol)) {
        ++hits[m];
        if (r.j_de < points[m].j_de) points[m] = r;
        return;
      }
    }
    points.push_back(r);
    hits.push_back(1);
  }

  std::vector<std::size_t> by_j_de() const {  // indices, best first; ties keep their order
    std::vector<std::size_t> order(points.size());
    for (std::size_t m = 0; m < order.size(); ++m) order[m] = m;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t bb) { return points[a].j_de < points[bb].j_de; });
    return order;
  }
};

// Spinning search from deterministic seeded starts; counts the starts in out.
Minima spinning_search(const EquilibriumConstraints& c, const ThrustBox& b, const Settings& settings,
                       double max_angle, int n, Result& out) {
  const EquilibriumProblem p{&c, false, out.u_mean, n};
  StartPoints start(settings, max_angle, b.lower[3], b.upper[3], out.u_mean, n);
  Minima minima;
  for (int k = 0; k < settings.starts; ++k) {
    const Eigen::VectorXd z0 = start(k);
    ++out.starts_run;
    ThrustBox signed_bounds = b;  // one sign of psi_dot per start, |psi_dot| >= min_psi_dot
    if (z0[2] > 0) {
      signed_bounds.lower[2] = settings.min_psi_dot;
    } else {
      signed_bounds.upper[2] = -settings.min_psi_dot;
    }
    const LocalResult r = solve_from(p, signed_bounds, settings, z0);
    if (!r.converged) continue;
    if (std::abs(r.z[2]) <= settings.min_psi_dot * (1 + 1e-6)) continue;  // on the artificial bound
    ++out.starts_converged;
    minima.add(r, settings.distinct_tolerance);
  }
  return minima;
}

// The spinning search's outcome in out: the minima best first, the status and the message.
void report_spinning(const EquilibriumConstraints& c, const Minima& minima, const Settings& settings,
                     double u_min, double u_max, Result& out) {
  const std::vector<std::size_t> order = minima.by_j_de();
  for (std::size_t m : order) {
    const Eigen::VectorXd& z = minima.points[m].z;
    out.local_minima.push_back(
        {z[0], z[1], z[2], body_rates(z[0], z[1], z[2])[2], minima.points[m].j_de, minima.hits[m]});
  }
  std::ostringstream msg;
  if (minima.points.empty()) {
    out.status = Status::no_equilibrium_within_bounds;
    msg << "no equilibrium: none of " << out.starts_run
        << " starts reached a point satisfying (B.16)-(B.17) with " << u_min << " <= u_i <= " << u_max
        << " N and " << settings.min_psi_dot << " <= |psi_dot| <= " << settings.max_psi_dot
        << " rad/s (a multi-start search, not a proof), and no level static hover exists";
    out.message = msg.str();
    return;
  }
  out.status = Status::found;
  fill_point(c, minima.points[order.front()].z, out.u_mean, out);
  msg << "spinning equilibrium: w3bar = " << out.w3bar << " rad/s, J_de = " << out.j_de << " N; "
      << out.starts_converged << " of " << out.starts_run << " starts converged to " << minima.points.size()
      << " distinct local minima";
  if (out.static_hover_feasible)
    msg << "; a level static hover also exists (J_de " << out.static_hover_j_de << " N)";
  out.message = msg.str();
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

  // (B.17) needs sum(u) = m g / (cos phi cos theta) >= m g: impossible when n u_max < m g.
  if (n * u_max < weight) {
    out.status = Status::no_equilibrium_within_bounds;
    std::ostringstream msg;
    msg << "no equilibrium: " << n << " working rotors give at most " << n * u_max << " N < m g = " << weight
        << " N, so (B.17) cannot hold at any attitude";
    out.message = msg.str();
    return out;
  }
  // cos phi >= cos phi cos theta = m g / sum(u) >= m g / (n u_max), likewise for theta.
  const double max_angle = std::min(std::acos(weight / (n * u_max)) + 1e-9, 0.5 * kPi - 1e-6);
  const ThrustBox b = variable_box(n, max_angle, settings.max_psi_dot, u_min, u_max);
  if (try_static_hover(c, b, settings, weight, n, out)) return out;
  const Minima minima = spinning_search(c, b, settings, max_angle, n, out);
  report_spinning(c, minima, settings, u_min, u_max, out);
  return out;
}

}  // namespace hexmpc::equilibrium
