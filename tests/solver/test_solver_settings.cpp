#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/errors.hpp"
#include "solver/solver_settings.hpp"

namespace hexmpc::solver {
namespace {

std::string rejected_field(const SolverSettings& s, int dim = 750) {
  try {
    validate(s, dim);
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

TEST(CgmresSettings, DefaultsAreTable5AndValid) {
  const SolverSettings s;
  EXPECT_EQ(s.N, 50);
  EXPECT_EQ(s.kmax, 5);
  EXPECT_DOUBLE_EQ(s.Tf, 1.0);
  EXPECT_DOUBLE_EQ(s.alpha, 0.5);
  EXPECT_DOUBLE_EQ(s.zeta, 1000.0);
  EXPECT_DOUBLE_EQ(s.dt, 0.001);
  EXPECT_EQ(rejected_field(s), "");
}

TEST(CgmresSettings, ValidationNamesTheField) {
  SolverSettings s;
  s.N = 0;
  EXPECT_EQ(rejected_field(s), "/N");
  s = {};
  s.kmax = 0;
  EXPECT_EQ(rejected_field(s), "/kmax");
  s = {};
  s.kmax = 751;
  EXPECT_EQ(rejected_field(s, 750), "/kmax");
  s = {};
  s.Tf = 0;
  EXPECT_EQ(rejected_field(s), "/Tf");
  s = {};
  s.dt = -1e-3;
  EXPECT_EQ(rejected_field(s), "/dt");
  s = {};
  s.fd_step = 0;
  EXPECT_EQ(rejected_field(s), "/fd_step");
  s = {};
  s.zeta = std::nan("");
  EXPECT_EQ(rejected_field(s), "/zeta");
  s = {};
  s.alpha = 0;
  EXPECT_EQ(rejected_field(s), "/alpha");
  s = {};
  s.residual_limit = 0;
  EXPECT_EQ(rejected_field(s), "/residual_limit");
  for (double tolerance : {-0.1, 1.0, 2.0, std::nan("")}) {
    s = {};
    s.gmres_tolerance = tolerance;
    EXPECT_EQ(rejected_field(s), "/gmres_tolerance") << tolerance;
  }
  s = {};
  s.gmres_tolerance = 0.01;
  EXPECT_EQ(rejected_field(s), "") << "a tolerance in (0, 1) is valid";
  s = {};
  s.newton_max_iterations = 0;
  EXPECT_EQ(rejected_field(s), "/newton_max_iterations");
}

}  // namespace
}  // namespace hexmpc::solver
