// The wrench detector (issue 27) on an open-loop hover: it stays quiet on healthy flight, isolates
// each single rotor that stops within a few tens of milliseconds, estimates a partial loss, adds a
// second failure to the first, and a controller that reconfigures flies what it isolated.
#include <gtest/gtest.h>

#include <algorithm>

#include "model/errors.hpp"
#include "sim/closed_loop.hpp"
#include "sim/reconfiguring_controller.hpp"
#include "sim/wrench_detector.hpp"
#include "support/memory_trace.hpp"

namespace hexmpc::sim {
namespace {

struct Hover final : Controller {
  Thrusts u;
  double tag = 0.0;
  explicit Hover(const Thrusts& thrusts, double tag = 0.0) : u(thrusts), tag(tag) {}
  std::string name() const override { return "hover" + std::to_string(static_cast<int>(tag)); }
  ControlOutput control(double, const State&) override { return {u, ControllerStatus::ok, {}}; }
  TraceSchema trace_columns() const override { return {{"tag", "", "controller"}}; }
  void trace_values(RowCursor& out) const override { out.put(tag); }
};

ClosedLoopSettings loop(double duration) {
  ClosedLoopSettings cl;
  cl.duration = duration;
  cl.dt = 1e-3;
  cl.sensors.ideal = false;  // every channel at every control sample, no noise
  cl.sensors.has_accelerometer = true;
  return cl;
}

Controller::State level() {
  Controller::State x0 = Controller::State::Zero();
  x0[9] = 1;
  return x0;
}

struct Flight {
  RunRecord record;
  std::vector<Isolation> isolations;
  std::vector<Alarm> alarms;
  double max_statistic = 0.0;
  std::size_t reconfigurations = 0;
  test::MemoryTrace trace;
};

Flight fly(const std::vector<FailureEvent>& events, double duration,
           const WrenchDetectorSettings& settings = {}, ReconfiguringController::Builder build = nullptr,
           double sensor_delay = 0.0, double rotor_lag = 0.0) {
  const model::Airframe a;
  Actuators act(events, a.u_min(), a.u_max(), StoppedThrust::zero);
  auto detector = std::make_unique<WrenchDetector>(a, settings, 1e-3);
  WrenchDetector* d = detector.get();
  ReconfiguringController c(std::make_unique<Hover>(Thrusts::Constant(a.hover_thrust_six())),
                            std::move(detector), std::move(build));
  Flight f;
  ClosedLoopSettings cl = loop(duration);
  cl.sensors.delay = sensor_delay;
  PlantSettings plant = PlantSettings::ideal(a.parameters());
  plant.rotors.time_constant = rotor_lag;
  f.record = run_closed_loop(plant, act, c, level(), cl, {}, &f.trace);
  f.isolations = d->isolations();
  f.alarms = d->alarms();
  f.max_statistic = d->statistic();
  for (const auto& e : d->figures())
    if (e.name == "max_statistic") f.max_statistic = std::get<double>(e.value);
  f.reconfigurations = c.reconfigurations();
  return f;
}

TEST(WrenchDetector, AHealthyHoverRaisesNoAlarm) {
  const Flight f = fly({}, 1.0);
  ASSERT_EQ(f.record.outcome.status, RunStatus::completed);
  EXPECT_TRUE(f.alarms.empty());
  EXPECT_TRUE(f.isolations.empty());
  EXPECT_LT(f.max_statistic, 1e-6);  // the model is the plant: the residual is rounding
}

TEST(WrenchDetector, EverySingleStopIsIsolatedWithin30Milliseconds) {
  for (int rotor = 1; rotor <= 6; ++rotor) {
    const Flight f = fly({{0.2, {rotor}, FailureKind::stop, 0.0, 0.0}}, 0.3);
    ASSERT_EQ(f.isolations.size(), 1u) << rotor;
    const Isolation& iso = f.isolations[0];
    EXPECT_EQ(iso.stopped.stopped_rotors(), std::vector<int>({rotor})) << rotor;
    EXPECT_GT(iso.t, 0.2) << rotor;
    EXPECT_LE(iso.t - 0.2, 0.030) << rotor;
    for (int i = 1; i <= 6; ++i)
      EXPECT_EQ(iso.efficiency[static_cast<std::size_t>(i - 1)], i == rotor ? 0.0 : 1.0) << rotor;
  }
}

TEST(WrenchDetector, APartialLossIsIsolatedWithItsEfficiency) {
  WrenchDetectorSettings s;
  s.threshold = 2.0;  // a 40% loss of a hover thrust is a statistic of about 4.6
  for (double eta : {0.6, 0.4}) {
    const Flight f = fly({{0.2, {3}, FailureKind::efficiency, eta, 0.0}}, 0.4, s);
    ASSERT_EQ(f.isolations.size(), 1u) << eta;
    EXPECT_EQ(f.isolations[0].stopped.working_count(), 6) << eta;
    EXPECT_NEAR(f.isolations[0].efficiency[2], eta, 0.1) << eta;
    EXPECT_LE(f.isolations[0].t - 0.2, 0.3) << eta;
  }
}

TEST(WrenchDetector, ASecondFailureIsAddedToTheFirst) {
  const Flight f =
      fly({{0.1, {6}, FailureKind::stop, 0.0, 0.0}, {0.2, {3}, FailureKind::stop, 0.0, 0.0}}, 0.3);
  ASSERT_EQ(f.isolations.size(), 2u);
  EXPECT_EQ(f.isolations[0].stopped.stopped_rotors(), std::vector<int>({6}));
  EXPECT_EQ(f.isolations[1].stopped.stopped_rotors(), std::vector<int>({3, 6}));
  EXPECT_GT(f.isolations[1].t, 0.2);
  EXPECT_LE(f.isolations[1].t - 0.2, 0.030);
}

TEST(WrenchDetector, AnOppositePairAtEqualThrustsIsAmbiguousAndReportedAsSuch) {
  // At equal thrusts rotors 1 and 4 (and 3 and 6) give no torque and the same thrust: {3, 5, 6}
  // stopping leaves exactly the wrench of {1, 4, 5}. Open loop, nothing ever tells them apart: the
  // isolation names one, with the other as a runner-up that fits as well; with an ambiguity gap it
  // waits ambiguity_wait before it takes the better fit.
  const std::vector<FailureEvent> events{{0.1, {3, 5, 6}, FailureKind::stop, 0.0, 0.0}};
  WrenchDetectorSettings at_once;
  at_once.ambiguity_gap = 0.0;  // never waits
  const Flight f = fly(events, 0.3, at_once);
  ASSERT_EQ(f.isolations.size(), 1u);
  const Isolation& iso = f.isolations[0];
  const std::vector<std::vector<int>> twins{{1, 4, 5}, {3, 5, 6}};
  ASSERT_NE(std::find(twins.begin(), twins.end(), iso.stopped.stopped_rotors()), twins.end())
      << iso.stopped.describe();
  ASSERT_NE(std::find(twins.begin(), twins.end(), iso.runner_up.stopped_rotors()), twins.end())
      << iso.runner_up.describe();
  EXPECT_NE(iso.runner_up.stopped_rotors(), iso.stopped.stopped_rotors());
  // Both fit to ~1e-4 of the statistic (whose threshold is 5): equal up to the integration.
  EXPECT_LT(iso.residual_left, 1e-3);
  EXPECT_NEAR(iso.runner_up_left, iso.residual_left, 1e-3);
  EXPECT_EQ(iso.ambiguous_for, 0.0);
  WrenchDetectorSettings s;
  s.ambiguity_gap = 1.0;
  s.ambiguity_wait = 0.04;
  const Flight waited = fly(events, 0.3, s);
  ASSERT_EQ(waited.isolations.size(), 1u);
  EXPECT_NEAR(waited.isolations[0].ambiguous_for, 0.04, 1e-9);
  EXPECT_NEAR(waited.isolations[0].t - iso.t, 0.04, 1e-9);
  // A single stop has no such twin: its runner-up fits far worse, and it does not wait.
  const Flight single = fly({{0.1, {2}, FailureKind::stop, 0.0, 0.0}}, 0.3, s);
  ASSERT_EQ(single.isolations.size(), 1u);
  EXPECT_GT(single.isolations[0].runner_up_left - single.isolations[0].residual_left, 1.0);
  EXPECT_EQ(single.isolations[0].ambiguous_for, 0.0);
}

TEST(WrenchDetector, AWrongGuessAmongOppositePairsIsRevisedByWhatTheNextControllerShows) {
  // {2, 5} stops at equal thrusts: {1, 4}, {2, 5} and {3, 6} fit alike through the wait, and the
  // guess is {1, 4}. The controller built for it commands the other four rotors (here: open loop,
  // mg/4 each), so 2 and 5 now miss their commanded thrust, which the twin {2, 5} explains and no
  // third rotor added to {1, 4} does: the guess is revised to {2, 5}. Had the guess been right, the
  // same flight shows no residual and nothing follows.
  const model::Airframe a;
  const auto fly_four = [&](int truth_first) {
    const int truth_second = truth_first + 3;
    return fly({{0.1, {truth_first, truth_second}, FailureKind::stop, 0.0, 0.0}}, 0.4, {},
               [&](const Isolation& iso) {
                 Thrusts u = Thrusts::Zero();
                 const double share = a.mass() * a.gravity() / iso.stopped.working_count();
                 for (int r = 1; r <= 6; ++r)
                   if (iso.stopped.is_working(r)) u[r - 1] = share;
                 return std::make_unique<Hover>(u, static_cast<double>(iso.revises));
               });
  };
  int revised = 0;
  for (int first = 1; first <= 3; ++first) {
    const Flight f = fly_four(first);
    const std::vector<int> truth{first, first + 3};
    ASSERT_GE(f.isolations.size(), 1u) << first;
    const Isolation& guess = f.isolations[0];
    EXPECT_EQ(guess.stopped.working_count(), 4) << first;
    EXPECT_NEAR(guess.ambiguous_for, 0.05, 1e-9) << first;  // waited it out: a guess
    EXPECT_FALSE(guess.revises);
    if (guess.stopped.stopped_rotors() == truth) {
      EXPECT_EQ(f.isolations.size(), 1u) << first;  // right: no residual follows
      continue;
    }
    ++revised;
    ASSERT_EQ(f.isolations.size(), 2u) << first;
    const Isolation& fix = f.isolations[1];
    EXPECT_EQ(fix.stopped.stopped_rotors(), truth) << first;
    EXPECT_TRUE(fix.revises) << first;
    for (int r = 1; r <= 6; ++r) {
      const bool stopped = r == first || r == first + 3;
      EXPECT_EQ(fix.efficiency[static_cast<std::size_t>(r - 1)], stopped ? 0.0 : 1.0) << first << " " << r;
    }
    EXPECT_LE(fix.t - guess.t, 0.03) << first;
    EXPECT_EQ(f.reconfigurations, 2u) << first;
  }
  EXPECT_GE(revised, 1);  // the three pairs tie exactly: at most one guess can be right
  // And a later single failure after a guess is added to it, not taken for a twin.
  const Flight later =
      fly({{0.1, {1, 4}, FailureKind::stop, 0.0, 0.0}, {0.25, {2}, FailureKind::stop, 0.0, 0.0}}, 0.4, {},
          [&](const Isolation& iso) {
            Thrusts u = Thrusts::Zero();
            const double share = a.mass() * a.gravity() / iso.stopped.working_count();
            for (int r = 1; r <= 6; ++r)
              if (iso.stopped.is_working(r)) u[r - 1] = share;
            return std::make_unique<Hover>(u, 0.0);
          });
  ASSERT_GE(later.isolations.size(), 2u);  // (after a revision, when the guess was not {1, 4})
  const Isolation& added = later.isolations.back();
  EXPECT_EQ(added.stopped.stopped_rotors(), std::vector<int>({1, 2, 4}));
  EXPECT_FALSE(added.revises);
  EXPECT_GT(added.t, 0.25);
  EXPECT_LE(added.t - 0.25, 0.03);
  EXPECT_EQ(later.isolations[later.isolations.size() - 2].stopped.stopped_rotors(), std::vector<int>({1, 4}));
}

TEST(ReconfiguringController, TheIsolatedSetsControllerFliesFromTheIsolation) {
  std::vector<model::RotorFailure> built;
  const model::Airframe a;
  const Flight f = fly({{0.1, {2}, FailureKind::stop, 0.0, 0.0}}, 0.2, {}, [&](const Isolation& iso) {
    built.push_back(iso.stopped);
    return std::make_unique<Hover>(Thrusts::Constant(a.hover_thrust_six()), 1.0);
  });
  ASSERT_EQ(built.size(), 1u);
  EXPECT_EQ(built[0].stopped_rotors(), std::vector<int>({2}));
  EXPECT_EQ(f.reconfigurations, 1u);
  const auto& cols = f.trace.columns;
  const auto tag = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "tag") - cols.begin());
  const auto flying =
      static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "controller") - cols.begin());
  ASSERT_LT(flying, cols.size());
  EXPECT_EQ(cols.back(), "det_alarm");
  for (const auto& row : f.trace.rows) {
    const bool after = row[0] >= f.isolations[0].t - 1e-12;
    EXPECT_EQ(row[tag], after ? 1.0 : 0.0) << row[0];
    EXPECT_EQ(row[flying], after ? 1.0 : 0.0) << row[0];
  }
}

