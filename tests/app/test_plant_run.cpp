// /plant and the sensors' limits end to end through the CLI (issue 16): an empty /plant changes
// nothing, a rotor lag shows in the trace's thrusts, a disturbance has its columns, a heavier or
// lighter vehicle than the model settles below or above the target, the summary reports the
// quaternion drift.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

// Case 1 from a benign 10-degree tilt, 2 s.
std::string case1(const std::string& extra) {
  return R"({"failure": {"case": 1}, "controller": {"type": "cgmres"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.17, 0, 0]},
    "simulation": {"duration": 2})" + extra + "}";
}

// The trace without its update_us column (the solve time differs from run to run).
std::vector<std::vector<std::string>> trace_without_timing(const std::filesystem::path& file) {
  auto rows = read_csv_cells(file);
  const auto& h = rows.front();
  const auto it = std::find(h.begin(), h.end(), "update_us");
  const auto col = static_cast<std::size_t>(it - h.begin());
  for (auto& r : rows) {
    if (col < r.size()) r.erase(r.begin() + static_cast<long>(col));
  }
  return rows;
}

CliResult run_in(const std::filesystem::path& dir, const std::string& scenario) {
  write_file(dir / "s.json", scenario);
  return run_cli({"run", (dir / "s.json").string(), "--out", (dir / "out").string()});
}

TEST(PlantRun, AnEmptyPlantSectionChangesNothing) {
  const auto dir = scratch_dir(), a = dir / "a", b = dir / "b";
  std::filesystem::create_directories(a);
  std::filesystem::create_directories(b);
  ASSERT_EQ(run_in(a, case1("")).code, 0);
  ASSERT_EQ(run_in(b, case1(R"(, "plant": {})")).code, 0);
  EXPECT_EQ(trace_without_timing(a / "out/trace.csv"), trace_without_timing(b / "out/trace.csv"));
  const json sa = json::parse(read_file(a / "out/summary.json")), sb = json::parse(read_file(b / "out/summary.json"));
  EXPECT_EQ(sa["final"], sb["final"]);
  EXPECT_FALSE(sa["plant"]["given"].get<bool>());
  EXPECT_TRUE(sb["plant"]["given"].get<bool>());
  EXPECT_FALSE(sa["scenario"].contains("plant"));
  // The resolved /plant names every default: the controller's airframe.
  EXPECT_EQ(sb["scenario"]["plant"]["mass"], sa["scenario"]["airframe"]["mass"]);
  EXPECT_EQ(sb["scenario"]["plant"]["rotor_time_constant"], 0.0);
  // Without projection the drift accumulates; it is reported, not hidden.
  const double drift = sa["plant"]["max_quaternion_norm_error"].get<double>();
  EXPECT_GT(drift, 0.0);
  EXPECT_NEAR(sa["plant"]["final_quaternion_norm"].get<double>(), 1.0, drift + 1e-15);
}

