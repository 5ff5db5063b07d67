// Up-front limits (src/io/resource_limits.hpp): the trace-size estimate against real traces, the
// refusals and --allow-large.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/resource_limits.hpp"
#include "io/scenario.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

// The estimate errs high, but not by much: within [actual, 1.5 actual] on real traces of both
// controllers (37 and 29 columns); a hover trace (exact zeros, short numbers) is only bounded.
TEST(ResourceLimits, TraceEstimateBoundsTheRealTraceFromAbove) {
  const auto dir = scratch_dir();
  write_file(dir / "tumble.json", R"({"failure": {"case": 1}, "simulation": {"duration": 1}, "output": {"trace_every": 1}})");
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {source_path("configs/recommended/case1.json").string(), {"--set", "/simulation/duration=0.3"}},
      {(dir / "tumble.json").string(), {}},
      {(dir / "tumble.json").string(), {"--set", "/output/trace_every=7"}},
      // Sec. 5: two controllers, sensor columns and the controller column.
      {source_path("configs/experiment/fto.json").string(),
       {"--set", "/simulation/duration=0.3", "--set", "/simulation/recovery/window=0.1", "--set", "/failure/time=0.1",
        "--set", "/controller_switch/delay=0.05"}},
      {source_path("configs/hover.json").string(), {"--set", "/simulation/duration=2"}}};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto out = dir / std::to_string(i);
    std::vector<std::string> args{"run", runs[i].first, "--out", out.string(), "-q"};
    args.insert(args.end(), runs[i].second.begin(), runs[i].second.end());
    ASSERT_EQ(run_cli(args).code, 0) << runs[i].first;
    std::vector<std::string> sets;
    for (std::size_t k = 1; k < runs[i].second.size(); k += 2) sets.push_back(runs[i].second[k]);
    const io::Scenario s = io::load_scenario(runs[i].first, sets);
    const io::ResourceEstimate e = io::estimate_run(s, true);
    const double actual = static_cast<double>(std::filesystem::file_size(out / "trace.csv"));
    EXPECT_GE(e.trace_bytes, actual) << runs[i].first;
    const std::string trace = read_file(out / "trace.csv");
    const std::string header = trace.substr(0, trace.find('\n'));
    EXPECT_EQ(e.trace_columns, 1.0 + static_cast<double>(std::count(header.begin(), header.end(), ','))) << runs[i].first;
    if (i + 1 < runs.size()) {
      EXPECT_LE(e.trace_bytes, 1.5 * actual) << runs[i].first;
    }
    EXPECT_EQ(io::estimate_run(s, false).trace_bytes, 0.0);  // --no-trace
  }
}

TEST(ResourceLimits, RefusalsNameTheLimitAndTheFlag) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"}, "simulation": {"duration": 1}})");
  const io::Scenario s = io::load_scenario(dir / "s.json");
  const io::ResourceEstimate e = io::estimate_run(s, true);
  EXPECT_EQ(e.samples, 1001.0);
  EXPECT_EQ(e.trace_rows, 1002.0);  // every sample and the final one (trace_every = 1)
  EXPECT_EQ(e.trace_columns, 37.0);
  // dim U = 750: the GMRES basis (kmax + 1 = 6 vectors) and the work vectors dominate.
  EXPECT_GT(e.memory_bytes, 8.0 * 750 * 6);
  EXPECT_LT(e.memory_bytes, 1e6);
  EXPECT_EQ(io::check_run(s, e, {}, false), "");

  io::ResourceLimits tight;
  tight.max_trace_bytes = 1000;
  std::string m = io::check_run(s, e, tight, false);
  EXPECT_NE(m.find("the trace would be about"), std::string::npos) << m;
  EXPECT_NE(m.find("above the limit of 1000 bytes"), std::string::npos) << m;
  EXPECT_NE(m.find("--allow-large"), std::string::npos) << m;
  EXPECT_EQ(io::check_run(s, e, tight, true), "");
  tight = {};
  tight.max_memory_bytes = 1000;
  m = io::check_run(s, e, tight, false);
  EXPECT_NE(m.find("the controller would need about"), std::string::npos) << m;
  EXPECT_NE(m.find("N = 50, kmax = 5"), std::string::npos) << m;
  EXPECT_EQ(io::check_run(s, e, tight, true), "");

  // More samples than a run can count: refused even with --allow-large.
  io::ResourceEstimate huge = e;
  huge.samples = 1e300;
  EXPECT_NE(io::check_run(s, huge, {}, true).find("more than a run can count"), std::string::npos);

  EXPECT_NE(io::check_sweep(2e6, 0, 0, {}, false).find("the sweep has 2e+06 runs"), std::string::npos);
  EXPECT_NE(io::check_sweep(2, 3e9, 0, {}, false).find("the sweep's traces would be about 2.79 GiB"), std::string::npos);
  EXPECT_NE(io::check_sweep(2, 0, 5e9, {}, false).find("parallel runs would need about"), std::string::npos);
  EXPECT_EQ(io::check_sweep(2e6, 3e9, 5e9, {}, true), "");
}

TEST(ResourceLimits, MemoryGrowsWithTheHorizonAndKmax) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"}, "simulation": {"duration": 1}})");
  const double base = io::estimate_run(io::load_scenario(dir / "s.json"), false).memory_bytes;
  const double wide = io::estimate_run(io::load_scenario(dir / "s.json", {"/controller/N=500"}), false).memory_bytes;
  const double deep = io::estimate_run(io::load_scenario(dir / "s.json", {"/controller/kmax=50"}), false).memory_bytes;
  const double block = io::estimate_run(io::load_scenario(dir / "s.json", {"/controller/preconditioner=stage_block"}), false).memory_bytes;
  EXPECT_GE(wide - base, 8.0 * 6750 * 6);           // dim U 750 -> 7500: 6 basis vectors of 6750 more
  EXPECT_GE(deep - base, 8.0 * 750 * 45);           // 45 more basis vectors of dim U = 750
  // The preconditioned basis Z = M^-1 V (dim U x kmax) and 50 x 5 inverse rotor blocks of 3 x 3.
  EXPECT_DOUBLE_EQ(block - base, 8.0 * (750 * 5 + 50 * 5 * 9));
  EXPECT_EQ(io::estimate_run(io::load_scenario(source_path("configs/hover.json")), true).memory_bytes, 0.0);
}

TEST(ResourceLimits, AllowLargeIsAcceptedByRunAndSweep) {
  const auto dir = scratch_dir();
  CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", (dir / "run").string(), "--set",
                         "/simulation/duration=0.05", "--allow-large", "-q"});
  EXPECT_EQ(r.code, 0) << r.err;
  write_file(dir / "spec.json", R"({"base": ")" + source_path("configs/hover.json").string() +
                                    R"(", "set": {"/simulation/duration": 0.02}, "grid": [{"pointer": "/airframe/mass", "values": [1.6, 1.7]}]})");
  r = run_cli({"sweep", (dir / "spec.json").string(), "--out", (dir / "sweep").string(), "--allow-large", "-q", "-j", "1"});
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace hexmpc::test
