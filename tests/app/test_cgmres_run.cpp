// C/GMRES runs end to end through the CLI: recovery from a benign start, a divergence that is
// reported (not hidden), the dimension of U per layout, and the Appendix B yaw-rate reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

TEST(CgmresRun, Case1RecoversFromATwentyDegreeTilt) {
  const auto dir = scratch_dir();
  write_file(dir / "s.json", R"({"failure": {"case": 1}, "controller": {"type": "cgmres"},
    "initial_state": {"velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "euler_angles": [0.349, 0, 0]},
    "simulation": {"duration": 5}})");
  const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "recovered") << s["recovery"].dump();
  EXPECT_LT(s["final"]["position_error"].get<double>(), 0.05);
  EXPECT_EQ(s["controller"]["decision_dimension"], 750);  // 50 stages x 3 x 5 working rotors
  EXPECT_EQ(s["controller"]["working_rotors"], 5);
  EXPECT_TRUE(s["controller"]["initial_solve"]["converged"].get<bool>());
  EXPECT_LT(s["controller"]["initial_solve"]["residual_norm"].get<double>(), 1e-10);
  EXPECT_EQ(s["controller"]["updates"], 5001);
  EXPECT_EQ(s["timing"]["update_us"]["count"], 5001);
  EXPECT_GT(s["timing"]["update_us"]["median"].get<double>(), 0.0);

  const auto rows = read_csv_cells(dir / "trace.csv");
  const auto& h = rows.front();
  ASSERT_EQ(h.size(), 37u);
  EXPECT_EQ(h[29], "u1_dummy");
  EXPECT_EQ(h[35], "opt_error");
  EXPECT_EQ(h[36], "update_us");
  // The bound equality (19) holds along the run: (u - c)^2 + u'^2 = r^2 for working rotors.
  const double c = (0.1046 + 6.0) / 2, rad = (6.0 - 0.1046) / 2;
  for (std::size_t k = 1; k < rows.size(); k += 500) {
    const double u1 = std::stod(rows[k][23]), d1 = std::stod(rows[k][29]);
    EXPECT_NEAR((u1 - c) * (u1 - c) + d1 * d1, rad * rad, 1e-2) << "row " << k;
    EXPECT_EQ(std::stod(rows[k][34]), 0.0);  // rotor 6 is stopped: no dummy
    EXPECT_TRUE(std::isfinite(std::stod(rows[k][35])));
  }
}

TEST(CgmresRun, PaperCase1AtKmax5DivergesAndSaysWhere) {
  // At the paper's settings case 1 diverges (paper-notes.md: so does the best public
  // implementation at kmax = 5). The run must stop with a clear status, keep the trace, exit 3.
  const auto dir = scratch_dir();
  const CliResult r =
      run_cli({"run", source_path("configs/paper/case1.json").string(), "--out", dir.string()});
  ASSERT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "diverged");
  const double t_end = s["ended_at"]["t"].get<double>();
  EXPECT_GT(t_end, 1.0);
  EXPECT_LT(t_end, 20.0);
  EXPECT_NE(s["message"].get<std::string>().find("residual_limit"), std::string::npos) << s["message"];
  EXPECT_GT(s["controller"]["max_opt_error"].get<double>(), 1e3);
  const auto rows = read_csv_cells(dir / "trace.csv");
  ASSERT_GT(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(std::stod(rows.back()[0]), t_end);  // the trace reaches the failing sample
  for (std::size_t k = 1; k < rows.size(); ++k) ASSERT_EQ(rows[k].size(), rows.front().size()) << "row " << k;
  for (const auto& cell : rows.back()) EXPECT_TRUE(std::isfinite(std::stod(cell))) << cell;
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST(CgmresRun, DecisionDimensionFollowsTheWorkingRotors) {
  const auto dir = scratch_dir();
  for (const auto& [failure, dim] :
       std::vector<std::pair<std::string, int>>{{"{}", 900}, {R"({"case": 5})", 450}}) {
    write_file(dir / "s.json", R"({"failure": )" + failure + R"(, "controller": {"type": "cgmres"},
      "airframe": {"u_max": 12}, "simulation": {"duration": 0.01}})");
    const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", (dir / "o").string(), "-q"});
    ASSERT_NE(r.code, 2) << r.err;
    const json s = json::parse(read_file(dir / "o" / "summary.json"));
    EXPECT_EQ(s["controller"]["decision_dimension"], dim) << failure;
  }
}

