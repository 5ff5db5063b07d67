#include <gtest/gtest.h>

#include <random>

#include "model/attitude.hpp"
#include "model/state_conversion.hpp"

namespace hexmpc::model {
namespace {

Vec4 random_unit_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec4 q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(Attitude, HamiltonProductRules) {
  const Vec4 i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1), one(1, 0, 0, 0);
  EXPECT_EQ(quaternion_product(i, j), k);  // ij = k (A.2)
  EXPECT_EQ(quaternion_product(j, k), i);
  EXPECT_EQ(quaternion_product(k, i), j);
  EXPECT_EQ(quaternion_product(i, i), -one);
}

TEST(Attitude, RotationMatrixIsOrthonormalAndMatchesConjugation) {
  std::mt19937 rng(1);
  for (int n = 0; n < 100; ++n) {
    const Vec4 q = random_unit_quaternion(rng);
    const Mat3 Q = rotation_matrix(q);
    EXPECT_LT((Q.transpose() * Q - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
    const Vec3 v(0.3, -1.2, 2.0);
    const Vec4 rotated = quaternion_product(quaternion_product(q, Vec4(0, v[0], v[1], v[2])), quaternion_conjugate(q));
    EXPECT_LT((rotated.tail<3>() - Q * v).norm(), 1e-13);
    EXPECT_LT((body_z_axis(q) - Q.col(2)).norm(), 1e-15);
  }
}

TEST(Attitude, OmegaMatrixEqualsHalfProductWithRate) {
  std::mt19937 rng(2);
  const Vec3 w(0.4, -2.0, 11.2);
  for (int n = 0; n < 20; ++n) {
    const Vec4 q = random_unit_quaternion(rng);
    const Vec4 a = omega_matrix(w) * q;
    const Vec4 b = quaternion_product(q, Vec4(0, w[0], w[1], w[2]));
    EXPECT_LT((a - b).norm(), 1e-14);
    EXPECT_LT((quaternion_rate_matrix(q) * w - b).norm(), 1e-14);
  }
}

TEST(Attitude, EulerRoundTripsAndMatchesRotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> roll(-3.1, 3.1), pitch(-1.5, 1.5);
  for (int n = 0; n < 200; ++n) {
    const Vec3 eta(roll(rng), pitch(rng), roll(rng));
    const Vec4 q = euler_to_quaternion(eta);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((quaternion_to_euler(q) - eta).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((rotation_matrix(q) - euler_rotation_matrix(eta)).cwiseAbs().maxCoeff(), 1e-14);
  }
  for (int n = 0; n < 200; ++n) {
    Vec4 q = random_unit_quaternion(rng);
    const Vec4 back = euler_to_quaternion(quaternion_to_euler(q));
    // q and -q are the same attitude.
    EXPECT_LT(std::min((back - q).norm(), (back + q).norm()), 1e-9);
  }
}

TEST(Attitude, PaperInitialAttitudeIsNearGimbalLock) {
  const Vec4 q = Vec4(0.697, 0.0, 0.717, 0.0).normalized();
  const Vec3 eta = quaternion_to_euler(q);
  // A 91.5 degree rotation about body y: ZYX pitch 88.5 degrees with roll = yaw = pi, "approximately
  // pi/2" as Sec. 4.2 says, where W(eta) of (B.14) is nearly singular.
  EXPECT_NEAR(eta[1], 3.14159265358979 / 2, 0.03);
  EXPECT_NEAR(std::abs(eta[0]), 3.14159265358979, 1e-9);
}

TEST(Attitude, QuaternionErrorOfReferenceIsIdentity) {
  std::mt19937 rng(4);
  const Vec4 q = random_unit_quaternion(rng);
  EXPECT_LT((quaternion_error(q, q) - Vec4(1, 0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((quaternion_error(Vec4(1, 0, 0, 0), q) - q).norm(), 1e-15);
}

TEST(Attitude, EulerRateMatrixMapsAngleRatesToBodyRates) {
  // Differentiate R(eta(t)) numerically: R^T R_dot = [w]x.
  const Vec3 eta(0.3, -0.7, 1.1), eta_dot(0.5, -1.3, 2.0);
  const double h = 1e-6;
  const Mat3 R_dot = (euler_rotation_matrix(eta + h * eta_dot) - euler_rotation_matrix(eta - h * eta_dot)) / (2 * h);
  const Mat3 W = euler_rotation_matrix(eta).transpose() * R_dot;
  const Vec3 w(W(2, 1), W(0, 2), W(1, 0));
  EXPECT_LT((w - euler_rate_matrix(eta) * eta_dot).norm(), 1e-8);
}

}  // namespace
}  // namespace hexmpc::model