TEST(PlantRun, RotorLagShowsInTheTraceThrusts) {
  const auto dir = scratch_dir();
  const CliResult r = run_in(dir, case1(R"(, "plant": {"rotor_time_constant": 0.03})"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv_cells(dir / "out/trace.csv");
  const auto& h = rows.front();
  ASSERT_EQ(h[17], "u1");
  ASSERT_EQ(h[23], "u1_cmd");
  // The thrust follows the (clipped) command of the sample before through the lag: over one
  // 1 ms sample, T_k+1 - T_k = (1 - exp(-dt / tau)) (c_k - T_k) exactly for a held c_k.
  const json s = json::parse(read_file(dir / "out/summary.json"));
  const double u_min = s["scenario"]["plant"]["u_min"].get<double>(), u_max = s["scenario"]["plant"]["u_max"].get<double>();
  const double a = 1.0 - std::exp(-1e-3 / 0.03);
  int checked = 0;
  double largest_gap = 0.0;
  for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
    for (int i = 0; i < 5; ++i) {  // rotor 6 is stopped
      const double T = std::stod(rows[k][17 + static_cast<std::size_t>(i)]);
      const double T_next = std::stod(rows[k + 1][17 + static_cast<std::size_t>(i)]);
      const double c = std::clamp(std::stod(rows[k][23 + static_cast<std::size_t>(i)]), u_min, u_max);
      ASSERT_NEAR(T_next - T, a * (c - T), 1e-6 * (1.0 + std::abs(c - T))) << "row " << k << " rotor " << i + 1;
      largest_gap = std::max(largest_gap, std::abs(c - T));
      ++checked;
    }
  }
  EXPECT_GT(checked, 9000);
  EXPECT_GT(largest_gap, 0.05);  // the lag is visible
  EXPECT_NE(s["trace"]["row_semantics"].get<std::string>().find("rotor lag"), std::string::npos);
}

TEST(PlantRun, EfficiencyScalesTheTraceThrustsAndSaysSo) {
  const auto dir = scratch_dir();
  const CliResult r = run_in(dir, case1(R"(, "plant": {"efficiency": [0.8, 1, 1, 1, 1, 1]})"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv_cells(dir / "out/trace.csv");
  for (std::size_t k = 1; k < rows.size(); k += 97) {
    const double c = std::clamp(std::stod(rows[k][23]), 0.1046, 6.0);
    ASSERT_NEAR(std::stod(rows[k][17]), 0.8 * c, 1e-12) << "row " << k;
    ASSERT_NEAR(std::stod(rows[k][18]), std::clamp(std::stod(rows[k][24]), 0.1046, 6.0), 1e-12) << "row " << k;
  }
  const json s = json::parse(read_file(dir / "out/summary.json"));
  EXPECT_NE(s["trace"]["row_semantics"].get<std::string>().find("efficiency"), std::string::npos);
}

TEST(PlantRun, DisturbanceHasItsColumnsAndIsSeeded) {
  const std::string scenario =
      case1(R"(, "plant": {"disturbance": {"force": [0.3, 0, 0], "force_noise_std": 0.1, "correlation_time": 0.2, "seed": 5}})");
  const auto dir = scratch_dir(), a = dir / "a", b = dir / "b";
  std::filesystem::create_directories(a);
  std::filesystem::create_directories(b);
  ASSERT_EQ(run_in(a, scenario).code, 0);
  ASSERT_EQ(run_in(b, scenario).code, 0);
  const auto ta = trace_without_timing(a / "out/trace.csv"), tb = trace_without_timing(b / "out/trace.csv");
  EXPECT_EQ(ta, tb);  // the same seed, the same flight
  const auto& h = ta.front();
  const auto fx = static_cast<std::size_t>(std::find(h.begin(), h.end(), "dist_fx") - h.begin());
  ASSERT_LT(fx, h.size());
  EXPECT_EQ(h[fx + 5], "dist_tz");
  double mean = 0.0;
  for (std::size_t k = 1; k < ta.size(); ++k) mean += std::stod(ta[k][fx]);
  mean /= static_cast<double>(ta.size() - 1);
  EXPECT_NEAR(mean, 0.3, 0.1);
  EXPECT_NE(ta[1][fx], ta[2][fx]);
}

TEST(PlantRun, HeavierVehicleSettlesBelowTheTargetLighterAbove) {
  // No integral action in (21): a mass error leaves a steady vertical offset, of the sign of the
  // missing or extra weight, and about the same size either way.
  double z[2];
  int j = 0;
  const auto root = scratch_dir();
  for (const char* scale : {"1.1", "0.9"}) {
    const auto dir = root / scale;
    std::filesystem::create_directories(dir);
    const std::string extra = std::string(R"(, "plant": {"mass_scale": )") + scale + "}";
    std::string s = case1(extra);
    s.replace(s.find(R"("duration": 2)"), 13, R"("duration": 12)");  // settles with a ~2 s time constant
    const CliResult r = run_in(dir, s);
    ASSERT_EQ(r.code, 0) << r.err;
    const json sum = json::parse(read_file(dir / "out/summary.json"));
    z[j++] = sum["final"]["position"][2].get<double>();
    EXPECT_LT(std::abs(sum["final"]["velocity"][2].get<double>()), 5e-4) << scale;  // steady
  }
  EXPECT_LT(z[0], -0.05);
  EXPECT_GT(z[1], 0.05);
  EXPECT_NEAR(-z[0] / z[1], 1.0, 0.5);
}

TEST(PlantRun, SaturatingGyroReadsItsRange) {
  const auto dir = scratch_dir();
  const CliResult r = run_in(dir, R"({"failure": {"case": 1}, "controller": {"type": "open_loop"},
    "initial_state": {"angular_velocity": [0, 4, 0]}, "simulation": {"duration": 0.05},
    "sensors": {"body_rates": {"saturation": 2.5, "bias": [0.01, 0, 0]}}})");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv_cells(dir / "out/trace.csv");
  const auto& h = rows.front();
  const auto wy = static_cast<std::size_t>(std::find(h.begin(), h.end(), "wy_meas") - h.begin());
  const auto wx = static_cast<std::size_t>(std::find(h.begin(), h.end(), "wx_meas") - h.begin());
  ASSERT_LT(wy, h.size());
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_GT(std::stod(rows[k][8]), 2.5);  // the true pitch rate is beyond the range
    ASSERT_EQ(std::stod(rows[k][wy]), 2.5);
    ASSERT_NEAR(std::stod(rows[k][wx]), std::stod(rows[k][7]) + 0.01, 1e-12);
  }
}

}  // namespace
}  // namespace hexmpc::test