TEST(CgmresRun, EquilibriumYawRateIsResolvedAtStartUp) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/paper/case6.json").string(), "--out", dir.string(),
                               "--set", "/simulation/duration=0.01", "-q"});
  ASSERT_NE(r.code, 2) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  const json& y = s["controller"]["yaw_rate_reference"];
  EXPECT_EQ(y["source"], "equilibrium");
  EXPECT_EQ(y["equilibrium"]["status"], "found");
  EXPECT_NEAR(y["w3bar"].get<double>(), y["equilibrium"]["w3bar"].get<double>(), 0.0);
  EXPECT_LT(y["w3bar"].get<double>(), -11.2);  // case 6 asks for a much faster spin than case 4
}

// The converged reference (/controller/method = converged): every sample's U solves F = 0 to
// the tolerance, and the trace and summary say so sample by sample.
TEST(CgmresRun, ConvergedReferenceSolvesEverySampleToTheTolerance) {
  const auto dir = scratch_dir();
  const CliResult r =
      run_cli({"run", source_path("configs/recommended/case1.json").string(), "--out", dir.string(), "--set",
               "/simulation/duration=0.2", "--set", "/controller/method=converged", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  const json& c = s["controller"];
  EXPECT_EQ(c["method"], "converged");
  ASSERT_TRUE(c.contains("solve")) << c.dump();
  EXPECT_EQ(c["solve"]["samples"], c["updates"]);
  EXPECT_EQ(c["solve"]["not_converged"], 0);
  EXPECT_LE(c["solve"]["max_final_opt_error"].get<double>(), 1e-6);
  EXPECT_GE(c["solve"]["steps"].get<long>(), 1);
  const auto rows = read_csv_cells(dir / "trace.csv");
  const auto& h = rows.front();
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::size_t steps = col("newton_steps"), residual = col("corrected_opt_error");
  ASSERT_LT(steps, h.size());
  ASSERT_LT(residual, h.size());
  ASSERT_EQ(rows.size(), 202u);  // header and 201 samples
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_LE(std::stod(rows[i][residual]), 1e-6) << "row " << i;
}

// Multiple shooting from the CLI: the summary names it and reports the largest defect, the trace
// has the defects per sample, each no larger than the whole residual, and the run recovers the
// start as single shooting does (case 4 of the recommended setting, the first 0.5 s).
TEST(CgmresRun, MultipleShootingReportsItsDefects) {
  const auto dir = scratch_dir();
  const CliResult r =
      run_cli({"run", source_path("configs/recommended/case4.json").string(), "--out", dir.string(), "--set",
               "/simulation/duration=0.5", "--set", "/controller/shooting=multiple", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  const json& c = s["controller"];
  EXPECT_EQ(c["shooting"], "multiple");
  EXPECT_EQ(s["scenario"]["controller"]["shooting"], "multiple");
  ASSERT_TRUE(c.contains("max_defect")) << c.dump();
  const double max_defect = c["max_defect"].get<double>();
  EXPECT_GT(max_defect, 0.0);
  EXPECT_LE(max_defect, c["max_opt_error"].get<double>());
  const auto rows = read_csv_cells(dir / "trace.csv");
  const auto& h = rows.front();
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::size_t defect = col("shooting_defect"), opt = col("opt_error");
  ASSERT_LT(defect, h.size());
  ASSERT_EQ(rows.size(), 502u);  // header and 501 samples
  double largest = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double d = std::stod(rows[i][defect]);
    EXPECT_LE(d, std::stod(rows[i][opt])) << "row " << i;
    largest = std::max(largest, d);
  }
  EXPECT_DOUBLE_EQ(largest, max_defect);
  // Single shooting has neither.
  const auto single = dir / "single";
  ASSERT_EQ(run_cli({"run", source_path("configs/recommended/case4.json").string(), "--out", single.string(),
                     "--set", "/simulation/duration=0.05", "-q"})
                .code,
            0);
  const json s1 = json::parse(read_file(single / "summary.json"));
  EXPECT_EQ(s1["controller"]["shooting"], "single");
  EXPECT_FALSE(s1["controller"].contains("max_defect"));
}

// The residual safeguard fires only above its threshold, says how often, and with a threshold
// never reached the run is the same as without it.
TEST(CgmresRun, SafeguardIsReportedAndInertBelowItsThreshold) {
  const auto dir = scratch_dir();
  const std::string config = source_path("configs/paper/case1.json").string();
  const auto run = [&](const std::string& out, std::vector<std::string> sets) {
    std::vector<std::string> args{"run",        config, "--out", (dir / out).string(),
                                  "--no-trace", "-q",   "--set", "/simulation/duration=0.05"};
    args.insert(args.end(), sets.begin(), sets.end());
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(read_file(dir / out / "summary.json"));
  };
  const json plain = run("plain", {});
  const json quiet = run("quiet", {"--set", "/controller/safeguard_corrections=2", "--set",
                                   "/controller/safeguard_threshold=1e6"});
  const json eager = run("eager", {"--set", "/controller/safeguard_corrections=1", "--set",
                                   "/controller/safeguard_threshold=1e-300"});
  EXPECT_FALSE(plain["controller"].contains("safeguard"));
  EXPECT_EQ(quiet["controller"]["safeguard"]["samples"], 0);
  EXPECT_EQ(quiet["final"]["position"], plain["final"]["position"]);
  EXPECT_EQ(quiet["final"]["quaternion"], plain["final"]["quaternion"]);
  // Every update starts above 1e-300, so the safeguard fires at every one of them.
  EXPECT_EQ(eager["controller"]["safeguard"]["samples"], eager["controller"]["updates"]);
  EXPECT_GE(eager["controller"]["safeguard"]["steps"].get<long>(), 1);
  EXPECT_EQ(eager["controller"]["safeguard"]["max_corrections"], 1);
}

// The summary's paths (issue 26): the updates on each path the settings allow add up to all of
// them and none took more evaluations of F than its cap; the clock's figures (timing.controller)
// give each path's largest time and the largest update's path, which is the timing block's max.
TEST(CgmresRun, SummaryReportsEveryPathAndTheLargestUpdate) {
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/recommended/case1.json").string(), "--out",
                               (dir / "rec").string(), "--no-trace", "-q", "--set",
                               "/simulation/duration=0.3", "--set", "/controller/safeguard_threshold=0.002"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "rec" / "summary.json"));
  const json& c = s["controller"];
  ASSERT_TRUE(c.contains("paths")) << c.dump(2);
  const json& clock = s["timing"]["controller"];
  long total = 0;
  for (const char* path : {"continuation", "safeguard", "restart"}) {
    ASSERT_TRUE(c["paths"].contains(path)) << path;
    const json& p = c["paths"][path];
    total += p["updates"].get<long>();
    if (p["updates"].get<long>() > 0) {
      EXPECT_LE(p["evaluations_max"].get<long>(), p["cap_evaluations"].get<long>()) << path;
      EXPECT_LE(clock["paths"][path]["max_us"].get<double>(), clock["largest_update"]["us"].get<double>())
          << path;
    } else {
      EXPECT_TRUE(clock["paths"][path]["max_us"].is_null()) << path;
    }
    EXPECT_TRUE(clock["paths"][path]["cap_fits_dt"].is_boolean()) << path;
    EXPECT_FALSE(p.contains("max_us")) << path;  // the clock's figures are under timing only
  }
  EXPECT_FALSE(c["paths"].contains("converged"));
  EXPECT_EQ(total, c["updates"].get<long>());
  // ||F|| starts above 0.002 at some samples of the first 0.3 s and below it at others.
  EXPECT_GT(c["paths"]["safeguard"]["updates"].get<long>(), 0);
  EXPECT_GT(c["paths"]["continuation"]["updates"].get<long>(), 0);
  EXPECT_EQ(c["paths"]["restart"]["cap_stage_newton"], 50);
  EXPECT_EQ(clock["largest_update"]["us"], s["timing"]["update_us"]["max"]);
  const std::string largest = clock["largest_update"]["path"];
  EXPECT_TRUE(largest == "continuation" || largest == "safeguard" || largest == "restart") << largest;
  EXPECT_GE(clock["largest_update"]["evaluations"].get<long>(), 2);
  // Each path's cap is read at its own time per evaluation where it ran, else the continuation's.
  EXPECT_EQ(clock["paths"]["safeguard"]["us_per_evaluation_from"], "safeguard");
  EXPECT_EQ(clock["paths"]["restart"]["us_per_evaluation_from"], "continuation");
  EXPECT_EQ(clock["paths"]["restart"]["us_per_evaluation"],
            clock["paths"]["continuation"]["us_per_evaluation"]);
  EXPECT_NEAR(clock["paths"]["safeguard"]["cap_estimate_us"].get<double>(),
              69 * clock["paths"]["safeguard"]["us_per_evaluation"].get<double>(), 1e-9);
}

// Invalid solver settings (kmax = 0, kmax > dim U, kmax for an open loop) are hostile files of
// tests/data/bad/ (KmaxZero, KmaxAboveDimU, KmaxWithOpenLoop), checked by
// tests/io/test_scenario_validation.cpp.

}  // namespace
}  // namespace hexmpc::test
