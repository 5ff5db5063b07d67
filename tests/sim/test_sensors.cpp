// Sensing as in Sec. 5.1: channels on their own clocks, held between samples, a differenced
// velocity, delay and seeded white noise; and the closed loop handing the controller only the
// reading while the trace logs both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "model/attitude.hpp"
#include "sim/closed_loop.hpp"
#include "sim/sensors.hpp"
#include "sim/trace_schema.hpp"
#include "support/memory_trace.hpp"

namespace hexmpc::sim {
namespace {

using State = Sensors::State;

// A smooth true motion: accelerating translation and a steady rotation about a tilted axis.
State truth(double t) {
  State x = State::Zero();
  x.head<3>() = Vec3(0.3 * t + 0.2 * t * t, -0.1 * t, 0.05 * t * t * t);
  x.segment<3>(3) = Vec3(0.3 + 0.4 * t, -0.1, 0.15 * t * t);
  x.segment<3>(6) = Vec3(0.5, -0.2, 1.0);
  const Vec3 axis = Vec3(0.5, -0.2, 1.0).normalized();
  const double angle = Vec3(0.5, -0.2, 1.0).norm() * t;
  x[9] = std::cos(angle / 2);
  x.segment<3>(10) = std::sin(angle / 2) * axis;
  return x;
}

SensorSettings paper_rates() {
  SensorSettings s;
  s.ideal = false;
  s.position.rate = 20;
  s.velocity = VelocitySource::position_difference;
  s.attitude.rate = 700;
  s.body_rates.rate = 700;
  return s;
}

constexpr double kDt = 1.5e-3;

TEST(Sensors, IdealSensorsPassTheTrueStateThrough) {
  Sensors s(SensorSettings{}, kDt);
  for (int k = 0; k < 100; ++k) {
    const State x = truth(k * kDt);
    EXPECT_EQ(s.measure(k * kDt, x), x);
  }
  EXPECT_TRUE(sensor_columns(SensorSettings{}).empty());  // sim/trace_schema.hpp
}

TEST(Sensors, PositionIsSampledAt20HzAndHeldVelocityIsTheDifference) {
  Sensors s(paper_rates(), kDt);
  std::set<double> distinct_x;
  for (int k = 0; k <= 1000; ++k) {  // 1.5 s
    const double t = k * kDt;
    const State& m = s.measure(t, truth(t));
    // The latest 20 Hz instant at or before t, and the one before it.
    const double tp = std::floor(t * 20 + 1e-6) / 20, tq = tp - 0.05;
    // Linear interpolation between 1.5 ms samples of a quadratic/cubic: error <= a dt^2 / 8.
    EXPECT_NEAR((m.head<3>() - truth(tp).head<3>()).norm(), 0.0, 1e-6) << "t = " << t;
    if (tp >= 0.05) {
      const Vec3 expected = (truth(tp).head<3>() - truth(tq).head<3>()) / 0.05;
      EXPECT_NEAR((m.segment<3>(3) - expected).norm(), 0.0, 2e-5) << "t = " << t;
    } else {
      EXPECT_NEAR((m.segment<3>(3) - truth(0).segment<3>(3)).norm(), 0.0, 1e-12);  // no difference yet
    }
    distinct_x.insert(m[0]);
  }
  EXPECT_EQ(distinct_x.size(), 31u);  // samples at 0, 0.05, ..., 1.5 s
  // The differenced velocity lags: halfway between the two samples, not the velocity at t.
  const State& m = s.measure(1.5015, truth(1.5015));
  EXPECT_GT(std::abs(m[3] - truth(1.5015)[3]), 0.005);
}

TEST(Sensors, AttitudeAndRatesAreSampledAt700Hz) {
  Sensors s(paper_rates(), kDt);
  for (int k = 0; k <= 400; ++k) {
    const double t = k * kDt;
    const State& m = s.measure(t, truth(t));
    const double ta = std::floor(t * 700 + 1e-6) / 700;
    const Vec4 q = truth(ta).segment<4>(9);
    // Quaternions interpolated linearly between samples and normalised: second-order error.
    EXPECT_NEAR((m.segment<4>(9) - q).norm(), 0.0, 2e-6) << "t = " << t;
    EXPECT_NEAR(m.segment<4>(9).norm(), 1.0, 1e-14);
    EXPECT_NEAR((m.segment<3>(6) - truth(ta).segment<3>(6)).norm(), 0.0, 1e-12);
  }
}

TEST(Sensors, DelayShiftsEveryReading) {
  SensorSettings d = paper_rates();
  d.delay = 0.03;
  Sensors late(d, kDt);
  Sensors now(paper_rates(), kDt);
  std::vector<State> readings;
  const int lag = 20;  // 0.03 s = 20 samples of 1.5 ms
  for (int k = 0; k <= 600; ++k) {
    const double t = k * kDt;
    readings.push_back(now.measure(t, truth(t)));
    const State& m = late.measure(t, truth(t));
    if (k >= lag) {
      EXPECT_NEAR((m - readings[static_cast<std::size_t>(k - lag)]).norm(), 0.0, 1e-9) << "t = " << t;
    } else {
      EXPECT_EQ(m, truth(0)) << "before the first delayed sample the reading is x(0)";
    }
  }
}

TEST(Sensors, NoiseHasTheGivenStandardDeviationAndIsSeeded) {
  SensorSettings n;
  n.ideal = false;
  n.velocity = VelocitySource::true_state;
  n.position.noise_std = 0.01;
  n.velocity_noise_std = 0.02;
  n.body_rates.noise_std = 0.05;
  n.attitude.noise_std = 0.01;
  n.seed = 42;
  const int samples = 20000;
  auto collect = [&](std::uint64_t seed) {
    SensorSettings c = n;
    c.seed = seed;
    Sensors s(c, kDt);
    std::vector<State> e;
    for (int k = 0; k < samples; ++k) {
      const double t = k * kDt;
      const State m = s.measure(t, truth(t));
      State err = m - truth(t);
      // Attitude noise: roll, pitch, yaw errors of the reading.
      const Vec3 de =
          model::quaternion_to_euler(m.segment<4>(9)) - model::quaternion_to_euler(truth(t).segment<4>(9));
      for (int i = 0; i < 3; ++i) err[9 + i] = std::remainder(de[i], 2 * 3.14159265358979323846);
      e.push_back(err);
    }
    return e;
  };
  const auto a = collect(42), b = collect(42), c = collect(43);
  EXPECT_EQ(a, b) << "the same seed gives the same noise";
  EXPECT_NE(a, c);
  auto check = [&](int component, double std) {
    double sum = 0, sq = 0;
    for (const auto& e : a) sum += e[component], sq += e[component] * e[component];
    const double mean = sum / samples, sd = std::sqrt(sq / samples - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4 * std / std::sqrt(samples)) << "component " << component;
    EXPECT_NEAR(sd, std, 0.03 * std) << "component " << component;
  };
  check(0, 0.01);
  check(2, 0.01);
  check(4, 0.02);
  check(7, 0.05);
  check(9, 0.01);   // roll
  check(10, 0.01);  // pitch
}

TEST(Sensors, NormalNoiseIsStandardNormal) {
  NormalNoise g(7);
  const int n = 200000;
  double sum = 0, sq = 0, beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = g();
    sum += v, sq += v * v;
    if (std::abs(v) > 2) ++beyond2;
  }
  EXPECT_NEAR(sum / n, 0.0, 4 / std::sqrt(n));
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  EXPECT_NEAR(beyond2 / n, 0.0455, 0.002);  // P(|Z| > 2)
}

// A controller that records what it is shown.
struct Spy final : Controller {
  std::vector<State> seen;
  Thrusts u;
  explicit Spy(double hover) : u(Thrusts::Constant(hover)) {}
  std::string name() const override { return "spy"; }
  ControlOutput control(double, const State& x) override {
    seen.push_back(x);
    return {u, ControllerStatus::ok, {}};
  }
};

using test::MemoryTrace;

TEST(ClosedLoopSensing, TheControllerSeesOnlyTheReadingAndTheTraceLogsBoth) {
  const model::Airframe a;
  Spy spy(a.hover_thrust_six() + 0.3);  // climbs: the position changes
  Actuators act(model::RotorFailure{}, a.u_min(), a.u_max(), StoppedThrust::zero);
  ClosedLoopSettings cl;
  cl.duration = 0.3;
  cl.dt = kDt;
  cl.sensors = paper_rates();
  State x0 = State::Zero();
  x0[9] = 1;
  MemoryTrace trace;
  const RunRecord r = run_closed_loop(a, act, spy, x0, cl, {}, &trace);
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  ASSERT_EQ(trace.columns.size(), 29u + 13u);
  EXPECT_EQ(trace.columns[29], "x_meas");
  EXPECT_EQ(trace.columns[41], "q3_meas");
  ASSERT_EQ(spy.seen.size(), trace.rows.size());
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    const double t = trace.rows[k][0];
    for (int i = 0; i < 13; ++i) EXPECT_EQ(trace.rows[k][29 + i], spy.seen[k][i]);
    const double tp = std::floor(t * 20 + 1e-6) / 20;
    // The seen altitude is the true altitude at the latest 20 Hz instant, which is a row of
    // the trace only when the instant falls on the 1.5 ms grid (0, 0.15, 0.3 s); else interpolated.
    if (std::abs(tp / kDt - std::round(tp / kDt)) < 1e-9) {
      const auto j = static_cast<std::size_t>(std::llround(tp / kDt));
      EXPECT_NEAR(spy.seen[k][2], trace.rows[j][3], 1e-12) << "t = " << t;
    }
  }
  EXPECT_GT(trace.rows.back()[3], 0.01);  // it climbed
  // and the reading lags: at t = 0.2985 s it is still the altitude of t = 0.25 s.
  const auto& before_last = trace.rows[trace.rows.size() - 2];
  EXPECT_GT(before_last[3] - before_last[29 + 2], 0.005);
}

