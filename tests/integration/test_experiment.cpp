// The hardware experiment of Sec. 5 in simulation (configs/experiment/): rotor 6 stops at
// t = 5 s in a six-rotor hover. FTO (switch to the failed-rotor controller 0.3 s later) must hold
// 0.5 m vertically and 1 m horizontally for 10 s after the switch; NO (the nominal controller
// kept) must not. Each with the ideal sensors and with the paper's sensor rates (Sec. 5.1).
#include <gtest/gtest.h>

#include "io/json_reader.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

json run(const std::string& config, const std::vector<std::string>& sets, int expected_code) {
  const auto dir = scratch_dir();
  std::vector<std::string> args{"run", source_path("configs/experiment/" + config).string(), "--out",
                                (dir / "out").string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const CliResult r = run_cli(args);
  EXPECT_EQ(r.code, expected_code) << r.err;
  return io::parse_json_strict(read_file(dir / "out" / "summary.json"), "summary.json");
}

struct Sensing {
  const char* name;
  std::vector<std::string> sets;
};

class Experiment : public ::testing::TestWithParam<Sensing> {};

TEST_P(Experiment, FtoHoldsAfterTheSwitch) {
  const json s = run("fto.json", GetParam().sets, 0);
  EXPECT_EQ(s["status"], "recovered") << s["message"];
  const json& ev = s["events"];
  EXPECT_FALSE(ev["after_failure"]["lost_control"].get<bool>());
  EXPECT_NEAR(ev["controller_switch"]["switched_at"].get<double>(), 5.301, 1e-9);  // first 1.5 ms sample >= 5.3
  const json& hold = ev["hold"];
  EXPECT_TRUE(hold["complete"].get<bool>());
  EXPECT_NEAR(hold["t_to"].get<double>() - hold["t_from"].get<double>(), 10.0, 1e-12);
  EXPECT_LE(hold["max_vertical_error"].get<double>(), 0.5);
  EXPECT_LE(hold["max_horizontal_error"].get<double>(), 1.0);
  EXPECT_TRUE(hold["held"].get<bool>());
  // The controller switched to started from a converged solve of (17) at the switch state and
  // flew to the end; its commands stayed inside the bounds after the transient.
  const json& phases = s["controller"]["phases"];
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_TRUE(phases[1]["initial_solve"]["converged"].get<bool>());
  EXPECT_EQ(phases[1]["working_rotors"], 5);
  EXPECT_EQ(phases[0]["working_rotors"], 6);
  EXPECT_LE(s["saturation"]["max_violation_after_settle"].get<double>(), 0.05);
}

TEST_P(Experiment, NoWithTheNominalControllerDoesNotHold) {
  // With the recommended solver the six-rotor controller keeps the vehicle in the air, but it
  // drops more than 1 m, spins up in yaw and ends far below the target: position not held.
  const json s = run("no.json", GetParam().sets, 0);
  EXPECT_EQ(s["status"], "not_recovered");
  const json& ev = s["events"];
  EXPECT_FALSE(ev.contains("controller_switch"));
  EXPECT_FALSE(ev["hold"]["held"].get<bool>());
  EXPECT_GT(ev["hold"]["max_vertical_error"].get<double>(), 1.0);
  EXPECT_GT(ev["after_failure"]["max_tilt_deg"].get<double>(), 30.0);
  EXPECT_GT(std::abs(s["final"]["angular_velocity"][2].get<double>()), 8.0);  // spinning [rad/s]
}

TEST_P(Experiment, NoWithThePapersSolverLosesControlWithinThreeSeconds) {
  // Table 5's solver (5 GMRES iterations, no preconditioner), as on the vehicle: within 3 s of
  // the failure the nominal controller either tilts the vehicle past 60 degrees (paper sensor
  // rates: at 5.94 s) or its own solver diverges first (ideal sensors: ||F|| jumps past 1e12 at
  // 5.91 s with the tilt at 36 degrees and growing). Either way it does not fly the vehicle.
  std::vector<std::string> sets = GetParam().sets;
  sets.push_back("/controller/preconditioner=none");
  const json s = run("no.json", sets, 3);
  EXPECT_EQ(s["status"], "diverged");
  const json& lost = s["events"]["after_failure"];
  const double ended = s["ended_at"]["t"].get<double>();
  EXPECT_LT(ended, 8.0);
  EXPECT_GT(lost["max_tilt_deg"].get<double>(), 30.0);
  if (lost["lost_control"].get<bool>()) {
    EXPECT_LT(lost["tilt_exceeded_t"].get<double>(), ended);
  } else {
    EXPECT_FALSE(lost["complete"].get<bool>()) << "the run must have ended inside the 3 s window";
  }
}

INSTANTIATE_TEST_SUITE_P(Experiment, Experiment,
                         ::testing::Values(Sensing{"ideal", {"/sensors=null"}}, Sensing{"paper_rates", {}}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hexmpc::test
