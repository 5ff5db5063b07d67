// ESC telemetry and the ESC detector (issue 27) on an open-loop hover: the telemetry reads each
// rotor's speed sqrt(T / k_T) on its own clock; the detector stays quiet on healthy flight,
// isolates a stop within a few tens of milliseconds (a rotor held at idle and the opposite pairs,
// which the wrench detector cannot tell apart, included), estimates a partial loss, and takes a
// rotor stuck above its command as a stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/errors.hpp"
#include "sim/closed_loop.hpp"
#include "sim/esc_detector.hpp"
#include "sim/reconfiguring_controller.hpp"
#include "sim/wrench_detector.hpp"
#include "support/memory_trace.hpp"

namespace hexmpc::sim {
namespace {

// Holds `u`, and from `step_t` on `u + step` (a manoeuvre's change of command).
struct Hold final : Controller {
  Thrusts u, step = Thrusts::Zero();
  double step_t = INFINITY;
  explicit Hold(const Thrusts& thrusts) : u(thrusts) {}
  std::string name() const override { return "hold"; }
  ControlOutput control(double t, const State&) override {
    return {t >= step_t - 1e-9 ? Thrusts(u + step) : u, ControllerStatus::ok, {}};
  }
  TraceSchema trace_columns() const override { return {}; }
  void trace_values(RowCursor&) const override {}
};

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
  test::MemoryTrace trace;
};

struct EscFlight {
  Thrusts thrusts;
  EscDetectorSettings detector;
  double esc_rate = 1000.0, esc_noise = 0.0;
  double rotor_lag = 0.0;  // the plant's
  bool wrench = false;     // the wrench detector on the same flight instead
  Thrusts step = Thrusts::Zero();
  double step_t = INFINITY;
};

EscFlight hover() {
  EscFlight s;
  s.thrusts = Thrusts::Constant(model::Airframe().hover_thrust_six());
  return s;
}

Flight fly(const std::vector<FailureEvent>& events, double duration, const EscFlight& setup) {
  const model::Airframe a;
  Actuators act(events, a.u_min(), a.u_max(), StoppedThrust::zero);
  std::unique_ptr<FailureDetector> detector;
  if (setup.wrench)
    detector = std::make_unique<WrenchDetector>(a, WrenchDetectorSettings{}, 1e-3);
  else
    detector = std::make_unique<EscDetector>(a, setup.detector, 1e-3);
  FailureDetector* d = detector.get();
  auto hold = std::make_unique<Hold>(setup.thrusts);
  hold->step = setup.step;
  hold->step_t = setup.step_t;
  ReconfiguringController c(std::move(hold), std::move(detector), nullptr);
  ClosedLoopSettings cl;
  cl.duration = duration;
  cl.dt = 1e-3;
  cl.sensors.ideal = false;  // every state channel at every control sample, no noise
  cl.sensors.has_accelerometer = true;
  cl.sensors.has_esc = true;
  cl.sensors.esc.rate = setup.esc_rate;
  cl.sensors.esc.noise_std = setup.esc_noise;
  PlantSettings plant = PlantSettings::ideal(a.parameters());
  plant.rotors.time_constant = setup.rotor_lag;
  Flight f;
  f.record = run_closed_loop(plant, act, c, level(), cl, {}, &f.trace);
  f.isolations = d->isolations();
  f.alarms = d->alarms();
  for (const auto& e : d->figures())
    if (e.name == "max_statistic") f.max_statistic = std::get<double>(e.value);
  return f;
}

std::size_t column(const test::MemoryTrace& t, const std::string& name) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), name);
  EXPECT_NE(it, t.columns.end()) << name;
  return static_cast<std::size_t>(it - t.columns.begin());
}

