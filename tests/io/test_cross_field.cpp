// Checks across sections of a scenario (issue 14): what one section needs of another. The bad
// files themselves are in tests/data/bad/ (StoppedRotorsMoreThanThree, DummyWeightZero...).
#include <gtest/gtest.h>

#include <filesystem>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

TEST(CrossField, EveryShippedScenarioLoadsWithoutWarnings) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 17u);
  for (const auto& f : files) {
    const io::Scenario s = io::load_scenario(f);
    EXPECT_TRUE(io::feasibility_warnings(s).empty()) << f;
  }
}

// The issue's example: case 1's arrays (here the old recommended config, which has dummy bounds)
// give rotor 6 (stopped in case 1) r' = 0; with rotors 1 and 2 stopped instead, rotor 6 works.
// Only the dummy-input bounds need r' > 0.
TEST(CrossField, DummyWeightOfAWorkingRotorMustBePositiveOnlyForDummyBounds) {
  const auto file = source_path("configs/variants/old-recommended/case1.json");
  const std::string stop12 = "/failure={\"stopped_rotors\":[1,2]}";
  try {
    io::load_scenario(file, {stop12});
    FAIL() << "accepted r'_6 = 0 for working rotor 6";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/cost/dummy_weights/5");
  }
  EXPECT_NO_THROW(io::load_scenario(file, {stop12, "/controller/bounds=fischer_burmeister"}));
  EXPECT_NO_THROW(io::load_scenario(file, {stop12, "/cost/dummy_weights/5=0.01"}));
  // A stopped rotor's weights are not used: case 1 itself (rotor 6 stopped) is fine with r'_6 = 0.
  EXPECT_NO_THROW(io::load_scenario(file));
  // Without /cost the defaults for the stopped set give every working rotor r' = 0.01.
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"stopped_rotors": [1, 2]}, "controller": {"type": "cgmres", "N": 5}})");
  const io::Scenario s = io::load_scenario(dir / "s.json");
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.cost.dummy_weights[static_cast<std::size_t>(i)], i < 2 ? 0.0 : 0.01);
}

TEST(CrossField, MoreThanThreeStoppedRotorsIsABadInputButThreeIsNot) {
  const auto dir = scratch_dir();
  for (const char* set : {"[1,2,3,4]", "[2,3,4,5,6]"}) {
    write_file(dir / "s.json", std::string("{\"failure\": {\"stopped_rotors\": ") + set + "}}");
    EXPECT_THROW(io::load_scenario(dir / "s.json"), io::InputError) << set;
  }
  write_file(dir / "s.json", R"({"failure": {"stopped_rotors": [1, 3, 5]}})");
  EXPECT_NO_THROW(io::load_scenario(dir / "s.json"));
}

// Three rotors of at most 5.2 N cannot carry m g = 15.77 N: the run is allowed (how the vehicle
// falls) but warned about, on stderr and in the summary; validate warns and exits 0.
TEST(CrossField, AStoppedSetWithoutHoverIsWarnedAboutNotRefused) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"airframe": {"u_max": 5.2}, "failure": {"stopped_rotors": [1, 3, 5]},
                                 "controller": {"type": "open_loop"}, "simulation": {"duration": 0.05}})");
  const CliResult v = run_cli({"validate", (dir / "s.json").string()});
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("warning: " + (dir / "s.json").string() + ": /failure/stopped_rotors: no hover within the thrust bounds"),
            std::string::npos)
      << v.err;
  const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", (dir / "out").string(), "--no-trace"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning:"), std::string::npos) << r.err;
  const auto summary = io::parse_json_strict(read_file(dir / "out" / "summary.json"), "summary.json");
  ASSERT_TRUE(summary.contains("warnings"));
  ASSERT_EQ(summary["warnings"].size(), 1u);
  EXPECT_NE(summary["warnings"][0].get<std::string>().find("3 working rotors give at most 15.6 N < m g"), std::string::npos);
  // With enough thrust the same set warns of nothing and the summary has no "warnings".
  write_file(dir / "t.json", R"({"failure": {"stopped_rotors": [1, 3, 5]},
                                 "controller": {"type": "open_loop"}, "simulation": {"duration": 0.05}})");
  const CliResult ok = run_cli({"run", (dir / "t.json").string(), "--out", (dir / "out2").string(), "--no-trace"});
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
  EXPECT_FALSE(io::parse_json_strict(read_file(dir / "out2" / "summary.json"), "summary.json").contains("warnings"));
}

}  // namespace
}  // namespace hexmpc::test
