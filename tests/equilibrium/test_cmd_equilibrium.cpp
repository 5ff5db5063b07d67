#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"

namespace hexmpc::app {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(std::vector<std::string> args) {
  args.insert(args.begin(), "hexmpc");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(EquilibriumCli, Case4PrintsJsonWithThePaperBound) {
  const CliRun r = run({"equilibrium", "--case", "4", "--json"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["u_max"], 12.0);  // Sec. 4.1: cases 4-7 fly with 12 N
  EXPECT_EQ(j["drag"], "omega3");
  EXPECT_NEAR(j["w3bar"].get<double>(), -11.2, 0.6);
  EXPECT_EQ(j["thrusts"][0], 0.0);
  EXPECT_EQ(j["thrusts"][5], 0.0);
  EXPECT_LT(std::abs(j["residual_b17"].get<double>()), 1e-9);
  EXPECT_GT(j["starts_converged"].get<int>(), 0);
  EXPECT_EQ(j["starts_run"], 64);
}

TEST(EquilibriumCli, StoppedListEqualsTheCaseAndTableMarksStoppedRotors) {
  const CliRun a = run({"equilibrium", "--stopped", "1,6", "--drag", "psidot", "--starts", "16", "--json"});
  const CliRun b = run({"equilibrium", "--case", "4", "--drag", "psidot", "--starts", "16", "--json"});
  ASSERT_EQ(a.code, kExitOk) << a.err;
  EXPECT_EQ(a.out, b.out);
  const CliRun t = run({"equilibrium", "--case", "7"});
  ASSERT_EQ(t.code, kExitOk) << t.err;
  for (const char* s : {"roll phi", "pitch theta", "psi_dot", "body rates", "w3bar", "stopped", "J_de",
                        "residual (B.16)", "residual (B.17)", "starts converged"}) {
    EXPECT_NE(t.out.find(s), std::string::npos) << s << "\n" << t.out;
  }
}

TEST(EquilibriumCli, NoEquilibriumExitsWithNoSolution) {
  const CliRun r = run({"equilibrium", "--case", "7", "--u-max", "5.3"});
  EXPECT_EQ(r.code, kExitNoSolution);
  EXPECT_NE(r.err.find("no equilibrium"), std::string::npos) << r.err;
}

TEST(EquilibriumCli, StaticHoverIsReported) {
  const CliRun r = run({"equilibrium", "--case", "0", "--json"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "static_hover_exists");
}

TEST(EquilibriumCli, BadArgumentsAreBadInput) {
  EXPECT_EQ(run({"equilibrium"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--case", "4", "--stopped", "1,6"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--case", "9"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--stopped", "1,x"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--stopped", "1,1"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--case", "4", "--drag", "quadratic"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--case", "4", "--u-max", "0.05"}).code, kExitBadInput);
  EXPECT_EQ(run({"equilibrium", "--case", "4", "--starts", "0"}).code, kExitBadInput);
}

TEST(EquilibriumCli, AirframeFileIsReadStrictly) {
  const std::string good = write_file("eq_airframe_good.json", R"({"mass": 1.608, "u_max": 12,
      "inertia": [[0.0366, 0, 0.0065], [0, 0.0327, 0.0046], [0.0065, 0.0046, 0.0187]]})");
  const CliRun ok = run({"equilibrium", "--case", "7", "--airframe", good, "--json"});
  ASSERT_EQ(ok.code, kExitOk) << ok.err;
  EXPECT_EQ(nlohmann::json::parse(ok.out)["u_max_source"], "airframe file");

  auto expect_bad = [](const std::string& file, const std::string& path) {
    const CliRun r = run({"equilibrium", "--case", "4", "--airframe", file});
    EXPECT_EQ(r.code, kExitBadInput) << r.err;
    EXPECT_NE(r.err.find(file + ": " + path), std::string::npos) << r.err;
  };
  expect_bad(write_file("eq_airframe_key.json", R"({"masss": 1.6})"), "/masss");
  expect_bad(write_file("eq_airframe_type.json", R"({"mass": "heavy"})"), "/mass");
  expect_bad(write_file("eq_airframe_neg.json", R"({"mass": -1})"), "/mass");
  expect_bad(write_file("eq_airframe_shape.json", R"({"inertia": [[1, 0, 0], [0, 1], [0, 0, 1]]})"),
             "/inertia/1");
  expect_bad(write_file("eq_airframe_asym.json", R"({"inertia": [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]})"),
             "/inertia");
  expect_bad(write_file("eq_airframe_array.json", "[1, 2]"), "/");
  const CliRun syntax = run({"equilibrium", "--case", "4", "--airframe",
                             write_file("eq_airframe_syntax.json", "{\"mass\": }")});
  EXPECT_EQ(syntax.code, kExitBadInput);
  EXPECT_NE(syntax.err.find("invalid JSON"), std::string::npos) << syntax.err;
}

}  // namespace
}  // namespace hexmpc::app
