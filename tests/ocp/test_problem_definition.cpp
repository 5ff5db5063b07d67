// The performance index (21), references (22), constraint (19) and the working-rotor layout.
#include <gtest/gtest.h>

#include <cmath>

#include "model/attitude.hpp"
#include "model/errors.hpp"
#include "ocp/problem.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::ocp {
namespace {

using model::Airframe;
using model::QuaternionModel;

TEST(OcpYawRateReference, FollowsTheSigmoidOfEquation22) {
  References r;
  r.x_ref[8] = 0.5;
  EXPECT_DOUBLE_EQ(r.at(7.0).x_ref[8], 0.5);  // disabled: the constant x_ref9
  r.yaw_rate.enabled = true;
  r.yaw_rate.w3bar = -11.2;
  EXPECT_DOUBLE_EQ(r.at(2.0).x_ref[8], -5.6);
  EXPECT_NEAR(r.at(0.0).x_ref[8], -11.2 / (1 + std::exp(2.0)), 1e-15);
  EXPECT_NEAR(r.at(30.0).x_ref[8], -11.2, 1e-9);
}

TEST(OcpDecisionLayout, StoppedRotorsLeaveTheStage) {
  const DecisionLayout layout(model::RotorFailure::paper_case(6));  // rotors 1, 3, 6 stopped
  ASSERT_EQ(layout.working_count(), 3);
  EXPECT_EQ(layout.stage_dimension(), 9);
  EXPECT_EQ(layout.rotor_index(0), 1);
  EXPECT_EQ(layout.rotor_index(1), 3);
  EXPECT_EQ(layout.rotor_index(2), 4);
  Eigen::VectorXd s(9);
  s << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  EXPECT_EQ(layout.thrusts(s), (Thrusts() << 0, 1, 0, 2, 3, 0).finished());
  EXPECT_EQ(layout.dummy_inputs(s), (Thrusts() << 0, 4, 0, 5, 6, 0).finished());
  EXPECT_EQ(layout.multipliers(s), (Thrusts() << 0, 7, 0, 8, 9, 0).finished());
}

TEST(OcpThrustBounds, ConstraintIsZeroExactlyOnTheCircleOfEquation19) {
  const ThrustBounds b(0.1046, 6.0);
  EXPECT_NEAR(b.constraint(0.1046, 0.0), 0.0, 1e-14);
  EXPECT_NEAR(b.constraint(6.0, 0.0), 0.0, 1e-14);
  EXPECT_NEAR(b.constraint(b.center(), b.radius()), 0.0, 1e-14);
  EXPECT_GT(b.constraint(6.1, 0.0), 0.0);
  EXPECT_THROW(ThrustBounds b2(6.0, 6.0), ParameterError);
}

TEST(OcpQuaternionProblem, StageCostIsEquation21) {
  const Airframe a;
  CostWeights w = test::paper_case1_weights();
  w.state[9] = 2.0;  // also weigh q_e0
  w.state[12] = 3.0;
  References r = test::paper_case1_references(a);
  r.q_ref = Vec4(0.9, 0.1, -0.2, 0.3).normalized();
  r.x_ref << 1, 2, 3, 0, 0, 0, 0, 0, 0.5;
  const Problem<QuaternionModel> P(QuaternionModel{a}, ThrustBounds{a}, model::RotorFailure::paper_case(1), w, r);
  const QuaternionModel::State x = test::paper_initial_state();
  Eigen::VectorXd stage(15);
  stage << 1, 2, 3, 4, 5, 0.5, 0.6, 0.7, 0.8, 0.9, 0, 0, 0, 0, 0;
  const Thrusts u = P.layout().thrusts(stage), ud = P.layout().dummy_inputs(stage);

  const Vec4 qe = model::quaternion_error(r.q_ref, x.segment<4>(9));
  double expected = 0;
  for (int i = 0; i < 9; ++i) expected += w.state[i] * std::pow(x[i] - r.x_ref[i], 2);
  for (int i = 0; i < 4; ++i) expected += w.state[9 + i] * std::pow(qe[i] - (i == 0 ? 1.0 : 0.0), 2);
  const double terminal = expected;
  for (int i = 0; i < 6; ++i) expected += w.input[i] * std::pow(u[i] - r.u_ref[i], 2) - w.dummy[i] * ud[i];
  const StageReference p = P.parameter(0.0);
  EXPECT_NEAR(P.stage_cost(x, stage, p), expected, 1e-12);
  EXPECT_NEAR(P.terminal_cost(x, p), terminal, 1e-12);  // terminal weights default to the stage weights
}

TEST(OcpQuaternionProblem, RejectsInvalidWeights) {
  const Airframe a;
  CostWeights w = test::paper_case1_weights();
  w.state[2] = -1.0;
  try {
    const Problem<QuaternionModel> P(QuaternionModel{a}, ThrustBounds{a}, model::RotorFailure::paper_case(1), w,
                                     test::paper_case1_references(a));
    FAIL() << "no ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "/state/2");
  }
}

TEST(OcpQuaternionProblem, InitialGuessLiesOnTheConstraintInsideTheBounds) {
  const Airframe a;
  const auto P = test::paper_case1_problem(a);
  const StageVector g = P.initial_stage_guess();
  ASSERT_EQ(g.size(), 15);
  Eigen::VectorXd c(5);
  P.constraints(g, c);
  EXPECT_LT(c.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(g.segment(5, 5).minCoeff(), 0.0);  // u' > 0, the side the penalty -r' u' prefers
  EXPECT_GT(g[2], a.u_min());                   // u_ref3 = 0 of Table 1 moved inside the bounds
}

}  // namespace
}  // namespace hexmpc::ocp
