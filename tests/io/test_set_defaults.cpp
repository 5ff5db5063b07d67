// The defaults of /cost and of the recovery rule for any set of one to three stopped rotors (issue
// 27): those of the paper case the set is an image of, carried onto the set's rotors by the
// hexagon's symmetry. So the image's input reference (Table 1) asks the working rotors for the
// case's wrench seen from the image: the same total thrust, the same roll-pitch torque magnitude,
// and the case's yaw torque, reversed for a mirror image. (The rule these defaults replaced, mg
// shared equally by the working rotors, asks a single stop for a yaw torque of mg/5 times the drag
// coefficient, which no hover can hold.) A spinning image takes the case's yaw rate, reversed for a
// mirror image; the echo of such a scenario reads back to itself.
#include <gtest/gtest.h>

#include <cmath>

#include "io/controller_factory.hpp"
#include "io/scenario.hpp"
#include "model/airframe.hpp"
#include "model/rotor_symmetry.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

std::vector<std::vector<int>> every_set_of_one_to_three() {
  std::vector<std::vector<int>> out;
  for (unsigned mask = 1; mask < 64; ++mask) {
    std::vector<int> rotors;
    for (int r = 1; r <= 6; ++r)
      if (mask & (1u << (r - 1))) rotors.push_back(r);
    if (rotors.size() <= 3) out.push_back(rotors);
  }
  return out;
}

io::Scenario with_failure(const std::string& failure) {
  return io::load_scenario(source_path("configs/paper/case1.json"),
                           {"/failure=" + failure, "/cost={}", "/airframe/u_max=12"});
}

Vec3 torque_of(const std::array<double, 6>& u) {
  const model::Airframe a;
  Thrusts t;
  for (int i = 0; i < 6; ++i) t[i] = u[static_cast<std::size_t>(i)];
  return a.thrust_to_torque() * t;  // Eq. (3)
}

TEST(SetDefaults, EveryImageAsksForItsCasesWrenchAndIsJudgedByItsCasesRule) {
  int images = 0;
  for (const auto& set : every_set_of_one_to_three()) {
    const io::Scenario s = with_failure(nlohmann::json{{"stopped_rotors", set}}.dump());
    const model::CaseSymmetry m = model::case_symmetry(s.failure.rotors);
    const io::Scenario c = with_failure(nlohmann::json{{"case", m.paper_case}}.dump());
    const std::string name = s.failure.rotors.describe();
    images += c.failure.rotors.stopped_rotors() != set;
    double total = 0.0, total_case = 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      total += s.cost.input_reference[i];
      total_case += c.cost.input_reference[i];
      if (s.failure.rotors.is_stopped(static_cast<int>(i) + 1)) {
        EXPECT_EQ(s.cost.input_weights[i], 0.0) << name;
        EXPECT_EQ(s.cost.input_reference[i], 0.0) << name;
      }
    }
    EXPECT_NEAR(total, total_case, 1e-12) << name;
    const Vec3 tau = torque_of(s.cost.input_reference), tau_case = torque_of(c.cost.input_reference);
    EXPECT_NEAR(tau.head<2>().norm(), tau_case.head<2>().norm(), 1e-12) << name;
    EXPECT_NEAR(tau.z(), (m.yaw_reversed ? -1.0 : 1.0) * tau_case.z(), 1e-12) << name;
    EXPECT_EQ(s.cost.state_weights, c.cost.state_weights) << name;
    EXPECT_EQ(s.recovery.max_tilt_deg, c.recovery.max_tilt_deg) << name;
    EXPECT_EQ(s.recovery.max_vertical_error, c.recovery.max_vertical_error) << name;
    // Eq. (22): an image spins when its case does, in the direction the element gives.
    const io::YawRateReference &y = s.cost.yaw_rate, &yc = c.cost.yaw_rate;
    ASSERT_EQ(y.enabled, yc.enabled) << name;
    if (!y.enabled) continue;
    if (m.paper_case == 4) {
      EXPECT_FALSE(y.from_equilibrium) << name;
      EXPECT_EQ(y.w3bar, (m.yaw_reversed ? -1.0 : 1.0) * yc.w3bar) << name;
    } else {
      EXPECT_TRUE(y.from_equilibrium) << name;
      const bool own = c.failure.rotors.stopped_rotors() == set;
      EXPECT_EQ(y.equilibrium_of_case, own ? 0 : m.paper_case) << name;
      EXPECT_EQ(y.reversed, !own && m.yaw_reversed) << name;
    }
  }
  EXPECT_EQ(images, 41 - 7);
}

TEST(SetDefaults, ASingleStopsInputReferenceHoldsNoYawTorque) {
  // Rotor 2 alone: case 1's design turned by 240 degrees (rotor 5 opposite rotor 2 idles too).
  const io::Scenario s = with_failure(R"({"stopped_rotors":[2]})");
  EXPECT_EQ(s.cost.input_reference[1], 0.0);
  EXPECT_EQ(s.cost.input_reference[4], 0.0);
  EXPECT_NEAR(torque_of(s.cost.input_reference).norm(), 0.0, 1e-12);
}

TEST(SetDefaults, AMirrorImageOfCaseSevenSpinsTheOtherWayAndReadsBack) {
  const io::Scenario c = with_failure(R"({"case":7})");
  const io::ResolvedYawRate yc = io::resolve_yaw_rate(c, io::failure_equilibrium(c));
  ASSERT_LT(yc.w3bar, -1.0);  // case 7 spins clockwise seen from above (Appendix B)
  int mirrors = 0;
  for (const auto& set : every_set_of_one_to_three()) {
    const model::RotorFailure f = model::RotorFailure::stopped(set);
    const model::CaseSymmetry m = model::case_symmetry(f);
    if (m.paper_case != 7 || set == model::paper_case_stopped_rotors(7)) continue;
    const io::Scenario s = with_failure(nlohmann::json{{"stopped_rotors", set}}.dump());
    const io::ResolvedYawRate y = io::resolve_yaw_rate(s, io::failure_equilibrium(s));
    EXPECT_EQ(y.w3bar, (m.yaw_reversed ? -1.0 : 1.0) * yc.w3bar) << f.describe();
    EXPECT_EQ(y.equilibrium.at("of_case").get<int>(), 7);
    mirrors += m.yaw_reversed;
    const io::Scenario back = io::parse_scenario(
        s.resolved, s.source, std::filesystem::path(s.source).parent_path(), io::ReadForm::resolved);
    EXPECT_EQ(back.resolved.dump(2), s.resolved.dump(2)) << f.describe();
    EXPECT_EQ(back.cost.yaw_rate.equilibrium_of_case, 7);
    EXPECT_EQ(back.cost.yaw_rate.reversed, m.yaw_reversed);
  }
  EXPECT_GT(mirrors, 0);
}

TEST(SetDefaults, AW3barGivenIsOfTheSetItself) {
  const io::Scenario s =
      io::load_scenario(source_path("configs/paper/case1.json"),
                        {R"(/failure={"stopped_rotors":[1,2,3]})",
                         R"(/cost={"yaw_rate_reference":{"w3bar":"equilibrium"}})", "/airframe/u_max=12"});
  EXPECT_TRUE(s.cost.yaw_rate.from_equilibrium);
  EXPECT_EQ(s.cost.yaw_rate.equilibrium_of_case, 0);
  EXPECT_FALSE(s.cost.yaw_rate.reversed);
}

}  // namespace
}  // namespace hexmpc::test
