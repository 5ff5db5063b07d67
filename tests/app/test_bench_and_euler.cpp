// The Euler-angle controller (issue 5): it hits the singularity from the paper's start and says so,
// and recovers from a benign start; hexmpc bench times both models in one run.
#include <gtest/gtest.h>
#include <sched.h>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

TEST(EulerController, PaperStartEndsSingularWithTheTraceKept) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/paper/case1.json").string(), "--out", dir.string(),
                               "--set", "/controller/model=euler"});
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "singular");
  const std::string msg = s["message"];
  EXPECT_NE(msg.find("singularity of W(eta)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("measured pitch reached 88.3"), std::string::npos)
      << msg;  // the start, 1.6 deg from lock
  EXPECT_EQ(s["controller"]["model"], "euler");
  EXPECT_EQ(s["controller"]["decision_dimension"], 750);
  // The trace is complete up to the failing sample and has no non-finite number in it.
  std::ifstream in(dir / "trace.csv");
  std::string line, last;
  long rows = 0;
  std::getline(in, line);
  while (std::getline(in, line)) {
    last = line;
    ++rows;
    EXPECT_EQ(line.find("nan"), std::string::npos);
    EXPECT_EQ(line.find("inf"), std::string::npos);
  }
  EXPECT_EQ(rows, s["ended_at"]["step"].get<long>() + 1);
  EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), s["ended_at"]["t"].get<double>());
}

TEST(EulerController, RecoversCase1FromATwentyDegreeTilt) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres", "model": "euler"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.349, 0, 0]},
    "simulation": {"duration": 8}})");
  const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", dir.string(), "--no-trace"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "recovered") << s["recovery"].dump();
  EXPECT_LT(s["final"]["position_error"].get<double>(), 0.05);
}

TEST(BenchCommand, TimesBothModelsAndWritesCsvAndJson) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.349, 0, 0]}})");
  const CliResult r = run_cli({"bench", (dir / "s.json").string(), "--duration", "0.3", "--repeat", "2",
                               "--warmup", "50", "--out", (dir / "b").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("quaternion"), std::string::npos);
  EXPECT_NE(r.out.find("euler"), std::string::npos);
  const json j = json::parse(read_file(dir / "b" / "bench.json"));
  ASSERT_EQ(j["results"].size(), 2u);
  for (const auto& row : j["results"]) {
    EXPECT_EQ(row["runs"], 2);
    EXPECT_EQ(row["updates_run"], 2 * 301);
    EXPECT_EQ(row["updates_timed"], 2 * (301 - 50));
    EXPECT_GT(row["median_us"].get<double>(), 0.0);
    EXPECT_LE(row["median_us"].get<double>(), row["p99_us"].get<double>());
    EXPECT_LE(row["p99_us"].get<double>(), row["p999_us"].get<double>());
    EXPECT_LE(row["p999_us"].get<double>(), row["max_us"].get<double>());
    // What the slowest update was made of: its evaluations of F (kmax 5 without a tolerance: 7).
    EXPECT_EQ(row["max_update_evaluations"], 7);
    EXPECT_GT(row["median_us_per_evaluation"].get<double>(), 0.0);
    EXPECT_NEAR(row["max_unexplained_us"].get<double>(),
                row["max_us"].get<double>() - 7 * row["median_us_per_evaluation"].get<double>(), 1e-9);
    EXPECT_GT(row["ratio_quaternion_over_euler_median"].get<double>(), 0.0);
    const auto& q = row["quantiles_us"];
    ASSERT_EQ(q["p"].size(), q["us"].size());
    EXPECT_EQ(q["p"].front(), 0.0);
    EXPECT_EQ(q["p"].back(), 1.0);
    EXPECT_EQ(q["us"].back().get<double>(), row["max_us"].get<double>());
    for (std::size_t k = 1; k < q["us"].size(); ++k)
      EXPECT_LE(q["us"][k - 1].get<double>(), q["us"][k].get<double>());
  }
  EXPECT_TRUE(j["software"].contains("cpu_model"));
  EXPECT_TRUE(j["software"].contains("cxx_flags"));
  EXPECT_TRUE(j["settings"]["pinned_cpu"].is_null());
  const std::string csv = read_file(dir / "b" / "bench.csv");
  EXPECT_EQ(csv.rfind("scenario,model,runs,statuses,updates,median_us", 0), 0u);
}

