// The CLI end to end on real files.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "solver/cpu_dispatch.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST(RunCommand, HoverConfigWritesTraceAndSummary) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("hover: completed"), std::string::npos) << r.out;

  std::ifstream trace(dir / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t,x,y,z,vx,vy,vz,wx,wy,wz,q0,q1,q2,q3,roll,pitch,yaw,u1,u2,u3,u4,u5,u6,u1_cmd", 0),
            0u)
      << header;
  std::string line, last;
  long rows = 0;
  while (std::getline(trace, line)) {
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 1001);  // trace_every = 10 over 10 s at 1 ms, and the final sample
  const auto cells = split(last);
  ASSERT_EQ(cells.size(), split(header).size());
  EXPECT_EQ(std::stod(cells[0]), 10.0);
  EXPECT_LT(std::abs(std::stod(cells[3])), 1e-9);  // z after 10 s of hover

  const auto summary = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_LT(summary["final"]["position_error"].get<double>(), 1e-9);
  EXPECT_EQ(summary["scenario"]["airframe"]["mass"], 1.608);
  EXPECT_EQ(summary["scenario"]["controller"]["dt"], 0.001);
  EXPECT_EQ(summary["scenario"]["simulation"]["integrator"]["rtol"], 1e-10);
  EXPECT_TRUE(summary["software"].contains("cpu_model"));
  EXPECT_TRUE(summary["software"].contains("hexmpc_version"));
  // The clone of the hot kernels that ran (solver/cpu_dispatch.hpp), as solver::kernel_target() says.
  EXPECT_EQ(summary["software"]["kernels"], solver::kernel_target());
  EXPECT_EQ(summary["trace"]["rows"], 1001);
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(RunCommand, NumbersRoundTripExactly) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "simulation": {"duration": 0.05},
    "controller": {"thrusts": [2.9, 3.1, 0.7, 3.3, 3.0, 0]}})");
  ASSERT_EQ(run_cli({"run", (dir / "s.json").string(), "--out", dir.string(), "-q"}).code, 0);
  std::ifstream trace(dir / "trace.csv");
  std::string line;
  std::getline(trace, line);
  std::getline(trace, line);
  std::getline(trace, line);
  for (const auto& cell : split(line)) {
    const double v = std::stod(cell);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    EXPECT_EQ(std::stod(buf), v);
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), v);
  }
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["scenario"]["failure"]["stopped_rotors"], nlohmann::json::array({6}));
  EXPECT_EQ(s["scenario"]["initial_state"]["quaternion_normalised"], true);  // the paper's 0.99995
}

TEST(RunCommand, SaturationIsReported) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "simulation": {"duration": 0.1},
    "controller": {"thrusts": [7.5, 3.1, 0.0, 3.3, 3.0, 0]}})");
  ASSERT_EQ(run_cli({"run", (dir / "s.json").string(), "--out", dir.string(), "-q"}).code, 0);
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_NEAR(s["saturation"]["max_violation"].get<double>(), 1.5, 1e-12);
  EXPECT_EQ(s["saturation"]["max_violation_rotor"], 1);
  EXPECT_EQ(s["saturation"]["saturated_samples"], 101);
  // Applied thrusts are the saturated ones; commanded ones are logged beside them.
  std::ifstream trace(dir / "trace.csv");
  std::string header, row;
  std::getline(trace, header);
  std::getline(trace, row);
  const auto h = split(header), c = split(row);
  auto col = [&](const std::string& name) {
    return std::stod(c[std::find(h.begin(), h.end(), name) - h.begin()]);
  };
  EXPECT_EQ(col("u1"), 6.0);
  EXPECT_EQ(col("u1_cmd"), 7.5);
  EXPECT_EQ(col("u3"), 0.1046);
  EXPECT_EQ(col("u6"), 0.0);
}

TEST(RunCommand, ReplaysAThrustSchedule) {
  const auto dir = scratch_dir();
  write_file(dir / "u.csv",
             "t,u1,u2,u3,u4,u5,u6\n0,2.62908,2.62908,2.62908,2.62908,2.62908,2.62908\n"
             "0.05,3,3,3,3,3,3\n");
  write_file(dir / "s.json", R"({"controller": {"schedule": "u.csv"}, "simulation": {"duration": 0.1},
    "initial_state": {"velocity": [0,0,0], "angular_velocity": [0,0,0], "quaternion": [1,0,0,0]}})");
  ASSERT_EQ(run_cli({"run", (dir / "s.json").string(), "--out", (dir / "o").string(), "-q"}).code, 0);
  const auto s = nlohmann::json::parse(read_file(dir / "o" / "summary.json"));
  // 0.05 s of hover, then 0.05 s at 18 N total: vz = (18 / m - g) * 0.05.
  const double vz = (18.0 / 1.608 - 9.81) * 0.05;
  EXPECT_NEAR(s["final"]["velocity"][2].get<double>(), vz, 1e-9);
}

TEST(RunCommand, SetOverridesAValue) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", dir.string(),
                               "--set", "/simulation/duration=0.5", "--set", "/output/trace=false"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["final"]["t"], 0.5);
  EXPECT_FALSE(std::filesystem::exists(dir / "trace.csv"));
}

TEST(RunCommand, UnwritableOutputIsAnIoError) {
  const auto dir = scratch_dir();
  write_file(dir / "file", "x");
  const CliResult r =
      run_cli({"run", source_path("configs/hover.json").string(), "--out", (dir / "file" / "sub").string()});
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("cannot create directory"), std::string::npos) << r.err;
}

TEST(RunCommand, HelpAndVersion) {
  CliResult r = run_cli({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  r = run_cli({"run", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--set"), std::string::npos);
  r = run_cli({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("hexmpc "), std::string::npos);
  r = run_cli({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  r = run_cli({});
  EXPECT_EQ(r.code, 2);
}

TEST(RunCommand, ValidatePrintsTheResolvedScenario) {
  const CliResult r = run_cli({"validate", source_path("configs/hover.json").string(), "--print"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["name"], "hover");
  EXPECT_EQ(j["failure"]["working_rotors"].size(), 6u);
}

}  // namespace
}  // namespace hexmpc::test
