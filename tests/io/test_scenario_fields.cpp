// The field lists of io/scenario_fields.hpp: each reads what it writes, an absent key keeps the
// struct's default, the range is enforced, and configs/README.md documents every field.
#include <gtest/gtest.h>

#include "io/errors.hpp"
#include "io/scenario_fields.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

template <class S, std::size_t N>
void expect_documented(const std::string& readme, const std::string& section, const io::FieldList<S, N>& list) {
  for (const auto& f : list) {
    EXPECT_NE(readme.find("`" + section + "/" + f.name + "`"), std::string::npos) << section << "/" << f.name;
    EXPECT_GT(std::string(f.doc).size(), 0u) << f.name;
  }
}

TEST(ScenarioFields, EveryFieldIsInTheConfigsReadme) {
  const std::string readme = read_file(source_path("configs/README.md"));
  expect_documented(readme, "/airframe", io::fields::kAirframe);
  expect_documented(readme, "/controller", io::fields::kSolver);
  expect_documented(readme, "/controller", io::fields::kBoundSettings);
  expect_documented(readme, "/controller", io::fields::kModelSettings);
  expect_documented(readme, "/simulation/integrator", io::fields::kIntegrator);
  expect_documented(readme, "/simulation/recovery", io::fields::kRecovery);
  expect_documented(readme, "/simulation/failure_response", io::fields::kFailureResponse);
  expect_documented(readme, "/sensors/position", io::fields::kSensorChannel);
  expect_documented(readme, "/sensors/attitude", io::fields::kSensorChannel);
  expect_documented(readme, "/output", io::fields::kOutput);
  expect_documented(readme, "/cost", io::fields::kCost);
  expect_documented(readme, "/cost", io::fields::kTerminalCost);
  expect_documented(readme, "/sensors", io::fields::kSensors);
  expect_documented(readme, "/sensors/attitude", io::fields::kSensorBias);
  expect_documented(readme, "/sensors/body_rates", io::fields::kSensorBias);
  expect_documented(readme, "/plant", io::fields::kPlant);
  expect_documented(readme, "/plant", io::fields::kRotorDynamics);
  expect_documented(readme, "/plant/disturbance", io::fields::kDisturbance);
}

TEST(ScenarioFields, AbsentKeysKeepTheDefaultsAndWrittenValuesReadBack) {
  const json empty = json::object();
  io::ObjectReader r0(empty, "f.json", "/controller");
  solver::SolverSettings d;
  io::read_fields(r0, d, io::fields::kSolver);
  const solver::SolverSettings defaults;
  EXPECT_EQ(d.N, defaults.N);
  EXPECT_EQ(d.kmax, defaults.kmax);
  EXPECT_EQ(d.residual_limit, defaults.residual_limit);

  const solver::SolverSettings s = [] {
    solver::SolverSettings v;
    v.N = 17;
    v.Tf = 0.7;
    v.alpha = 3.0;
    v.zeta = 12.5;
    v.kmax = 9;
    v.fd_step = 1e-7;
    v.newton_tolerance = 1e-9;
    v.newton_max_iterations = 11;
    v.residual_limit = 50.0;
    return v;
  }();
  json j = json::object();
  io::write_fields(j, s, io::fields::kSolver);
  EXPECT_EQ(j.size(), io::fields::kSolver.size());
  EXPECT_TRUE(j["N"].is_number_integer());
  io::ObjectReader r(j, "f.json", "/controller");
  solver::SolverSettings back;
  io::read_fields(r, back, io::fields::kSolver);
  r.finish();  // every key written is a key read
  EXPECT_EQ(back.N, 17);
  EXPECT_EQ(back.Tf, 0.7);
  EXPECT_EQ(back.alpha, 3.0);
  EXPECT_EQ(back.zeta, 12.5);
  EXPECT_EQ(back.kmax, 9);
  EXPECT_EQ(back.fd_step, 1e-7);
  EXPECT_EQ(back.newton_tolerance, 1e-9);
  EXPECT_EQ(back.newton_max_iterations, 11);
  EXPECT_EQ(back.residual_limit, 50.0);
}

TEST(ScenarioFields, RangesAreEnforcedWithThePath) {
  const json bad = {{"T_f", 0.0}};
  io::ObjectReader r(bad, "f.json", "/controller");
  solver::SolverSettings s;
  try {
    io::read_fields(r, s, io::fields::kSolver);
    FAIL() << "T_f = 0 accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/controller/T_f");
    EXPECT_NE(std::string(e.what()).find("expected a number > 0"), std::string::npos) << e.what();
  }
  const json big = {{"trace_every", 0}};
  io::ObjectReader o(big, "f.json", "/output");
  io::OutputSection out;
  EXPECT_THROW(io::read_fields(o, out, io::fields::kOutput), io::InputError);
}

}  // namespace
}  // namespace hexmpc::test
