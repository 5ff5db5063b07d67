#include <gtest/gtest.h>

#include <random>

#include "solver/gmres.hpp"

namespace hexmpc::solver {
namespace {

Eigen::MatrixXd well_conditioned(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = u(rng) / n;
  A.diagonal().array() += 2.0;  // nonsymmetric, eigenvalues near 2
  return A;
}

Eigen::VectorXd random_vector(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(Gmres, SolvesAWellConditionedSystemWithKmaxEqualToN) {
  std::mt19937 rng(7);
  for (int n : {1, 5, 20, 60}) {
    const Eigen::MatrixXd A = well_conditioned(n, rng);
    const Eigen::VectorXd b = random_vector(n, rng);
    MatrixFreeGmres gmres(n, n);
    Eigen::VectorXd x = random_vector(n, rng);  // any initial guess
    const auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
      out = A * v;
    };
    const GmresResult r = gmres.solve(product, b, x);
    const Eigen::VectorXd exact = A.partialPivLu().solve(b);
    EXPECT_LT((x - exact).norm(), 1e-10 * exact.norm()) << "n = " << n;
    EXPECT_LT(r.residual_norm, 1e-10 * b.norm()) << "n = " << n;
    EXPECT_NEAR(r.residual_norm, (b - A * x).norm(), 1e-10) << "n = " << n;
  }
}

TEST(Gmres, FewIterationsReduceTheResidualAndReportItExactly) {
  std::mt19937 rng(8);
  const int n = 100;
  const Eigen::MatrixXd A = well_conditioned(n, rng);
  const Eigen::VectorXd b = random_vector(n, rng);
  const auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    out = A * v;
  };
  double previous = b.norm();
  for (int kmax : {1, 2, 5, 10}) {
    MatrixFreeGmres gmres(n, kmax);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const GmresResult r = gmres.solve(product, b, x);
    EXPECT_EQ(r.iterations, kmax);
    EXPECT_NEAR(r.initial_residual_norm, b.norm(), 1e-12);
    EXPECT_NEAR(r.residual_norm, (b - A * x).norm(), 1e-10);  // the Givens recurrence is exact
    EXPECT_LT(r.residual_norm, previous);
    previous = r.residual_norm;
  }
}

TEST(Gmres, StopsAtAnExactInitialGuess) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4) * 3.0;
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(4);
  Eigen::VectorXd x = b / 3.0;
  MatrixFreeGmres gmres(4, 3);
  const auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    out = A * v;
  };
  const GmresResult r = gmres.solve(product, b, x);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT((x - b / 3.0).norm(), 1e-15);
}

// The relative tolerance stops GMRES at the first iteration whose residual is at most tol ||r0||:
// the same iterate as a fixed count of that many iterations, and one iteration fewer is above it.
TEST(Gmres, RelativeToleranceStopsAtTheFirstIterateBelowIt) {
  std::mt19937 rng(9);
  const int n = 80, kmax = 40;
  const Eigen::MatrixXd A = well_conditioned(n, rng);
  const Eigen::VectorXd b = random_vector(n, rng);
  const auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    out = A * v;
  };
  for (double tolerance : {1e-1, 1e-3, 1e-6}) {
    MatrixFreeGmres gmres(n, kmax, false, tolerance);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const GmresResult r = gmres.solve(product, b, x);
    ASSERT_TRUE(r.reached_tolerance) << tolerance;
    ASSERT_LT(r.iterations, kmax) << tolerance;
    ASSERT_GE(r.iterations, 1) << tolerance;
    EXPECT_LE((b - A * x).norm(), tolerance * b.norm() * (1.0 + 1e-9)) << tolerance;
    EXPECT_NEAR(r.residual_norm, (b - A * x).norm(), 1e-10);
    // One iteration fewer (a fixed count) stays above the tolerance; as many gives the same x.
    MatrixFreeGmres fixed_fewer(n, r.iterations > 1 ? r.iterations - 1 : 1);
    Eigen::VectorXd x_fewer = Eigen::VectorXd::Zero(n);
    const GmresResult fewer = fixed_fewer.solve(product, b, x_fewer);
    if (r.iterations > 1) {
      EXPECT_GT(fewer.residual_norm, tolerance * b.norm()) << tolerance;
    }
    MatrixFreeGmres fixed_same(n, r.iterations);
    Eigen::VectorXd x_same = Eigen::VectorXd::Zero(n);
    fixed_same.solve(product, b, x_same);
    EXPECT_EQ((x - x_same).norm(), 0.0) << tolerance;
  }
}

// Tolerance 0 is the paper's fixed count: kmax iterations, never reported as reached.
TEST(Gmres, ZeroToleranceRunsKmaxIterations) {
  std::mt19937 rng(10);
  const int n = 30;
  const Eigen::MatrixXd A = well_conditioned(n, rng);
  const Eigen::VectorXd b = random_vector(n, rng);
  const auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    out = A * v;
  };
  MatrixFreeGmres with_zero(n, 7, false, 0.0), without(n, 7);
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(n), x2 = Eigen::VectorXd::Zero(n);
  const GmresResult r1 = with_zero.solve(product, b, x1);
  without.solve(product, b, x2);
  EXPECT_EQ(r1.iterations, 7);
  EXPECT_FALSE(r1.reached_tolerance);
  EXPECT_EQ((x1 - x2).norm(), 0.0);
}

}  // namespace
}  // namespace hexmpc::solver
