// The shipped detection config end to end (issue 27): the Sec. 5 FTO with the switch decided by
// the wrench detector under MEMS noise and gusts. It must isolate rotor 6 alone, within 50 ms,
// reconfigure to the failure's controller, and hold the vehicle (the FTO's own rule: recovered,
// altitude drop at most 0.3 m); and a sequential second failure reconfigures again.
#include <gtest/gtest.h>

#include "io/json_reader.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

TEST(DetectionRun, TheFtoWithTheDetectorIsolatesRotorSixAndRecovers) {
  const auto out = scratch_dir() / "fto";
  const CliResult r =
      run_cli({"run", source_path("configs/detection/fto.json").string(), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = io::parse_json_strict(read_file(out / "summary.json"), "summary.json");
  const auto& d = s.at("detection");
  ASSERT_EQ(d.at("isolations").size(), 1u) << d.dump(1);
  const auto& iso = d.at("isolations")[0];
  EXPECT_EQ(iso.at("stopped_rotors"), nlohmann::json::array({6}));
  EXPECT_TRUE(iso.at("correct").get<bool>());
  EXPECT_FALSE(iso.at("false_alarm").get<bool>());
  EXPECT_GT(iso.at("delay").get<double>(), 0.0);
  EXPECT_LE(iso.at("delay").get<double>(), 0.050);
  EXPECT_EQ(d.at("false_alarms").get<long>(), 0);
  EXPECT_TRUE(s.at("recovery").at("recovered").get<bool>());
  EXPECT_LE(s.at("events").at("after_failure").at("max_altitude_drop").get<double>(), 0.3);
  // The trace carries the detector's statistics and which controller flew.
  const auto rows = read_csv_cells(out / "trace.csv");
  const auto& head = rows.at(0);
  EXPECT_NE(std::find(head.begin(), head.end(), "det_statistic"), head.end());
  EXPECT_NE(std::find(head.begin(), head.end(), "acc_z"), head.end());
  const auto flying =
      static_cast<std::size_t>(std::find(head.begin(), head.end(), "controller") - head.begin());
  ASSERT_LT(flying, head.size());
  EXPECT_EQ(rows.at(1).at(flying), "0");
  EXPECT_EQ(rows.back().at(flying), "1");
}

TEST(DetectionRun, ASecondFailureReconfiguresAgain) {
  // Rotor 6 at 5 s, then rotor 2 at 7 s (the pair of case 3; /cost {} takes its defaults): two
  // isolations, each correct, three controllers. (Rotor 3 would not do: the case 1 controller
  // holds it near u_min, so its loss is no loss.) Whether the case 3 controller then recovers
  // from the state it inherits is the controller's matter, not checked here.
  const auto out = scratch_dir() / "two";
  const CliResult r =
      run_cli({"run", source_path("configs/detection/fto.json").string(), "--out", out.string(), "--set",
               "/failure=null", "--set", R"(/failures=[{"time":5,"rotors":[6]},{"time":7,"rotors":[2]}])",
               "--set", "/cost={}", "--set", "/simulation/duration=7.5"});
  ASSERT_TRUE(std::filesystem::exists(out / "summary.json")) << r.err;
  const auto s = io::parse_json_strict(read_file(out / "summary.json"), "summary.json");
  const auto& isos = s.at("detection").at("isolations");
  ASSERT_EQ(isos.size(), 2u) << isos.dump(1);
  EXPECT_EQ(isos[0].at("stopped_rotors"), nlohmann::json::array({6}));
  EXPECT_EQ(isos[1].at("stopped_rotors"), nlohmann::json::array({2, 6}));
  EXPECT_TRUE(isos[1].at("correct").get<bool>());
  EXPECT_LE(isos[1].at("delay").get<double>(), 0.050);
  EXPECT_EQ(s.at("controller").at("phases").size(), 3u);
}

TEST(DetectionRun, TheEscDetectorIsolatesOneStopOnceWhateverTheRotorLagWithinItsBand) {
  // Hover, the ESC detector modelling a 30 ms rotor lag, the vehicle's 20 or 40 ms. After the
  // isolation the reconfigured controller steps the opposite rotor's command from about 2.7 N to
  // u_min; through a lag 10 ms off that left a speed residual over the threshold for more than
  // 10 ms, and a working rotor was isolated (rotor 6 at 2 s: [6] then [3, 6] at 40 ms, a wrong
  // second [6] at 20 ms). The band of lags 30 ms x (1 +- 0.4) leaves one isolation, correct.
  const auto run = [](int rotor, double lag, double uncertainty) {
    const auto out = scratch_dir() / ("esc_" + std::to_string(rotor) + "_" + std::to_string(lag));
    const CliResult r = run_cli({"run",
                                 source_path("configs/detection/hover.json").string(),
                                 "--out",
                                 out.string(),
                                 "--no-trace",
                                 "--set",
                                 "/detector/type=esc",
                                 "--set",
                                 "/sensors/esc={\"rate\": 0, \"noise_std\": 5}",
                                 "--set",
                                 "/failures=[{\"time\": 2.0, \"rotors\": [" + std::to_string(rotor) + "]}]",
                                 "--set",
                                 "/plant/rotor_time_constant=" + std::to_string(lag),
                                 "--set",
                                 "/detector/rotor_time_constant=0.03",
                                 "--set",
                                 "/detector/lag_uncertainty=" + std::to_string(uncertainty),
                                 "--set",
                                 "/simulation/duration=4",
                                 "--set",
                                 "/simulation/recovery/window=1"});
    EXPECT_EQ(r.code == 0 || r.code == 3, true) << r.err;
    return io::parse_json_strict(read_file(out / "summary.json"), "summary.json").at("detection");
  };
  for (int rotor : {6, 2}) {
    for (double lag : {0.02, 0.04}) {
      const auto d = run(rotor, lag, 0.4);
      ASSERT_EQ(d.at("isolations").size(), 1u) << rotor << " " << lag << ": " << d.at("isolations").dump();
      EXPECT_EQ(d.at("isolations")[0].at("stopped_rotors"), nlohmann::json::array({rotor}));
      EXPECT_TRUE(d.at("all_correct").get<bool>());
      EXPECT_LE(d.at("first_delay").get<double>(), 0.030);
    }
  }
  EXPECT_GT(run(6, 0.04, 0.0).at("isolations").size(), 1u);  // no band: the second, wrong isolation
}

}  // namespace
}  // namespace hexmpc::test
