#include <gtest/gtest.h>

#include <cmath>

#include "model/airframe.hpp"
#include "model/errors.hpp"
#include "model/rotors.hpp"

namespace hexmpc::model {
namespace {

TEST(Airframe, ThrustToTorqueMatchesEquation3) {
  const Airframe a;
  const double l = 0.216, k = 1.6e-2, r3 = std::sqrt(3.0) / 2.0;
  ThrustToTorque expected;
  expected << -0.5 * l, -l, -0.5 * l, 0.5 * l, l, 0.5 * l,  //
      -r3 * l, 0, r3 * l, r3 * l, 0, -r3 * l,                //
      k, -k, k, -k, k, -k;
  EXPECT_LT((a.thrust_to_torque() - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Airframe, TorqueEqualsArmCrossThrustForEachRotor) {
  const Airframe a;
  constexpr double kPi = 3.14159265358979323846;
  for (int r = 1; r <= 6; ++r) {
    const double az = rotor_azimuth_deg(r) * kPi / 180.0;
    const Vec3 arm(0.216 * std::cos(az), 0.216 * std::sin(az), 0.0);
    const Vec3 torque = arm.cross(Vec3::UnitZ());
    EXPECT_NEAR(a.thrust_to_torque()(0, r - 1), torque[0], 1e-15) << "rotor " << r;
    EXPECT_NEAR(a.thrust_to_torque()(1, r - 1), torque[1], 1e-15) << "rotor " << r;
  }
}

TEST(Airframe, InertiaHasPaperProductsAsEntries) {
  const Airframe a;
  const Mat3& I = a.inertia();
  EXPECT_DOUBLE_EQ(I(0, 0), 0.0366);
  EXPECT_DOUBLE_EQ(I(1, 1), 0.0327);
  EXPECT_DOUBLE_EQ(I(2, 2), 0.0187);
  EXPECT_DOUBLE_EQ(I(1, 2), 0.0046);
  EXPECT_DOUBLE_EQ(I(2, 1), 0.0046);
  EXPECT_DOUBLE_EQ(I(0, 2), 0.0065);
  EXPECT_DOUBLE_EQ(I(2, 0), 0.0065);
  EXPECT_DOUBLE_EQ(I(0, 1), 0.0);
  EXPECT_LT((a.inertia_inverse() * I - Mat3::Identity()).norm(), 1e-12);
}

TEST(Airframe, DragIsYawOnly) {
  const Mat3 D = Airframe().drag();
  EXPECT_DOUBLE_EQ(D(2, 2), 0.01);
  EXPECT_DOUBLE_EQ(D.cwiseAbs().sum(), 0.01);
}

TEST(Airframe, RejectsInvalidParametersNamingTheField) {
  auto field_of = [](AirframeParameters p) {
    try {
      Airframe a(p);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  AirframeParameters p;
  p.mass = 0;
  EXPECT_EQ(field_of(p), "/mass");
  p = {};
  p.arm_length = -1;
  EXPECT_EQ(field_of(p), "/arm_length");
  p = {};
  p.u_min = 6;
  EXPECT_EQ(field_of(p), "/u_max");
  p = {};
  p.inertia(0, 1) = 0.001;
  EXPECT_EQ(field_of(p), "/inertia");
  p = {};
  p.inertia(0, 0) = -0.0366;
  EXPECT_EQ(field_of(p), "/inertia");
  p = {};
  p.mass = std::nan("");
  EXPECT_EQ(field_of(p), "/mass");
}

TEST(RotorFailure, EachPaperCaseStopsExactlyItsRotors) {
  const std::vector<std::vector<int>> expected{{6}, {3, 6}, {2, 6}, {1, 6}, {2, 4, 6}, {1, 3, 6}, {1, 5, 6}};
  for (int c = 1; c <= 7; ++c) {
    const RotorFailure f = RotorFailure::paper_case(c);
    EXPECT_EQ(f.stopped_rotors(), expected[c - 1]) << "case " << c;
    EXPECT_EQ(f.working_count(), 6 - static_cast<int>(expected[c - 1].size()));
    EXPECT_EQ(f.matching_paper_case(), c);
    for (int r = 1; r <= 6; ++r) {
      const bool listed = std::find(expected[c - 1].begin(), expected[c - 1].end(), r) != expected[c - 1].end();
      EXPECT_EQ(f.is_stopped(r), listed) << "case " << c << " rotor " << r;
    }
  }
  EXPECT_EQ(RotorFailure::paper_case(0).working_count(), 6);
  EXPECT_EQ(RotorFailure::stopped({6, 1}).matching_paper_case(), 4);
  EXPECT_EQ(RotorFailure::stopped({2}).matching_paper_case(), 0);
  EXPECT_EQ(RotorFailure::stopped({1, 6}).describe(), "1,6");
}

TEST(RotorFailure, RejectsBadRotorSets) {
  EXPECT_THROW(RotorFailure::paper_case(8), ParameterError);
  EXPECT_THROW(RotorFailure::stopped({0}), ParameterError);
  EXPECT_THROW(RotorFailure::stopped({7}), ParameterError);
  EXPECT_THROW(RotorFailure::stopped({2, 2}), ParameterError);
  EXPECT_THROW(RotorFailure::stopped({1, 2, 3, 4, 5, 6}), ParameterError);
}

TEST(RotorFailure, SpinDirectionsFollowEquation3) {
  for (int r = 1; r <= 6; ++r) EXPECT_EQ(rotor_spin(r), r % 2 == 1 ? 1 : -1);
}

}  // namespace
}  // namespace hexmpc::model