TEST(ReconfiguringController, APartialLossLeavesTheFlyingControllerAlone) {
  // A loss of efficiency above stop_below is isolated (reported) but stops no rotor: the
  // controller's model has no efficiency to take, so no new controller starts.
  int built = 0;
  WrenchDetectorSettings s;
  s.threshold = 2.0;
  const model::Airframe a;
  const Flight f = fly({{0.1, {4}, FailureKind::efficiency, 0.5, 0.0}}, 0.2, s, [&](const Isolation&) {
    ++built;
    return std::make_unique<Hover>(Thrusts::Constant(a.hover_thrust_six()), 1.0);
  });
  ASSERT_EQ(f.isolations.size(), 1u);
  EXPECT_EQ(f.isolations[0].stopped.working_count(), 6);
  EXPECT_EQ(built, 0);
  EXPECT_EQ(f.reconfigurations, 0u);
}

TEST(WrenchDetector, DelayedSensorsRaiseNoAlarmAtStartUp) {
  // With every reading 10 ms old, the accelerometer reads its t = 0 value for 10 ms: the rotors
  // spun up to their first command, so no thrust residual (it read no thrust before: a residual of
  // m g that isolated a rotor of a healthy hover).
  const Flight f = fly({}, 0.2, {}, nullptr, 0.010);
  EXPECT_TRUE(f.alarms.empty());
  EXPECT_TRUE(f.isolations.empty());
  EXPECT_LT(f.max_statistic, 1e-6);
}