// The printed table: a scenario name longer than the column still leaves a gap before the model,
// and with one model timed the quaternion/Euler ratio is "-", not a number nobody measured.
TEST(BenchCommand, TableKeepsLongNamesApartAndMarksAMissingRatio) {
  const auto dir = scratch_dir();
  write_file(dir / "a_long_scenario_name.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.349, 0, 0]}})");
  const CliResult r = run_cli({"bench", (dir / "a_long_scenario_name.json").string(), "--duration", "0.1",
                               "--repeat", "1", "--warmup", "10", "--models", "quaternion"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t row = r.out.find("\na_long_scenario_name");
  ASSERT_NE(row, std::string::npos) << r.out;
  const std::string line = r.out.substr(row + 1, r.out.find('\n', row + 1) - row - 1);
  EXPECT_NE(line.find("a_long_scenario_name  quaternion"), std::string::npos) << line;
  EXPECT_NE(line.find("       -  not_recovered"), std::string::npos) << line;  // 0.1 s: not yet recovered
}

// --pin: on a CPU this process may use, the bench runs pinned and says so; on one it may not, a
// clear error (exit 2) names the CPUs it may use, and nothing is written.
TEST(BenchCommand, PinsToAnAllowedCpuAndRejectsOthers) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.349, 0, 0]}})");
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  int first = -1, outside = -1;
  for (int k = 0; k < CPU_SETSIZE; ++k) {
    if (CPU_ISSET(k, &allowed) && first < 0) first = k;
    if (!CPU_ISSET(k, &allowed)) outside = k;  // the last CPU not allowed
  }
  ASSERT_GE(first, 0);
  ASSERT_GE(outside, 0);
  CliResult r =
      run_cli({"bench", (dir / "s.json").string(), "--duration", "0.05", "--repeat", "1", "--warmup", "0",
               "--models", "quaternion", "--pin", std::to_string(outside), "--out", (dir / "bad").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--pin: CPU " + std::to_string(outside) + " is not one this process may run on"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  r = run_cli({"bench", (dir / "s.json").string(), "--duration", "0.05", "--repeat", "1", "--warmup", "0",
               "--models", "quaternion", "--pin", std::to_string(first), "--out", (dir / "b").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pinned to CPU " + std::to_string(first)), std::string::npos) << r.out;
  EXPECT_EQ(json::parse(read_file(dir / "b" / "bench.json"))["settings"]["pinned_cpu"], first);
  cpu_set_t now;
  CPU_ZERO(&now);
  ASSERT_EQ(sched_getaffinity(0, sizeof(now), &now), 0);
  EXPECT_EQ(CPU_COUNT(&now), 1);  // the bench runs in this process: it is pinned now ...
  EXPECT_TRUE(CPU_ISSET(first, &now));
  ASSERT_EQ(sched_setaffinity(0, sizeof(allowed), &allowed), 0);  // ... and set free for the next tests
}

TEST(BenchCommand, RejectsBadInputBeforeTiming) {
  const auto dir = scratch_dir();
  CliResult r = run_cli({"bench", "--models", "quaternion,rodrigues", "--out", (dir / "b").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rodrigues"), std::string::npos);
  write_file(dir / "open.json", R"({"controller": {"type": "open_loop"}})");
  r = run_cli({"bench", (dir / "open.json").string(), "--out", (dir / "b").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/controller/type: expected \"cgmres\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "b"));
}

}  // namespace
}  // namespace hexmpc::test
