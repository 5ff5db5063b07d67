#include "ocp/thrust_bounds.hpp"

#include <cmath>

#include "model/errors.hpp"

namespace hexmpc::ocp {

ThrustBounds::ThrustBounds(double u_min, double u_max) : u_min_(u_min), u_max_(u_max) {
  if (!std::isfinite(u_min)) throw ParameterError("/u_min", "u_min must be finite");
  if (!std::isfinite(u_max) || !(u_max > u_min)) {
    throw ParameterError("/u_max", "u_max must be finite and greater than u_min");
  }
  center_ = 0.5 * (u_min + u_max);
  radius_ = 0.5 * (u_max - u_min);
}

}  // namespace hexmpc::ocp