TEST(ClosedLoopSensing, TheEscReadsEachRotorsSpeedOnItsOwnClock) {
  // Six rotors at m g / 6: each turns at sqrt(T / k_T); rotor 6 stops at 0.1 s. At 500 Hz a
  // reading is held over two control samples; t = 0 reads the rotors spun up to their first command.
  EscFlight s = hover();
  s.esc_rate = 500.0;
  const Flight f = fly({{0.1, {6}, FailureKind::stop, 0.0, 0.0}}, 0.15, s);
  ASSERT_EQ(f.record.outcome.status, RunStatus::completed);
  const double w = std::sqrt(model::Airframe().hover_thrust_six() / kFireflyThrustCoefficient);
  const std::size_t w6 = column(f.trace, "esc_w6"), w1 = column(f.trace, "esc_w1");
  EXPECT_EQ(w6, w1 + 5);
  EXPECT_EQ(w1, column(f.trace, "acc_z") + 1);  // after the accelerometer's columns
  EXPECT_NEAR(f.trace.rows[0][w6], w, 1e-9);
  EXPECT_NEAR(f.trace.rows[100][w6], w, 1e-9);  // the sample that ends at 0.1 s flew six rotors
  EXPECT_NEAR(f.trace.rows[101][w6], w, 1e-9);  // 101 ms is no 500 Hz instant: 100 ms held
  EXPECT_EQ(f.trace.rows[102][w6], 0.0);
  EXPECT_NEAR(f.trace.rows[102][w1], w, 1e-9);
}

TEST(ClosedLoopSensing, EscNoiseHasAStreamOfItsOwnAndNoReadingIsNegative) {
  // With noise on the gyro, adding a noisy ESC changes no gyro reading; a stopped rotor with
  // 5 rad/s of noise reads 0 or more.
  const model::Airframe a;
  const auto run = [&](bool esc) {
    Actuators act({{0.05, {6}, FailureKind::stop, 0.0, 0.0}}, a.u_min(), a.u_max(), StoppedThrust::zero);
    Hold c(Thrusts::Constant(a.hover_thrust_six()));
    ClosedLoopSettings cl;
    cl.duration = 0.2;
    cl.dt = 1e-3;
    cl.sensors.ideal = false;
    cl.sensors.body_rates.noise_std = 0.01;
    cl.sensors.has_esc = esc;
    cl.sensors.esc.noise_std = 5.0;
    test::MemoryTrace t;
    EXPECT_EQ(run_closed_loop(a, act, c, level(), cl, {}, &t).outcome.status, RunStatus::completed);
    return t;
  };
  const test::MemoryTrace with = run(true), without = run(false);
  const std::size_t wx = column(with, "wx_meas"), w6 = column(with, "esc_w6"), w1 = column(with, "esc_w1");
  ASSERT_EQ(wx, column(without, "wx_meas"));
  double spread = 0.0, mean = 0.0;
  const double w = std::sqrt(a.hover_thrust_six() / kFireflyThrustCoefficient);
  for (std::size_t k = 0; k < with.rows.size(); ++k) {
    EXPECT_EQ(with.rows[k][wx], without.rows[k][wx]) << k;
    EXPECT_GE(with.rows[k][w6], 0.0) << k;
    mean += with.rows[k][w1] - w;
    spread += std::pow(with.rows[k][w1] - w, 2);
  }
  const double n = static_cast<double>(with.rows.size());
  EXPECT_NEAR(std::sqrt(spread / n), 5.0, 1.0);  // 201 draws of N(0, 5^2)
  EXPECT_NEAR(mean / n, 0.0, 1.5);
  // The stopped rotor: noise about 0, clipped at 0 (about half its readings), never negative.
  int zero = 0, positive = 0;
  for (std::size_t k = 60; k < with.rows.size(); ++k) (with.rows[k][w6] == 0.0 ? zero : positive) += 1;
  EXPECT_GT(zero, 40);
  EXPECT_GT(positive, 40);
}

TEST(EscDetector, AHealthyHoverAndAManoeuvreRaiseNoAlarm) {
  EscFlight s = hover();
  s.esc_noise = 5.0;
  Flight f = fly({}, 1.0, s);
  ASSERT_EQ(f.record.outcome.status, RunStatus::completed);
  EXPECT_TRUE(f.alarms.empty());
  EXPECT_LT(f.max_statistic, 1.0);  // 5 rad/s of noise, filtered at 200 /s: g of 0.16 rms
  // A step of 2 N on every rotor through a 30 ms rotor lag: modelled, no alarm; unmodelled, the
  // predicted speed runs ahead of the rotor's and the detector isolates rotors that did not fail.
  s.rotor_lag = 0.03;
  s.step = Thrusts::Constant(2.0);
  s.step_t = 0.3;
  s.detector.rotor_time_constant = 0.03;
  f = fly({}, 0.6, s);
  EXPECT_TRUE(f.alarms.empty());
  EXPECT_LT(f.max_statistic, 1.0);
  s.detector.rotor_time_constant = 0.0;
  f = fly({}, 0.6, s);
  EXPECT_FALSE(f.alarms.empty());
}

