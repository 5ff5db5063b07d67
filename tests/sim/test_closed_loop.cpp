#include <gtest/gtest.h>

#include "sim/closed_loop.hpp"
#include "sim/open_loop.hpp"
#include "support/memory_trace.hpp"

namespace hexmpc::sim {
namespace {

using test::MemoryTrace;

Controller::State level() {
  Controller::State x = Controller::State::Zero();
  x[9] = 1;
  return x;
}

TEST(Actuators, SaturateWorkingRotorsAndStopFailedOnes) {
  Actuators act(model::RotorFailure::paper_case(1), 0.1046, 6.0, StoppedThrust::zero, 1.0);
  Thrusts cmd;
  cmd << 7.0, 0.0, 3.0, 3.0, 3.0, 4.0;
  const Thrusts u = act.apply(0.5, cmd);
  EXPECT_DOUBLE_EQ(u[0], 6.0);
  EXPECT_DOUBLE_EQ(u[1], 0.1046);
  EXPECT_DOUBLE_EQ(u[2], 3.0);
  EXPECT_DOUBLE_EQ(u[5], 0.0);  // rotor 6 stopped
  EXPECT_EQ(act.saturation().saturated_samples, 1);
  EXPECT_DOUBLE_EQ(act.saturation().max_violation, 1.0);
  EXPECT_EQ(act.saturation().max_violation_rotor, 1);
  EXPECT_DOUBLE_EQ(act.saturation().max_violation_after_settle, 0.0);  // t = 0.5 < 1
  cmd[0] = 6.2;
  act.apply(1.5, cmd);
  EXPECT_NEAR(act.saturation().max_violation_after_settle, 0.2, 1e-12);
  Actuators held(model::RotorFailure::paper_case(1), 0.1046, 6.0, StoppedThrust::u_min);
  EXPECT_DOUBLE_EQ(held.apply(0, cmd)[5], 0.1046);
}

TEST(ClosedLoop, LogsRowsWithZeroOrderHoldSemantics) {
  const model::Airframe a;
  ThrustSchedule s;
  s.t = {0.0, 0.0105};
  s.u = {Thrusts::Constant(a.hover_thrust_six()), Thrusts::Constant(a.hover_thrust_six() + 0.5)};
  ScheduledThrusts c(s);
  Actuators act(model::RotorFailure{}, a.u_min(), a.u_max(), StoppedThrust::zero);
  ClosedLoopSettings cl;
  cl.duration = 0.02;
  MemoryTrace trace;
  const RunRecord r = run_closed_loop(a, act, c, level(), cl, {}, &trace);
  EXPECT_EQ(r.outcome.status, RunStatus::completed);
  ASSERT_EQ(trace.rows.size(), 21u);
  EXPECT_EQ(trace.columns.size(), 29u);
  EXPECT_EQ(trace.columns[17], "u1");
  EXPECT_EQ(trace.columns[23], "u1_cmd");
  // Row k's thrusts act over [t_k, t_k+1): the state at row 11 (t = 0.011) still hovers exactly,
  // the new thrust shows from the row of t = 0.011 on (first sample with t >= 0.0105).
  EXPECT_NEAR(trace.rows[10][17], a.hover_thrust_six(), 1e-15);
  EXPECT_NEAR(trace.rows[11][17], a.hover_thrust_six() + 0.5, 1e-15);
  EXPECT_NEAR(trace.rows[11][3], 0.0, 1e-12);  // z at t = 0.011
  EXPECT_GT(trace.rows[12][6], 0.0);           // vz after one sample of extra thrust
  EXPECT_DOUBLE_EQ(trace.rows.back()[0], 0.02);
}

struct NanController final : Controller {
  std::string name() const override { return "nan"; }
  ControlOutput control(double t, const State&) override {
    ControlOutput o;
    o.thrusts.setConstant(2.6);
    if (t > 0.0045) o.thrusts[2] = std::numeric_limits<double>::quiet_NaN();
    return o;
  }
};

TEST(ClosedLoop, NonFiniteCommandEndsTheRunAsDiverged) {
  const model::Airframe a;
  NanController c;
  Actuators act(model::RotorFailure{}, a.u_min(), a.u_max(), StoppedThrust::zero);
  ClosedLoopSettings cl;
  cl.duration = 1.0;
  MemoryTrace trace;
  const RunRecord r = run_closed_loop(a, act, c, level(), cl, {}, &trace);
  EXPECT_EQ(r.outcome.status, RunStatus::diverged);
  EXPECT_EQ(r.outcome.step, 5);
  EXPECT_NEAR(r.outcome.t, 0.005, 1e-15);
  EXPECT_NE(r.outcome.message.find("u3_cmd"), std::string::npos) << r.outcome.message;
  EXPECT_EQ(trace.rows.size(), 6u);
  EXPECT_TRUE(r.final_state.allFinite());
}

TEST(ClosedLoop, InterruptStopsAfterTheCurrentSample) {
  const model::Airframe a;
  ConstantThrusts c(Thrusts::Constant(a.hover_thrust_six()));
  Actuators act(model::RotorFailure{}, a.u_min(), a.u_max(), StoppedThrust::zero);
  std::atomic<bool> stop{true};
  const RunRecord r = run_closed_loop(a, act, c, level(), {}, {}, nullptr, &stop);
  EXPECT_EQ(r.outcome.status, RunStatus::interrupted);
  EXPECT_EQ(r.outcome.step, 0);
}

TEST(FlightMetrics, FinalWindowFigures) {
  FlightMetrics m;
  m.reset({Vec3(0, 0, 0), 2.0}, 10.0);
  Controller::State x = level();
  for (int k = 0; k <= 100; ++k) {
    x[0] = 0.01 * k;  // moves along x at 0.1 m/s
    x[2] = -0.5;
    m.add(0.1 * k, x);
  }
  EXPECT_TRUE(m.window_reached());
  EXPECT_NEAR(m.window_max_horizontal_error, 1.0, 1e-12);
  EXPECT_NEAR(m.window_max_vertical_error, 0.5, 1e-12);
  EXPECT_NEAR(m.window_mean_drift, 0.1, 1e-9);
  EXPECT_NEAR(m.min_altitude, -0.5, 1e-15);
}

}  // namespace
}  // namespace hexmpc::sim
