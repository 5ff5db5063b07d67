// Euler's equation (6) as RotationalDynamics writes it (the gyroscopic term as quadratic forms with
// coefficients formed once) against I^-1 (T u - w x I w - D w) formed directly, and its adjoint
// products against central finite differences, for the paper's inertia and for random full ones.
#include <gtest/gtest.h>

#include <random>

#include "model/rotational_dynamics.hpp"
#include "support/finite_difference.hpp"

namespace hexmpc::model {
namespace {

Airframe random_airframe(std::mt19937& rng, int n) {
  if (n == 0) return Airframe();
  std::uniform_real_distribution<double> e(-0.01, 0.01), d(0.02, 0.05), g(0.0, 0.05);
  Mat3 A;
  for (int k = 0; k < 9; ++k) A(k / 3, k % 3) = e(rng);
  AirframeParameters p;
  p.inertia = A * A.transpose() + Vec3(d(rng), d(rng), d(rng)).asDiagonal().toDenseMatrix();
  p.inertia = 0.5 * (p.inertia + p.inertia.transpose()).eval();
  p.drag_coefficient = g(rng);
  return Airframe(p);
}

TEST(RotationalDynamics, RateDerivativeIsEulersEquation) {
  std::mt19937 rng(81);
  std::uniform_real_distribution<double> w(-40.0, 40.0), u(0.1, 12.0);
  for (int n = 0; n < 50; ++n) {
    const Airframe a = random_airframe(rng, n);
    const RotationalDynamics R(a);
    const Vec3 om(w(rng), w(rng), w(rng));
    Thrusts f;
    for (int i = 0; i < 6; ++i) f[i] = u(rng);
    const Vec3 direct =
        a.inertia_inverse() * (a.thrust_to_torque() * f - om.cross(a.inertia() * om) - a.drag() * om);
    EXPECT_LT((R.rate_derivative(om, f) - direct).norm(), 1e-12 * std::max(1.0, direct.norm()))
        << "sample " << n;
  }
}

TEST(RotationalDynamics, AdjointProductsMatchFiniteDifferences) {
  std::mt19937 rng(82);
  std::uniform_real_distribution<double> w(-40.0, 40.0), u(0.1, 12.0), l(-2.0, 2.0);
  for (int n = 0; n < 50; ++n) {
    const RotationalDynamics R(random_airframe(rng, n));
    const Vec3 om(w(rng), w(rng), w(rng)), lambda(l(rng), l(rng), l(rng));
    Thrusts f;
    for (int i = 0; i < 6; ++i) f[i] = u(rng);
    const Vec3 fd_w =
        test::central_gradient<3>([&](const Vec3& v) { return lambda.dot(R.rate_derivative(v, f)); }, om);
    EXPECT_LT(test::relative_error(R.rate_adjoint(om, lambda), fd_w), 1e-6) << "sample " << n;
    const Thrusts fd_u =
        test::central_gradient<6>([&](const Thrusts& v) { return lambda.dot(R.rate_derivative(om, v)); }, f);
    EXPECT_LT(test::relative_error(R.thrust_adjoint(lambda), fd_u), 1e-6) << "sample " << n;
  }
}

}  // namespace
}  // namespace hexmpc::model