TEST(EscDetector, EverySingleStopIsIsolatedWithin20Milliseconds) {
  EscFlight s = hover();
  s.esc_noise = 5.0;
  for (int rotor = 1; rotor <= 6; ++rotor) {
    const Flight f = fly({{0.2, {rotor}, FailureKind::stop, 0.0, 0.0}}, 0.3, s);
    ASSERT_EQ(f.isolations.size(), 1u) << rotor;
    const Isolation& iso = f.isolations[0];
    EXPECT_EQ(iso.stopped.stopped_rotors(), std::vector<int>({rotor})) << rotor;
    EXPECT_GT(iso.t, 0.2) << rotor;
    EXPECT_LE(iso.t - 0.2, 0.020) << rotor;
    for (int i = 1; i <= 6; ++i)
      EXPECT_EQ(iso.efficiency[static_cast<std::size_t>(i - 1)], i == rotor ? 0.0 : 1.0) << rotor;
  }
}

TEST(EscDetector, ARotorHeldAtIdleIsIsolatedWhenItStopsWhereTheWrenchShowsNothing) {
  // Rotor 4 at u_min (as the case 1 controller holds the rotor opposite a stopped one), the
  // others sharing the rest of m g. Its stop loses 0.1 N: below the wrench detector's threshold,
  // but the ESC reads 0 rad/s where the command predicts 111.
  const model::Airframe a;
  EscFlight s;
  s.thrusts = Thrusts::Constant((a.mass() * a.gravity() - a.u_min()) / 5.0);
  s.thrusts[3] = a.u_min();
  s.esc_noise = 5.0;
  EXPECT_NEAR(std::sqrt(a.u_min() / kFireflyThrustCoefficient), 110.6, 0.1);
  const Flight esc = fly({{0.2, {4}, FailureKind::stop, 0.0, 0.0}}, 0.4, s);
  ASSERT_EQ(esc.isolations.size(), 1u);
  EXPECT_EQ(esc.isolations[0].stopped.stopped_rotors(), std::vector<int>({4}));
  EXPECT_LE(esc.isolations[0].t - 0.2, 0.020);
  s.wrench = true;
  const Flight wrench = fly({{0.2, {4}, FailureKind::stop, 0.0, 0.0}}, 0.4, s);
  EXPECT_TRUE(wrench.isolations.empty());
}

TEST(EscDetector, AnOppositePairAtEqualThrustsIsIsolatedAtOnce) {
  // {1, 4} at equal thrusts leave the wrench of {2, 5} or {3, 6}: the wrench detector waits and
  // guesses; each rotor's own speed names the pair in one isolation.
  EscFlight s = hover();
  s.esc_noise = 5.0;
  for (const std::vector<int>& pair : {std::vector<int>{1, 4}, {2, 5}, {3, 6}}) {
    const Flight f = fly({{0.2, pair, FailureKind::stop, 0.0, 0.0}}, 0.3, s);
    ASSERT_EQ(f.isolations.size(), 1u) << pair[0];
    EXPECT_EQ(f.isolations[0].stopped.stopped_rotors(), pair);
    EXPECT_LE(f.isolations[0].t - 0.2, 0.020);
    EXPECT_EQ(f.isolations[0].ambiguous_for, 0.0);
  }
}

TEST(EscDetector, APartialLossIsIsolatedWithItsEfficiency) {
  EscFlight s = hover();
  s.esc_noise = 5.0;
  for (double eta : {0.8, 0.6, 0.4}) {
    const Flight f = fly({{0.2, {3}, FailureKind::efficiency, eta, 0.0}}, 0.4, s);
    ASSERT_EQ(f.isolations.size(), 1u) << eta;
    EXPECT_EQ(f.isolations[0].stopped.working_count(), 6) << eta;
    EXPECT_NEAR(f.isolations[0].efficiency[2], eta, 0.1) << eta;
    EXPECT_LE(f.isolations[0].t - 0.2, 0.030) << eta;
  }
}

