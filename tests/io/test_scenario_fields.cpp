// The field lists of io/scenario_fields.hpp: each reads what it writes, an absent key keeps the
// struct's default, the range is enforced, and an enum is read and written by its names
// (configs/README.md's table of them: test_configs_readme.cpp).
#include <gtest/gtest.h>

#include <stdexcept>

#include "io/controller_methods.hpp"
#include "io/errors.hpp"
#include "io/scenario_fields.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;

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

// The count is the compiler's: one entry per field, none null.
static_assert(std::tuple_size_v<std::decay_t<decltype(io::fields::kSolver)>> == 21);

TEST(ScenarioFields, NoEntryIsNull) {
  for (const auto& f : io::fields::kSolver) {
    EXPECT_NE(f.name, nullptr);
    EXPECT_NE(f.read, nullptr) << f.name;
    EXPECT_NE(f.write, nullptr) << f.name;
    EXPECT_NE(f.type_text, nullptr) << f.name;
    EXPECT_NE(f.default_text, nullptr) << f.name;
  }
}

TEST(ScenarioFields, EnumsAreReadAndWrittenByTheirNames) {
  const json given = {{"method", "converged"}, {"shooting", "multiple"}, {"preconditioner", "stage_block"}};
  io::ObjectReader r(given, "f.json", "/controller");
  solver::SolverSettings s;
  io::read_fields(r, s, io::fields::kSolver);
  r.finish();
  EXPECT_EQ(s.method, solver::Method::converged);
  EXPECT_EQ(s.shooting, solver::Shooting::multiple);
  EXPECT_EQ(s.preconditioner, solver::Preconditioner::stage_block);
  json j = json::object();
  io::write_fields(j, s, io::fields::kSolver);
  EXPECT_EQ(j["method"], "converged");
  EXPECT_EQ(j["shooting"], "multiple");
  EXPECT_EQ(j["preconditioner"], "stage_block");

  io::CgmresSection g;
  const json model = {{"model", "euler"}, {"bounds", "fischer_burmeister"}};
  io::ObjectReader m(model, "f.json", "/controller");
  io::read_fields(m, g, io::fields::kCgmres);
  EXPECT_EQ(g.model, sim::AttitudeModel::euler);
  EXPECT_EQ(g.bounds, ocp::BoundFormulation::fischer_burmeister);

  const json bad = {{"shooting", "triple"}};
  io::ObjectReader b(bad, "f.json", "/controller");
  try {
    io::read_fields(b, s, io::fields::kSolver);
    FAIL() << "an unknown name accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.path(), "/controller/shooting");
    EXPECT_NE(std::string(e.what()).find(R"(expected one of "single", "multiple", got "triple")"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioFields, DocsTakeTypeAndDefaultFromTheField) {
  const auto find = [](const auto& list, const std::string& name) {
    for (const auto& f : list)
      if (name == f.name) return f;
    throw std::runtime_error("no field " + name);
  };
  const auto N = find(io::fields::kSolver, "N");
  EXPECT_EQ(N.type_text(N), "integer 1..100000");
  EXPECT_EQ(N.default_text(), "50");
  const auto fd = find(io::fields::kSolver, "fd_step");
  EXPECT_EQ(fd.type_text(fd), "number > 0");
  EXPECT_EQ(fd.default_text(), "1e-8");
  const auto method = find(io::fields::kSolver, "method");
  EXPECT_EQ(method.type_text(method), "`\"continuation\"` or `\"converged\"`");
  EXPECT_EQ(method.default_text(), "`\"continuation\"`");
  const auto w = find(io::fields::kCost, "state_weights");
  EXPECT_EQ(w.type_text(w), "13 numbers >= 0");
  const auto q = find(io::fields::kCost, "quaternion_reference");
  EXPECT_EQ(q.default_text(), "[1, 0, 0, 0]");
  const auto seed = find(io::fields::kSensors, "seed");
  EXPECT_EQ(seed.type_text(seed), "integer 0..2^53 - 1");
  EXPECT_TRUE(io::has_field(io::fields::kSolver, "kmax"));
  EXPECT_FALSE(io::has_field(io::fields::kSolver, "thrusts"));
  // Each method owns its keys, and none owns the keys every type shares (type, dt).
  EXPECT_TRUE(io::cgmres_method().owns_key("bounds"));
  EXPECT_FALSE(io::cgmres_method().owns_key("dt"));
  EXPECT_FALSE(io::cgmres_method().owns_key("thrusts"));
  EXPECT_TRUE(io::open_loop_method().owns_key("schedule"));
  EXPECT_FALSE(io::open_loop_method().owns_key("kmax"));
  for (const auto method : io::kControllerMethods) {
    for (const auto& shared : io::fields::kController) EXPECT_FALSE(method().owns_key(shared.name));
  }
}

}  // namespace
}  // namespace hexmpc::test