TEST(WrenchDetector, WithARotorLagTheStoppedRotorAndNoOtherIsIsolated) {
  // Plant and detector with a 30 ms rotor lag. A stopped rotor's thrust decays through the lag, so
  // the isolation sees a loss still growing: rotor 6 is isolated, alone, within 50 ms, as a loss
  // (about 0.4 of its thrust left; the rest that decays after it stays below the threshold, a
  // limit of the detector with a lag). The detector's own lag state follows the isolation, so a
  // second stop is isolated with rotor 6 and no rotor that did not fail.
  WrenchDetectorSettings s;
  s.rotor_time_constant = 0.03;
  const Flight one = fly({{0.1, {6}, FailureKind::stop, 0.0, 0.0}}, 0.3, s, nullptr, 0.0, 0.03);
  ASSERT_GE(one.isolations.size(), 1u);
  EXPECT_LE(one.isolations[0].t - 0.1, 0.05);
  EXPECT_LT(one.isolations[0].efficiency[5], 0.6);
  for (const auto& i : one.isolations) {
    for (int r = 1; r <= 5; ++r) EXPECT_EQ(i.efficiency[static_cast<std::size_t>(r - 1)], 1.0) << i.t;
  }
  const Flight two = fly({{0.1, {6}, FailureKind::stop, 0.0, 0.0}, {0.2, {3}, FailureKind::stop, 0.0, 0.0}},
                         0.3, s, nullptr, 0.0, 0.03);
  ASSERT_GE(two.isolations.size(), 2u);
  EXPECT_EQ(two.isolations.back().stopped.stopped_rotors(), std::vector<int>({3, 6}));
  for (const auto& i : two.isolations) {
    for (int r : i.stopped.stopped_rotors()) EXPECT_TRUE(r == 3 || r == 6) << i.t;
  }
}

TEST(WrenchDetector, SettingsOutOfRangeNameTheirField) {
  WrenchDetectorSettings s;
  s.threshold = 0.0;
  try {
    validate(s);
    FAIL() << "a threshold of 0 was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "/threshold");
  }
  s = {};
  s.hypothesis_margin = 0.5;
  EXPECT_THROW(validate(s), ParameterError);
  for (const auto& [field, value] : {std::pair<std::string, double>{"/ambiguity_gap", -1.0},
                                     std::pair<std::string, double>{"/ambiguity_wait", NAN}}) {
    s = {};
    (field == "/ambiguity_gap" ? s.ambiguity_gap : s.ambiguity_wait) = value;
    try {
      validate(s);
      FAIL() << field << " = " << value << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.field(), field);
    }
  }
}

}  // namespace
}  // namespace hexmpc::sim
