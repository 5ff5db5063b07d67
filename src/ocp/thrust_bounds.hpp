#pragma once
// Thrust bounds (18): the box, its form (19) with dummy inputs, and the smoothed Fischer-Burmeister
// function. How they enter the optimality conditions: ocp/bound_formulations.hpp.
#include <cmath>

#include "model/airframe.hpp"

namespace hexmpc::ocp {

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
