// The in-flight failure fields of a scenario (Sec. 5): failure time, nominal controller,
// controller switch, sensors and failure-response criteria. Each bad value gives exit code 2 and
// a message naming the file, the JSON path and what was expected; good ones resolve as documented.
#include <gtest/gtest.h>

#include <functional>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

json base() {
  return io::parse_json_strict(read_file(source_path("configs/experiment/fto.json")), "fto.json");
}

struct Bad {
  const char* what;
  std::function<void(json&)> edit;
  const char* path;
  const char* expected;
};

TEST(ExperimentValidation, BadInFlightFieldsNameThePathAndExitTwo) {
  const std::vector<Bad> cases = {
      {"failure after the end", [](json& d) { d["failure"]["time"] = 16.0; }, "/failure/time", "before the end of the run"},
      {"negative failure time", [](json& d) { d["failure"]["time"] = -1; }, "/failure/time", ">= 0"},
      {"switch without nominal", [](json& d) { d.erase("nominal_controller"); }, "/controller_switch/delay",
       "needs a /nominal_controller"},
      {"delay and time", [](json& d) { d["controller_switch"]["time"] = 5.5; }, "/controller_switch/time",
       "exactly one of"},
      {"neither delay nor time", [](json& d) { d["controller_switch"].erase("delay"); }, "/controller_switch/delay",
       "exactly one of"},
      {"switch before failure", [](json& d) { d["controller_switch"] = {{"time", 4.0}}; }, "/controller_switch/time",
       "at or after the failure"},
      {"switch after the end", [](json& d) { d["controller_switch"]["delay"] = 11.0; }, "/controller_switch/delay",
       "after the end of the run"},
      {"negative delay", [](json& d) { d["controller_switch"]["delay"] = -0.1; }, "/controller_switch/delay", ">= 0"},
      {"zero switch alpha", [](json& d) { d["controller_switch"]["alpha"] = 0; }, "/controller_switch/alpha", "> 0"},
      {"unknown switch key", [](json& d) { d["controller_switch"]["dela"] = 0.3; }, "/controller_switch/dela",
       "unknown key"},
      {"nominal with open loop", [](json& d) { d["controller"] = {{"type", "open_loop"}, {"thrusts", {1, 1, 1, 1, 1, 1}}}; },
       "/nominal_controller/cost", "cgmres"},
      {"nominal equilibrium yaw", [](json& d) { d["nominal_controller"]["cost"]["yaw_rate_reference"] = {{"w3bar", "equilibrium"}}; },
       "/nominal_controller/cost/yaw_rate_reference/w3bar", "give a number"},
      {"nominal bad weight", [](json& d) { d["nominal_controller"]["cost"]["input_weights"][2] = -1; },
       "/nominal_controller/cost/input_weights", ">= 0"},
      {"unknown nominal key", [](json& d) { d["nominal_controller"]["solver"] = 1; }, "/nominal_controller/solver",
       "unknown key"},
      {"negative sensor rate", [](json& d) { d["sensors"]["position"]["rate"] = -20; }, "/sensors/position/rate", ">= 0"},
      {"rate as a string", [](json& d) { d["sensors"]["attitude"]["rate"] = "700 Hz"; }, "/sensors/attitude/rate",
       "number"},
      {"negative noise", [](json& d) { d["sensors"]["body_rates"]["noise_std"] = -0.1; }, "/sensors/body_rates/noise_std",
       ">= 0"},
      {"noise on a differenced velocity", [](json& d) { d["sensors"]["velocity"]["noise_std"] = 0.1; },
       "/sensors/velocity/noise_std", "position noise"},
      {"unknown velocity source", [](json& d) { d["sensors"]["velocity"]["source"] = "gps"; }, "/sensors/velocity/source",
       "position_difference"},
      {"negative delay of sensors", [](json& d) { d["sensors"]["delay"] = -0.01; }, "/sensors/delay", ">= 0"},
      {"negative seed", [](json& d) { d["sensors"]["seed"] = -1; }, "/sensors/seed", "an integer 0.."},
      {"unknown sensor", [](json& d) { d["sensors"]["gps"] = {{"rate", 5}}; }, "/sensors/gps", "unknown key"},
      {"zero loss window", [](json& d) { d["simulation"]["failure_response"]["loss_window"] = 0; },
       "/simulation/failure_response/loss_window", "> 0"},
      {"unknown response key", [](json& d) { d["simulation"]["failure_response"]["hold"] = 1; },
       "/simulation/failure_response/hold", "unknown key"},
  };
  const auto dir = scratch_dir();
  for (const auto& c : cases) {
    json d = base();
    c.edit(d);
    const auto file = dir / "bad.json";
    write_file(file, d.dump(2));
    const auto out = dir / "out";
    const CliResult r = run_cli({"run", file.string(), "--out", out.string()});
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(c.path) + ":"), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.what << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.what;
  }
}

TEST(ExperimentValidation, TheSwitchResolvesFromTheDelayOrTheTimeAndSensorsFromTheirDefaults) {
  json d = base();
  io::Scenario s = io::parse_scenario(d, "fto.json", source_path("configs/experiment"));
  EXPECT_DOUBLE_EQ(s.failure.time, 5.0);
  EXPECT_TRUE(s.controller_switch.enabled);
  EXPECT_DOUBLE_EQ(s.controller_switch.time, 5.3);
  EXPECT_DOUBLE_EQ(s.controller_switch.alpha, 5.0);
  ASSERT_TRUE(s.nominal_cost.has_value());
  EXPECT_NEAR(s.nominal_cost->input_reference[5], 1.608 * 9.81 / 6, 1e-6);  // Table 7, to 6 digits
  EXPECT_FALSE(s.simulation.sensors.ideal);
  EXPECT_DOUBLE_EQ(s.simulation.sensors.position.rate, 20.0);
  EXPECT_EQ(s.simulation.sensors.velocity, sim::VelocitySource::position_difference);
  EXPECT_DOUBLE_EQ(s.resolved["controller_switch"]["time"].get<double>(), 5.3);

  d["controller_switch"] = {{"time", 6.0}};
  d["sensors"] = {{"attitude", {{"noise_std", 0.01}}}};
  s = io::parse_scenario(d, "fto.json", source_path("configs/experiment"));
  EXPECT_NEAR(s.controller_switch.delay, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.controller_switch.alpha, 0.5);  // the controller's alpha by default
  EXPECT_EQ(s.simulation.sensors.velocity, sim::VelocitySource::true_state);
  EXPECT_DOUBLE_EQ(s.simulation.sensors.position.rate, 0.0);  // every sample
  EXPECT_DOUBLE_EQ(s.simulation.sensors.attitude.noise_std, 0.01);

  d["sensors"] = nullptr;
  d.erase("controller_switch");
  s = io::parse_scenario(d, "fto.json", source_path("configs/experiment"));
  EXPECT_TRUE(s.simulation.sensors.ideal);
  EXPECT_FALSE(s.controller_switch.enabled);  // NO: the nominal controller throughout
  EXPECT_TRUE(s.resolved["sensors"].is_null());
}

}  // namespace
}  // namespace hexmpc::test
