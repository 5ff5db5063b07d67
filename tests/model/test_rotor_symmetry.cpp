// The hexagon's symmetries map every set of one to three stopped rotors onto one of the seven
// paper cases (issue 27), and the rotor map means what it says: thrusts placed on the image's
// rotors give the case's total thrust, its roll-pitch torque rotated (and reflected) by the
// element, and its yaw torque reversed exactly when the element maps odd rotors onto even ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "model/airframe.hpp"
#include "model/errors.hpp"
#include "model/rotor_symmetry.hpp"

namespace hexmpc::model {
namespace {

std::vector<RotorFailure> every_set_of_one_to_three() {
  std::vector<RotorFailure> out;
  for (unsigned mask = 1; mask < 64; ++mask) {
    std::vector<int> rotors;
    for (int r = 1; r <= 6; ++r)
      if (mask & (1u << (r - 1))) rotors.push_back(r);
    if (rotors.size() <= 3) out.push_back(RotorFailure::stopped(rotors));
  }
  return out;
}

TEST(RotorSymmetry, EverySetIsTheImageOfOnePaperCase) {
  const auto sets = every_set_of_one_to_three();
  ASSERT_EQ(sets.size(), 41u);  // 6 + 15 + 20
  std::array<int, 8> per_case{};
  for (const auto& s : sets) {
    const CaseSymmetry m = case_symmetry(s);
    ASSERT_GE(m.paper_case, 1);
    ++per_case[static_cast<std::size_t>(m.paper_case)];
    std::vector<int> image;
    for (int r : paper_case_stopped_rotors(m.paper_case))
      image.push_back(m.rotor_of_case[static_cast<std::size_t>(r - 1)]);
    std::sort(image.begin(), image.end());
    EXPECT_EQ(image, s.stopped_rotors()) << s.describe();
    std::set<int> onto(m.rotor_of_case.begin(), m.rotor_of_case.end());
    EXPECT_EQ(onto.size(), 6u) << s.describe();  // a permutation
  }
  // The classes: 6 single rotors, 6 adjacent pairs, 6 meta, 3 para, 2 alternate triples, 6 of three
  // adjacent, 12 of case 6's shape.
  EXPECT_EQ(per_case, (std::array<int, 8>{0, 6, 3, 6, 6, 2, 12, 6}));
  for (int c = 1; c <= 7; ++c) {  // a case is its own image under the identity
    const CaseSymmetry m = case_symmetry(RotorFailure::paper_case(c));
    EXPECT_EQ(m.paper_case, c);
    EXPECT_EQ(m.rotation, 0);
    EXPECT_FALSE(m.reflected);
    EXPECT_FALSE(m.yaw_reversed);
  }
  // The adjacent pair {1, 2} is case 4's {1, 6} turned by 60 degrees: every spin flipped, so it
  // flies as case 4's mirror image.
  const CaseSymmetry adjacent = case_symmetry(RotorFailure::stopped({1, 2}));
  EXPECT_EQ(adjacent.paper_case, 4);
  EXPECT_TRUE(adjacent.yaw_reversed);
  EXPECT_THROW(case_symmetry(RotorFailure{}), ParameterError);
  EXPECT_THROW(case_symmetry(RotorFailure::stopped({1, 2, 3, 4})), ParameterError);
}

TEST(RotorSymmetry, TheMapCarriesThrustAndTorqueAsTheElementSays) {
  const Airframe a;
  const ThrustToTorque& T = a.thrust_to_torque();  // (3)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> thrust(0.1, 6.0);
  int reversed = 0;
  for (const auto& s : every_set_of_one_to_three()) {
    const CaseSymmetry m = case_symmetry(s);
    Thrusts u, image = Thrusts::Zero();
    for (int i = 0; i < 6; ++i) u[i] = thrust(rng);
    for (int i = 1; i <= 6; ++i) image[m.rotor_of_case[static_cast<std::size_t>(i - 1)] - 1] = u[i - 1];
    const Vec3 tau = T * u, tau_image = T * image;
    // The element on the plane: the reflection across x first, then the rotation by k x 60 deg.
    const double angle = m.rotation * kPi / 3.0;
    Eigen::Matrix2d R;
    R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    Eigen::Matrix2d F = Eigen::Matrix2d::Identity();
    if (m.reflected) F(1, 1) = -1.0;
    // Roll and pitch torques are r x f of forces along z: (r_y f, -r_x f), which turn with the
    // arm r as (J r) for the rotation and pick up det = -1 under the reflection.
    const Eigen::Vector2d r_of_tau(-tau[1], tau[0]);  // sum_i f_i r_i (the moment arm's sum)
    const Eigen::Vector2d r_image(-tau_image[1], tau_image[0]);
    EXPECT_LT((r_image - R * F * r_of_tau).norm(), 1e-12) << s.describe();
    EXPECT_NEAR(image.sum(), u.sum(), 1e-12);
    EXPECT_NEAR(tau_image[2], (m.yaw_reversed ? -1.0 : 1.0) * tau[2], 1e-12) << s.describe();
    reversed += m.yaw_reversed ? 1 : 0;
  }
  EXPECT_GT(reversed, 0);
  EXPECT_LT(reversed, 41);
}

}  // namespace
}  // namespace hexmpc::model
