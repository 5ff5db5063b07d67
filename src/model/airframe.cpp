#include "model/airframe.hpp"

#include <cmath>
#include <sstream>

#include "model/errors.hpp"
#include "model/rotors.hpp"

namespace hexmpc::model {

Mat3 AirframeParameters::paper_inertia() {
  const double Ixx = 0.0366, Iyy = 0.0327, Izz = 0.0187, Ixy = 0.0, Iyz = 0.0046, Izx = 0.0065;
  Mat3 I;
  I << Ixx, Ixy, Izx,  //
      Ixy, Iyy, Iyz,   //
      Izx, Iyz, Izz;
  return I;
}

namespace {

void require_positive_finite(double v, const char* field, const char* meaning) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream os;
    os << "expected " << meaning << " > 0, got " << v;
    throw ParameterError(field, os.str());
  }
}

}  // namespace

Airframe::Airframe(const AirframeParameters& p) : p_(p) {
  require_positive_finite(p.mass, "/mass", "a mass");
  require_positive_finite(p.gravity, "/gravity", "a gravitational acceleration");
  require_positive_finite(p.arm_length, "/arm_length", "an arm length");
  require_positive_finite(p.rotor_coefficient, "/rotor_coefficient", "a rotor coefficient");
  if (!std::isfinite(p.drag_coefficient) || p.drag_coefficient < 0.0) {
    throw ParameterError("/drag_coefficient", "expected a drag coefficient >= 0");
  }
  if (!std::isfinite(p.u_min) || p.u_min < 0.0) throw ParameterError("/u_min", "expected u_min >= 0");
  if (!std::isfinite(p.u_max) || p.u_max <= p.u_min) {
    std::ostringstream os;
    os << "expected u_max > u_min (u_min = " << p.u_min << ", u_max = " << p.u_max << ")";
    throw ParameterError("/u_max", os.str());
  }
  if (!p.inertia.allFinite()) throw ParameterError("/inertia", "expected finite numbers");
  if ((p.inertia - p.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * p.inertia.cwiseAbs().maxCoeff()) {
    throw ParameterError("/inertia", "expected a symmetric matrix");
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  if (eig.eigenvalues().minCoeff() <= 0.0) {
    std::ostringstream os;
    os << "expected a positive definite matrix, smallest eigenvalue " << eig.eigenvalues().minCoeff();
    throw ParameterError("/inertia", os.str());
  }
  inertia_inverse_ = p.inertia.inverse();

  // Eq. (3): the thrust f_i e3 acting at r_i = l [cos a_i, sin a_i, 0] gives r_i x f_i e3 =
  // f_i [r_iy, -r_ix, 0]; the reaction torque is +-k f_i about body z. Exact cosines and sines of
  // the azimuths (multiples of 30 degrees), so opposite rotors cancel exactly in a hover.
  for (int r = 1; r <= kRotorCount; ++r) {
    const Eigen::Vector2d d = rotor_direction(r);
    T_(0, r - 1) = p.arm_length * d.y();
    T_(1, r - 1) = -p.arm_length * d.x();
    T_(2, r - 1) = p.rotor_coefficient * rotor_spin(r);
  }
  D_ = Mat3::Zero();
  D_(2, 2) = p.drag_coefficient;
}

}  // namespace hexmpc::model
