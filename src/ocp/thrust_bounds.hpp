#pragma once
// Thrust bounds (18) as equality constraints with dummy inputs (19).
#include <cmath>

#include "model/airframe.hpp"

namespace hexmpc::ocp {

/// How the thrust bounds (18) enter the optimality conditions.
///  - dummy: the paper's (19), C = (u - c)^2 + u'^2 - rho^2 = 0 with the linear penalty -r' u'.
///    Stage [u, u', mu]. Every solution has a mirror (u', mu) -> (-u', -mu) on which H_uu < 0.
///  - fischer_burmeister: multipliers nu_lo, nu_hi >= 0 of u_min - u <= 0 and u - u_max <= 0, with
///    the complementarity written as the smoothed Fischer-Burmeister equations
///      phi(nu_lo, u - u_min) = 0,  phi(nu_hi, u_max - u) = 0,
///      phi(a, b) = a + b - sqrt(a^2 + b^2 + 2 eps^2),
///    whose zero set is exactly {a > 0, b > 0, a b = eps^2}: no mirror branch, smooth everywhere
///    (the interior-point central path with barrier weight eps^2). Stage [u, nu_lo, nu_hi].
enum class BoundFormulation { dummy, fischer_burmeister };

struct BoundSettings {
  BoundFormulation formulation = BoundFormulation::dummy;
  double fb_smoothing = 0.01;  // eps of phi [sqrt(N * cost unit)]; used by fischer_burmeister only
};

/// The smoothed Fischer-Burmeister function and its partial derivatives.
struct FischerBurmeister {
  double value, d_a, d_b;
  static FischerBurmeister at(double a, double b, double eps) {
    const double r = std::sqrt(a * a + b * b + 2.0 * eps * eps);
    return {a + b - r, 1.0 - a / r, 1.0 - b / r};
  }
};

/// u_min <= u_i <= u_max (18), written as C_i = (u_i - c)^2 + u'_i^2 - rho^2 = 0 (19) with
/// c = (u_min + u_max) / 2 and rho = (u_max - u_min) / 2.
class ThrustBounds {
 public:
  /// Throws ParameterError ("/u_min", "/u_max") unless u_min < u_max, both finite.
  ThrustBounds(double u_min, double u_max);
  explicit ThrustBounds(const model::Airframe& airframe) : ThrustBounds(airframe.u_min(), airframe.u_max()) {}

  double u_min() const { return u_min_; }
  double u_max() const { return u_max_; }
  double center() const { return center_; }  // c of (19)
  double radius() const { return radius_; }  // rho of (19)

  /// C_i of (19).
  double constraint(double u, double u_dummy) const {
    const double d = u - center_;
    return d * d + u_dummy * u_dummy - radius_ * radius_;
  }
  /// dC_i/du_i and dC_i/du'_i of (19).
  double constraint_u(double u) const { return 2.0 * (u - center_); }
  double constraint_dummy(double u_dummy) const { return 2.0 * u_dummy; }

 private:
  double u_min_, u_max_, center_, radius_;
};

}  // namespace hexmpc::ocp
