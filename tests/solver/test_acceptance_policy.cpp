// The acceptance policy of a C/GMRES update (solver/acceptance_policy.hpp): its verdict on the
// residual an update starts from, in the order the update applies them, and the step it takes.
#include <gtest/gtest.h>

#include <limits>

#include "solver/acceptance_policy.hpp"

namespace hexmpc::solver {
namespace {

using Verdict = AcceptancePolicy::Verdict;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(AcceptancePolicy, ThePapersMethodOnlyStopsAtNonFiniteOrTheResidualLimit) {
  const SolverSettings s;  // restart, safeguard and step limit off
  const AcceptancePolicy policy(s);
  EXPECT_EQ(policy.judge(0.0), Verdict::proceed);
  EXPECT_EQ(policy.judge(s.residual_limit), Verdict::proceed);
  EXPECT_EQ(policy.judge(2.0 * s.residual_limit), Verdict::over_limit);
  EXPECT_EQ(policy.judge(kNaN), Verdict::non_finite);
  EXPECT_EQ(policy.judge(kInf), Verdict::non_finite);
}

TEST(AcceptancePolicy, TheRestartComesFirstAndTakesNonFiniteResiduals) {
  SolverSettings s;
  s.restart_threshold = 100.0;
  s.residual_limit = 1e3;
  s.safeguard_corrections = 2;
  s.safeguard_threshold = 1.0;
  const AcceptancePolicy policy(s);
  EXPECT_EQ(policy.judge(0.5), Verdict::proceed);
  EXPECT_EQ(policy.judge(50.0), Verdict::correct_first);
  EXPECT_EQ(policy.judge(100.0), Verdict::correct_first);  // restart only above the threshold
  EXPECT_EQ(policy.judge(150.0), Verdict::restart);
  EXPECT_EQ(policy.judge(5e3), Verdict::restart);  // before the residual limit
  EXPECT_EQ(policy.judge(kNaN), Verdict::restart);
  EXPECT_EQ(policy.judge(kInf), Verdict::restart);
}

TEST(AcceptancePolicy, TheSafeguardFiresAboveItsThresholdBelowTheLimit) {
  SolverSettings s;
  s.safeguard_corrections = 3;
  s.safeguard_threshold = 2.0;
  const AcceptancePolicy policy(s);
  EXPECT_EQ(policy.safeguard_corrections(), 3);
  EXPECT_EQ(policy.safeguard_threshold(), 2.0);
  EXPECT_EQ(policy.judge(2.0), Verdict::proceed);
  EXPECT_EQ(policy.judge(2.5), Verdict::correct_first);
  EXPECT_EQ(policy.judge(2.0 * s.residual_limit), Verdict::over_limit);
  s.safeguard_corrections = 0;  // off: the threshold alone does nothing
  EXPECT_EQ(AcceptancePolicy(s).judge(2.5), Verdict::proceed);
}

TEST(AcceptancePolicy, TheStepLimitScalesTheLargestEntryDownToIt) {
  SolverSettings s;
  s.dt = 0.001;
  Eigen::VectorXd U_dot(3);
  U_dot << 100.0, -800.0, 5.0;  // dt U_dot: max |.| = 0.8
  bool limited = false;
  EXPECT_EQ(AcceptancePolicy(s).step_scale(U_dot, limited), s.dt);  // off
  EXPECT_FALSE(limited);
  s.step_limit = 1.0;
  EXPECT_EQ(AcceptancePolicy(s).step_scale(U_dot, limited), s.dt);  // within it
  EXPECT_FALSE(limited);
  s.step_limit = 0.5;
  const double scale = AcceptancePolicy(s).step_scale(U_dot, limited);
  EXPECT_TRUE(limited);
  EXPECT_NEAR((scale * U_dot).lpNorm<Eigen::Infinity>(), 0.5, 1e-15);
}

}  // namespace
}  // namespace hexmpc::solver
