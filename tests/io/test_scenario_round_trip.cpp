// read -> write -> read is the identity: every shipped config, read, written as its resolved
// form (validate --print, the summary's "scenario") and read back (ReadForm::resolved), gives the
// same resolved scenario, byte for byte; and the derived values it writes must agree.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/errors.hpp"
#include "io/scenario.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

io::Scenario read_back(const io::Scenario& s) {
  return io::parse_scenario(s.resolved, s.source, std::filesystem::path(s.source).parent_path(),
                            io::ReadForm::resolved);
}

TEST(ScenarioRoundTrip, EveryShippedConfigReadsBackToItself) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 17u);
  for (const auto& f : files) {
    const io::Scenario a = io::load_scenario(f);
    const io::Scenario b = read_back(a);
    EXPECT_EQ(b.resolved.dump(2), a.resolved.dump(2)) << f;
    EXPECT_EQ(b.initial_state.x, a.initial_state.x) << f;
    EXPECT_EQ(b.failure.rotors.stopped_rotors(), a.failure.rotors.stopped_rotors()) << f;
    // And once more: the resolved form is a fixed point.
    EXPECT_EQ(read_back(b).resolved.dump(2), a.resolved.dump(2)) << f;
  }
}

TEST(ScenarioRoundTrip, OverridesAndSwitchByTimeReadBackToo) {
  const auto fto = source_path("configs/experiment/fto.json");
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"/controller_switch={\"time\":5.5,\"alpha\":2}"},
        std::vector<std::string>{"/controller/model=euler", "/controller/bounds=fischer_burmeister"},
        std::vector<std::string>{"/sensors=null", "/initial_state/quaternion=[2,0,0,0]"},
        std::vector<std::string>{
            "/plant={\"mass_scale\":1.1,\"inertia_scale\":0.8,\"arm_length\":0.22,"
            "\"efficiency\":[1,1,0.7,1,1,1],\"rotor_time_constant\":0.02,\"thrust_rate_limit\":80,"
            "\"quaternion_projection\":true,\"disturbance\":{\"force\":[0.5,0,0],"
            "\"torque_noise_std\":0.01,\"correlation_time\":0.1,\"seed\":3}}",
            "/sensors/body_rates/saturation=5.24", "/sensors/attitude/bias=[0.01,0,0]"},
        std::vector<std::string>{"/failure=null",
                                 "/failures=[{\"time\":5,\"rotors\":[6]},{\"time\":5,\"rotors\":[2],"
                                 "\"kind\":\"efficiency\",\"efficiency\":0.5},{\"time\":6,\"rotors\":[4],"
                                 "\"kind\":\"stuck\",\"thrust\":1.5}]"}}) {
    const io::Scenario a = io::load_scenario(fto, sets);
    EXPECT_EQ(read_back(a).resolved.dump(2), a.resolved.dump(2)) << sets[0];
  }
}

// The derived values are checked, and a plain file still may not give them.
TEST(ScenarioRoundTrip, DerivedValuesMustAgree) {
  const io::Scenario a = io::load_scenario(source_path("configs/recommended/case1.json"));
  nlohmann::json doc = a.resolved;
  doc["failure"]["working_rotors"] = {1, 2, 3, 4, 5, 6};
  try {
    io::parse_scenario(doc, "r.json", ".", io::ReadForm::resolved);
    FAIL() << "accepted working rotors that disagree";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/failure/working_rotors");
  }
  doc = a.resolved;
  doc["failure"]["stopped_rotors"] = {1};
  EXPECT_THROW(io::parse_scenario(doc, "r.json", ".", io::ReadForm::resolved), io::InputError);
  EXPECT_THROW(io::parse_scenario(a.resolved, "r.json", "."), io::InputError);  // ReadForm::file
  const io::Scenario f = io::load_scenario(source_path("configs/experiment/fto.json"));
  doc = f.resolved;
  doc["controller_switch"]["time"] = 9.0;
  try {
    io::parse_scenario(doc, "r.json", ".", io::ReadForm::resolved);
    FAIL() << "accepted a switch time that disagrees with the delay";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/controller_switch/time");
  }
}

}  // namespace
}  // namespace hexmpc::test
