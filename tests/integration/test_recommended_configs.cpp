// The seven recommended configs recover, and keep recovering when kmax is raised to 50 and when
// fd_step is multiplied or divided by 10 (issue 4: "recovery must not be luck"). Full 20 s runs:
// these are the long tests (ctest label "long"), each its own ctest entry so they run in parallel.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

struct Variant {
  int failure_case;
  const char* name;
  std::vector<std::string> sets;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  for (int c = 1; c <= 7; ++c) {
    v.push_back({c, "as_given", {}});
    v.push_back({c, "kmax50", {"--set", "/controller/kmax=50"}});
    v.push_back({c, "fd_step_x10", {"--set", "/controller/fd_step=1e-7"}});
    v.push_back({c, "fd_step_div10", {"--set", "/controller/fd_step=1e-9"}});
  }
  return v;
}

class RecommendedConfig : public ::testing::TestWithParam<Variant> {};

TEST_P(RecommendedConfig, Recovers) {
  const Variant& v = GetParam();
  const auto dir = scratch_dir();
  const auto config = source_path("configs/recommended/case" + std::to_string(v.failure_case) + ".json");
  std::vector<std::string> args{"run", config.string(), "--out", dir.string(), "--no-trace", "-q"};
  args.insert(args.end(), v.sets.begin(), v.sets.end());
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "recovered") << s["message"] << " " << s["recovery"].dump();
  EXPECT_DOUBLE_EQ(s["final"]["t"].get<double>(), 20.0);
  if (v.failure_case == 4 || v.failure_case == 6 || v.failure_case == 7) {
    // The yaw rate settles within 1.5 rad/s of its reference (22) at the end.
    const double w3bar = s["controller"]["yaw_rate_reference"]["w3bar"];
    const double ref = w3bar / (1.0 + std::exp(-(20.0 - 2.0)));
    EXPECT_NEAR(s["final"]["angular_velocity"][2].get<double>(), ref, 1.5);
  }
  if (v.failure_case == 4) {
    // The lowest altitude during the recovery is reported (the paper saw about -20 m).
    EXPECT_LT(s["metrics"]["min_altitude"].get<double>(), 0.0);
    EXPECT_GT(s["metrics"]["min_altitude_t"].get<double>(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(SevenCases, RecommendedConfig, ::testing::ValuesIn(variants()), [](const auto& info) {
  return "case" + std::to_string(info.param.failure_case) + "_" + info.param.name;
});

}  // namespace
}  // namespace hexmpc::test
