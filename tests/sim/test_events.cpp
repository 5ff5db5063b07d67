// In-flight events (Sec. 5): a rotor that stops at a given time, and a controller switch.
#include <gtest/gtest.h>

#include "sim/actuators.hpp"
#include "sim/closed_loop.hpp"
#include "sim/switching_controller.hpp"
#include "support/memory_trace.hpp"

namespace hexmpc::sim {
namespace {

TEST(Actuators, AFailureInFlightStopsTheRotorFromItsTimeOn) {
  Actuators act(model::RotorFailure::stopped({6}), 0.1046, 6.0, StoppedThrust::u_min, 0.0, 5.0);
  const Thrusts cmd = Thrusts::Constant(3.0);
  EXPECT_DOUBLE_EQ(act.apply(4.9985, cmd)[5], 3.0);  // still working
  EXPECT_FALSE(act.failed(4.9985));
  // 5.0 reached as 3334 * 1.5 ms = 5.001 or as a rounded k * dt just below 5: both count.
  EXPECT_TRUE(act.failed(5.0 - 1e-12));
  EXPECT_DOUBLE_EQ(act.apply(5.0 - 1e-12, cmd)[5], 0.1046);  // held at u_min (Sec. 5.1)
  EXPECT_DOUBLE_EQ(act.apply(7.0, cmd)[5], 0.1046);
  EXPECT_DOUBLE_EQ(act.apply(7.0, cmd)[4], 3.0);  // the others keep working
  Actuators zero(model::RotorFailure::stopped({6}), 0.1046, 6.0, StoppedThrust::zero, 0.0, 5.0);
  EXPECT_DOUBLE_EQ(zero.apply(5.5, cmd)[5], 0.0);
}

TEST(Actuators, EventsActFromTheirTimesEachAsItsKindSays) {
  // Rotor 6 stops at 1 s, rotor 3 keeps 60% of its command from 2 s, rotor 1 is stuck at 1.5 N
  // from 2 s: sequential and simultaneous events.
  Actuators act({{1.0, {6}, FailureKind::stop, 0.0, 0.0},
                 {2.0, {3}, FailureKind::efficiency, 0.6, 0.0},
                 {2.0, {1}, FailureKind::stuck, 0.0, 1.5}},
                0.1, 6.0, StoppedThrust::zero);
  const Thrusts cmd = Thrusts::Constant(3.0);
  EXPECT_FALSE(act.failed(0.999));
  EXPECT_EQ(act.apply(0.999, cmd), cmd);
  EXPECT_TRUE(act.failed(1.0));
  Thrusts u = act.apply(1.0, cmd);
  EXPECT_EQ(u[5], 0.0);
  EXPECT_EQ(u[2], 3.0);
  u = act.apply(2.0 - 1e-12, cmd);
  EXPECT_DOUBLE_EQ(u[2], 0.6 * 3.0);
  EXPECT_EQ(u[0], 1.5);
  EXPECT_EQ(u[1], 3.0);
  // A rotor that lost efficiency is clipped first (its command is what saturates), then scaled.
  Thrusts high = cmd;
  high[2] = 9.0;
  EXPECT_DOUBLE_EQ(act.apply(3.0, high)[2], 0.6 * 6.0);
  EXPECT_EQ(act.saturation().max_violation_rotor, 3);
  // What a controller told of the failure is designed for: the stopped rotors and the stuck one
  // (its thrust is no input the controller has), not the one that lost efficiency.
  EXPECT_EQ(act.failure().stopped_rotors(), std::vector<int>({1, 6}));
  EXPECT_EQ(stopped_by({{0.0, {2}, FailureKind::efficiency, 0.0, 0.0}, {1.0, {4}, FailureKind::stop, 0, 0}})
                .stopped_rotors(),
            std::vector<int>({2, 4}));
}

TEST(RotorConditions, TheEventsReachedByATimeAsAControllerSeesThem) {
  // The reading the oracle and the summary's judgement of an isolation share: rotor 6 stops at 1 s,
  // rotor 3 keeps 60% from 2 s, rotor 1 is stuck from 3 s (efficiency 0: no input a controller has).
  const std::vector<FailureEvent> events{{1.0, {6}, FailureKind::stop, 0.0, 0.0},
                                         {2.0, {3}, FailureKind::efficiency, 0.6, 0.0},
                                         {3.0, {1}, FailureKind::stuck, 0.0, 1.5}};
  const RotorConditions none = rotor_conditions_at(events, 0.999);
  EXPECT_EQ(none.events_reached, 0u);
  EXPECT_LT(none.last_event_t, 0.0);
  EXPECT_EQ(none.stopped().working_count(), 6);
  // At the first sample at or after an event's time, within the rounding of k * dt.
  EXPECT_EQ(rotor_conditions_at(events, 1.0 - 1e-12).stopped().stopped_rotors(), std::vector<int>({6}));
  const RotorConditions two = rotor_conditions_at(events, 2.5);
  EXPECT_EQ(two.efficiency, (std::array<double, 6>{1, 1, 0.6, 1, 1, 0}));
  EXPECT_EQ(two.last_event_t, 2.0);
  EXPECT_EQ(two.stopped().stopped_rotors(), std::vector<int>({6}));
  // Advanced step by step it ends where the whole list does, and stopped_by is its end.
  RotorConditions c;
  for (double t : {0.5, 1.0, 1.7, 2.0, 2.9, 3.0, 4.0}) c.advance(events, t);
  EXPECT_EQ(c.events_reached, 3u);
  EXPECT_EQ(c.efficiency, (std::array<double, 6>{0, 1, 0.6, 1, 1, 0}));
  EXPECT_EQ(c.stopped().stopped_rotors(), std::vector<int>({1, 6}));
  EXPECT_EQ(stopped_by(events).stopped_rotors(), c.stopped().stopped_rotors());
}

TEST(Actuators, OneStopEventIsTheFailureOfOneSet) {
  // The /failure form and the event it becomes give the same thrusts at every sample.
  Actuators set(model::RotorFailure::stopped({2, 6}), 0.1, 6.0, StoppedThrust::u_min, 0.0, 0.5);
  Actuators event({{0.5, {2, 6}, FailureKind::stop, 0.0, 0.0}}, 0.1, 6.0, StoppedThrust::u_min);
  for (double t : {0.0, 0.4999999999, 0.5, 0.7}) {
    const Thrusts cmd = Thrusts::Constant(2.0 + t);
    EXPECT_EQ(set.apply(t, cmd), event.apply(t, cmd)) << t;
  }
}

// A controller that commands a constant and logs a fixed column.
struct Constant final : Controller {
  Thrusts u;
  double tag;
  std::vector<double> calls;
  Constant(double thrust, double tag) : u(Thrusts::Constant(thrust)), tag(tag) {}
  std::string name() const override { return "c" + std::to_string(static_cast<int>(tag)); }
  ControlOutput control(double t, const State&) override {
    calls.push_back(t);
    return {u, ControllerStatus::ok, {}};
  }
  TraceSchema trace_columns() const override { return {{"tag", "", "controller"}}; }
  void trace_values(RowCursor& out) const override { out.put(tag); }
};

using test::MemoryTrace;

TEST(SwitchingController, TheSecondTakesOverAtTheFirstSampleAtOrAfterTheSwitch) {
  const model::Airframe a;
  auto first = std::make_unique<Constant>(a.hover_thrust_six(), 1);
  auto second = std::make_unique<Constant>(a.hover_thrust_six() + 0.1, 2);
  Constant* f = first.get();
  Constant* g = second.get();
  SwitchingController sw(std::move(first), std::move(second), 0.0100);
  Actuators act(model::RotorFailure{}, a.u_min(), a.u_max(), StoppedThrust::zero);
  ClosedLoopSettings cl;
  cl.duration = 0.015;
  cl.dt = 1.5e-3;
  Controller::State x0 = Controller::State::Zero();
  x0[9] = 1;
  MemoryTrace trace;
  ASSERT_EQ(run_closed_loop(a, act, sw, x0, cl, {}, &trace).outcome.status, RunStatus::completed);
  ASSERT_EQ(trace.columns.back(), "controller");
  ASSERT_EQ(trace.columns[trace.columns.size() - 2], "tag");
  // Samples 0, 1.5, ..., 9 ms fly the first; 10.5 ms (the first >= 10 ms) on, the second.
  EXPECT_EQ(f->calls.size(), 7u);
  EXPECT_EQ(g->calls.size(), 4u);
  EXPECT_NEAR(g->calls.front(), 0.0105, 1e-15);
  EXPECT_TRUE(sw.switched());
  EXPECT_NEAR(sw.switched_at(), 0.0105, 1e-15);
  for (const auto& row : trace.rows) {
    const bool after = row[0] > 0.01;
    EXPECT_EQ(row.back(), after ? 1.0 : 0.0);
    EXPECT_EQ(row[row.size() - 2], after ? 2.0 : 1.0);
    EXPECT_DOUBLE_EQ(row[23], after ? a.hover_thrust_six() + 0.1 : a.hover_thrust_six());  // u1_cmd
  }
  EXPECT_DOUBLE_EQ(sw.command_before_switch()[0], a.hover_thrust_six());
  EXPECT_DOUBLE_EQ(sw.command_at_switch()[0], a.hover_thrust_six() + 0.1);
}

TEST(WindowMetrics, MeasureDropTiltAndFirstCrossingsInsideTheWindowOnly) {
  WindowMetrics::Spec spec;
  spec.t_from = 1.0;
  spec.t_to = 2.0;
  spec.altitude_drop_limit = 0.5;
  spec.tilt_limit_deg = 60;
  WindowMetrics w(spec);
  Controller::State x = Controller::State::Zero();
  x[9] = 1;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.01;
    x[2] = t <= 1.0 ? 0.0 : -(t - 1.0);  // falls at 1 m/s from t = 1
    x[0] = t;                            // drifts in x
    w.add(t, x);
  }
  EXPECT_TRUE(w.complete(0.01));
  EXPECT_DOUBLE_EQ(w.start_altitude, 0.0);
  EXPECT_NEAR(w.max_altitude_drop, 1.0, 1e-12);  // at t = 2, the window's end
  EXPECT_NEAR(w.altitude_drop_exceeded_t, 1.51, 1e-12);
  EXPECT_TRUE(std::isnan(w.tilt_exceeded_t));
  EXPECT_NEAR(w.max_horizontal_error, 2.0, 1e-12);
}

TEST(WindowMetrics, AWindowEndingBetweenSamplesIsCompleteAndAnEarlyEndIsNot) {
  WindowMetrics::Spec spec;
  spec.t_from = 5.1;
  spec.t_to = 15.1;  // between samples of the 1.5 ms grid: the last one inside is 15.099
  WindowMetrics full(spec), cut(spec);
  Controller::State x = Controller::State::Zero();
  x[9] = 1;
  for (long k = 0; k <= 12000; ++k) {
    const double t = static_cast<double>(k) * 1.5e-3;
    full.add(t, x);
    if (t < 15.0) cut.add(t, x);
  }
  EXPECT_NEAR(full.t_last, 15.099, 1e-9);
  EXPECT_TRUE(full.complete(1.5e-3));
  EXPECT_FALSE(cut.complete(1.5e-3));
}

}  // namespace
}  // namespace hexmpc::sim
