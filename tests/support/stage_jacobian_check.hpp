#pragma once
// The stage Jacobian dF_i/dU_i (Problem::optimality_stage_jacobian) against central finite
// differences of the stage residual F_i (Problem::optimality_stage), row by row: one check shared
// by every bound formulation's test.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "ocp/problem.hpp"
#include "support/finite_difference.hpp"

namespace hexmpc::test {

/// For each row k of J: relative_error(J.row(k), d F[k] / d stage) < tolerance, with "sample n"
/// in the failure message.
template <class Problem, class State>
void expect_stage_jacobian_matches_finite_differences(const Problem& P, const State& x, const State& lambda,
                                                      const Eigen::VectorXd& stage, const ocp::StageReference& p,
                                                      double tolerance, int sample) {
  const int m = P.stage_dimension();
  ocp::StageMatrix J;
  P.optimality_stage_jacobian(stage, J);
  for (int k = 0; k < m; ++k) {
    const Eigen::VectorXd fd = central_gradient_n(
        [&](const Eigen::VectorXd& s) {
          Eigen::VectorXd F(m);
          P.optimality_stage(x, lambda, s, p, F);
          return F[k];
        },
        stage);
    EXPECT_LT(relative_error(Eigen::VectorXd(J.row(k).transpose()), fd), tolerance) << "sample " << sample;
  }
}

}  // namespace hexmpc::test