TEST(ClosedLoopSensing, TheAccelerometerReadsTheSpecificForceOfTheThrustHeldOverTheLastSample) {
  // Six rotors at m g / 6 each: level hover, the specific force g along body z. Rotor 6 stops
  // at 0.1 s: from the sample after it the reading is 5/6 g, and the tilt it causes leaves z.
  const model::Airframe a;
  Spy spy(a.hover_thrust_six());
  Actuators act({{0.1, {6}, FailureKind::stop, 0.0, 0.0}}, a.u_min(), a.u_max(), StoppedThrust::zero);
  ClosedLoopSettings cl;
  cl.duration = 0.15;
  cl.dt = 1e-3;
  cl.sensors.ideal = false;
  cl.sensors.has_accelerometer = true;
  cl.sensors.accelerometer.rate = 500.0;  // every other control sample
  State x0 = State::Zero();
  x0[9] = 1;
  MemoryTrace trace;
  ASSERT_EQ(run_closed_loop(a, act, spy, x0, cl, {}, &trace).outcome.status, RunStatus::completed);
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(trace.columns.begin(), trace.columns.end(), n) -
                                    trace.columns.begin());
  };
  ASSERT_EQ(col("acc_x"), 29u + 13u);
  ASSERT_EQ(col("acc_z"), 29u + 15u);
  ASSERT_EQ(trace.columns.size(), 29u + 16u);
  const double g = a.gravity();
  // t = 0 reads the rotors spun up to their first command (as the plant's rotors start); 1 ms is no
  // 500 Hz instant: the 0 s value held.
  EXPECT_NEAR(trace.rows[0][col("acc_z")], g, 1e-12);
  EXPECT_NEAR(trace.rows[1][col("acc_z")], g, 1e-12);
  EXPECT_NEAR(trace.rows[2][col("acc_z")], g, 1e-12);
  EXPECT_NEAR(trace.rows[99][col("acc_z")], g, 1e-12);
  EXPECT_NEAR(trace.rows[100][col("acc_z")], g, 1e-12);  // the sample that ends at 0.1 s flew six rotors
  EXPECT_NEAR(trace.rows[102][col("acc_z")], 5.0 / 6.0 * g, 1e-12);  // thrust along body z only
  EXPECT_NEAR(trace.rows[102][col("acc_x")], 0.0, 1e-12);
  // A body tilts under the lost rotor, yet the specific force stays along its z axis.
  EXPECT_GT(std::abs(trace.rows.back()[col("wx")]) + std::abs(trace.rows.back()[col("wy")]), 0.01);
  EXPECT_NEAR(trace.rows.back()[col("acc_z")], 5.0 / 6.0 * g, 1e-12);
}

}  // namespace
}  // namespace hexmpc::sim