TEST(EscDetector, WithARotorLagAStopIsIsolatedOnceAsAStopAndALossOnceSettled) {
  // The detector models a 30 ms rotor lag, the plant's is 20, 30 or 40 ms: a stopped rotor's
  // speed decays over the lag, so at the end of the persistence its ratio is still about 0.6.
  // The efficiency it is heading for (r + tau dr/dt) names the pair {1, 4} once, as stops, within
  // 30 ms (18-22 ms), and a loss to 0.6 or 0.8 once, within 0.1, after it settles (55-86 ms).
  EscFlight s = hover();
  s.esc_noise = 5.0;
  s.detector.rotor_time_constant = 0.03;
  for (double lag : {0.02, 0.03, 0.04}) {
    s.rotor_lag = lag;
    for (double eta : {0.0, 0.6, 0.8}) {
      const FailureKind kind = eta == 0.0 ? FailureKind::stop : FailureKind::efficiency;
      const Flight f = fly({{0.2, {1, 4}, kind, eta, 0.0}}, 0.5, s);
      ASSERT_EQ(f.isolations.size(), 1u) << lag << " " << eta;
      const Isolation& iso = f.isolations[0];
      EXPECT_EQ(iso.stopped.working_count(), eta == 0.0 ? 4 : 6) << lag << " " << eta;
      EXPECT_NEAR(iso.efficiency[0], eta, 0.1) << lag << " " << eta;
      EXPECT_NEAR(iso.efficiency[3], eta, 0.1) << lag << " " << eta;
      EXPECT_LE(iso.t - 0.2, eta == 0.0 ? 0.030 : 0.150) << lag << " " << eta;
    }
  }
  // Without the lag in its model (the same plant, 30 ms) the stop is first isolated as a loss.
  s.rotor_lag = 0.03;
  s.detector.rotor_time_constant = 0.0;
  const Flight f = fly({{0.2, {1, 4}, FailureKind::stop, 0.0, 0.0}}, 0.4, s);
  ASSERT_GE(f.isolations.size(), 1u);
  EXPECT_EQ(f.isolations[0].stopped.working_count(), 6);
}

TEST(EscDetector, ARotorStuckAboveItsCommandIsAStopAndAFourthStopIsNotIsolated) {
  EscFlight s = hover();
  Flight f = fly({{0.2, {2}, FailureKind::stuck, 0.0, 5.0}}, 0.3, s);
  ASSERT_EQ(f.isolations.size(), 1u);
  EXPECT_EQ(f.isolations[0].stopped.stopped_rotors(), std::vector<int>({2}));
  // Four at once: three of them (the largest residuals; here all equal) and no fourth.
  f = fly({{0.2, {1, 2, 3, 4}, FailureKind::stop, 0.0, 0.0}}, 0.3, s);
  ASSERT_EQ(f.isolations.size(), 1u);
  EXPECT_EQ(f.isolations[0].stopped.working_count(), 3);
  // So with stop_below 0 (a stuck rotor's efficiency 0 is no less than it): four stuck, three named.
  s.detector.stop_below = 0.0;
  f = fly({{0.2, {1, 2, 3, 4}, FailureKind::stuck, 0.0, 5.0}}, 0.3, s);
  ASSERT_EQ(f.isolations.size(), 1u);
  EXPECT_EQ(f.isolations[0].stopped.working_count(), 3);
}

TEST(EscDetector, SettingsOutOfRangeNameTheirField) {
  const auto field_of = [](const EscDetectorSettings& s) -> std::string {
    try {
      validate(s);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return "";
  };
  EscDetectorSettings s;
  EXPECT_EQ(field_of(s), "");
  s.threshold = 0.0;
  EXPECT_EQ(field_of(s), "/threshold");
  s = {};
  s.speed_scale = -1.0;
  EXPECT_EQ(field_of(s), "/speed_scale");
  s = {};
  s.thrust_coefficient = 0.0;
  EXPECT_EQ(field_of(s), "/thrust_coefficient");
  s = {};
  s.stop_below = 1.0;
  EXPECT_EQ(field_of(s), "/stop_below");
  s = {};
  s.filter_gain = NAN;
  EXPECT_EQ(field_of(s), "/filter_gain");
  s = {};
  s.lag_uncertainty = 1.0;
  EXPECT_EQ(field_of(s), "/lag_uncertainty");
}

}  // namespace
}  // namespace hexmpc::sim
