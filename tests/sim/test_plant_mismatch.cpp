// The true vehicle differs from the model (issue 16): rotor lag and rate limit, thrust
// efficiency, mismatched mass and inertia, external disturbances, quaternion projection, and the
// sensors' bias and range.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/attitude.hpp"
#include "model/errors.hpp"
#include "sim/disturbances.hpp"
#include "sim/plant.hpp"
#include "support/plant_states.hpp"
#include "sim/sensors.hpp"

namespace hexmpc::sim {
namespace {

using State = CvodePlant::State;

using test::level_at_rest;

// A tumbling start: every rate and every quaternion component non-zero.
State tumbling() {
  State x = State::Zero();
  x.segment<3>(3) = Vec3(1.0, -0.5, 2.0);
  x.segment<3>(6) = Vec3(3.0, -2.0, 5.0);
  x.segment<4>(9) = Vec4(0.697, 0.1, 0.717, -0.2).normalized();
  return x;
}

TEST(PlantMismatch, TheAirframePlantIsTheIdealPlantSettings) {
  // A refactoring guard: the airframe constructor every caller before /plant used and
  // PlantSettings::ideal give the same plant (no lag state, no disturbance, efficiency 1, no
  // projection). That both equal the plant before issue 16 was checked by running every shipped
  // scenario with both binaries (results/robustness/README.md).
  const model::Airframe a;
  CvodePlant old_plant(a, {}, 0.0, tumbling());
  CvodePlant new_plant(PlantSettings::ideal(a.parameters()), {}, 0.0, tumbling());
  for (int k = 1; k <= 300; ++k) {
    Thrusts u;
    for (int i = 0; i < kRotorCount; ++i) u[i] = 2.0 + std::sin(0.01 * k * (i + 1));
    EXPECT_EQ(new_plant.rotor_thrusts(u), u);
    old_plant.advance(k * 1e-3, u);
    new_plant.advance(k * 1e-3, u);
    ASSERT_EQ(old_plant.state(), new_plant.state()) << "sample " << k;
  }
  EXPECT_EQ(old_plant.steps(), new_plant.steps());
}

TEST(PlantMismatch, RotorLagReachesSixtyThreePercentAtOneTimeConstant) {
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  p.rotors.time_constant = 0.02;
  CvodePlant plant(p, {}, 0.0, level_at_rest());
  const Thrusts low = Thrusts::Constant(1.0), high = Thrusts::Constant(4.0);
  EXPECT_EQ(plant.rotor_thrusts(low), low);  // before the first sample: spun up to the set-point
  plant.advance(1e-3, low);
  EXPECT_NEAR((plant.rotor_thrusts(high) - low).cwiseAbs().maxCoeff(), 0.0, 1e-9);  // it held
  // A step to `high`, in samples of 1 ms, for one time constant.
  for (int k = 2; k <= 21; ++k) plant.advance(k * 1e-3, high);
  const double expected = 1.0 + 3.0 * (1.0 - std::exp(-1.0));  // 63.2% of the step
  for (int i = 0; i < kRotorCount; ++i) EXPECT_NEAR(plant.rotor_thrusts(high)[i], expected, 1e-8);
  // And the lagging thrust is what the vehicle feels: less lift than the set-point would give.
  const State ideal = [&] {
    CvodePlant q(a, {}, 0.0, level_at_rest());
    q.advance(1e-3, low);
    for (int k = 2; k <= 21; ++k) q.advance(k * 1e-3, high);
    return q.state();
  }();
  EXPECT_LT(plant.state()[5], ideal[5] - 0.1);
}

TEST(PlantMismatch, ThrustRateLimitCapsTheSlope) {
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  p.rotors.time_constant = 0.01;
  p.rotors.rate_limit = 50.0;  // [N/s]: a 3 N step would take 30 ms at 300 N/s unlimited
  CvodePlant plant(p, {}, 0.0, level_at_rest());
  plant.advance(1e-3, Thrusts::Constant(1.0));
  plant.advance(11e-3, Thrusts::Constant(4.0));  // 10 ms at the limit: +0.5 N
  for (int i = 0; i < kRotorCount; ++i) EXPECT_NEAR(plant.rotor_thrusts(Thrusts::Zero())[i], 1.5, 1e-7);
}

TEST(PlantMismatch, EfficiencyScalesTheRotorsThrust) {
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  p.efficiency = {1, 1, 0.7, 1, 1, 1};
  CvodePlant plant(p, {}, 0.0, level_at_rest());
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  Thrusts expected = u;
  expected[2] *= 0.7;
  EXPECT_EQ(plant.rotor_thrusts(u), expected);
  // 30% of rotor 3's hover thrust missing: the vehicle sinks at (0.3 u / m) at first.
  plant.advance(1e-3, u);
  EXPECT_NEAR(plant.state()[5], -0.3 * a.hover_thrust_six() / a.mass() * 1e-3, 1e-8);
}

TEST(PlantMismatch, HeavierPlantUnderTheModelsHoverThrustSinksAtTheExpectedRate) {
  // The model's hover thrust mg/6 on a vehicle 10% heavier: z = 1/2 g (1/1.1 - 1) t^2 exactly.
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  p.mass_scale = 1.1;
  CvodePlant plant(p, {}, 0.0, level_at_rest());
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  const double acc = a.gravity() * (1.0 / 1.1 - 1.0);
  for (int k = 1; k <= 2000; ++k) plant.advance(k * 1e-3, u);
  EXPECT_NEAR(plant.state()[2], 0.5 * acc * 4.0, 1e-8);
  EXPECT_NEAR(plant.state()[5], acc * 2.0, 1e-8);
  EXPECT_LT(plant.state().segment<3>(6).norm(), 1e-12);  // no torque: the scale keeps it level
}

TEST(PlantMismatch, InertiaScaleSlowsTheAngularAcceleration) {
  // A torque from rotors 2 and 5 (opposite arms) only: w_dot = I^-1 T u, so twice the
  // inertia gives half the rate after one sample (from rest, no gyroscopic term).
  const model::Airframe a;
  Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  u[1] += 0.5;
  u[4] -= 0.5;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  CvodePlant one(p, {}, 0.0, level_at_rest());
  p.inertia_scale = 2.0;
  CvodePlant two(p, {}, 0.0, level_at_rest());
  one.advance(1e-4, u);
  two.advance(1e-4, u);
  ASSERT_GT(one.state().segment<3>(6).norm(), 1e-4);
  EXPECT_NEAR((two.state().segment<3>(6) - 0.5 * one.state().segment<3>(6)).norm(), 0.0,
              1e-4 * one.state().segment<3>(6).norm());
}

TEST(PlantMismatch, ConstantForceAndTorqueAccelerateAsNewtonSays) {
  const model::Airframe a;
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  const Vec3 force(0.8, -0.4, 0.2), torque(0.0, 0.0, 0.01);
  CvodePlant pushed(PlantSettings::ideal(a.parameters()), {}, 0.0, level_at_rest());
  pushed.advance(1e-3, u, force, Vec3::Zero());
  EXPECT_NEAR((pushed.state().segment<3>(3) - force / a.mass() * 1e-3).norm(), 0.0, 1e-12);
  EXPECT_LT(pushed.state().segment<3>(6).norm(), 1e-15);  // no torque (rounding of T u aside)
  // Over 1 ms from rest the rate is I^-1 tau t to first order (the drag and gyroscopic terms are
  // of second order).
  CvodePlant twisted(PlantSettings::ideal(a.parameters()), {}, 0.0, level_at_rest());
  twisted.advance(1e-3, u, Vec3::Zero(), torque);
  const Vec3 w_expected = a.inertia_inverse() * torque * 1e-3;
  EXPECT_NEAR((twisted.state().segment<3>(6) - w_expected).norm(), 0.0, 1e-3 * w_expected.norm());
}

TEST(PlantMismatch, ProjectionKeepsTheQuaternionNormWithin1e12OverTwentySeconds) {
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  for (const bool project : {false, true}) {
    p.quaternion_projection = project;
    CvodePlant plant(p, {}, 0.0, tumbling());
    double worst = 0.0;
    for (int k = 1; k <= 20000; ++k) {
      Thrusts u;  // a varying input: CVODE restarts every sample, as in closed loop
      for (int i = 0; i < kRotorCount; ++i) u[i] = a.hover_thrust_six() + 0.3 * std::sin(0.002 * k * (i + 1));
      plant.advance(k * 1e-3, u);
      worst = std::max(worst, std::abs(plant.state().segment<4>(9).norm() - 1.0));
    }
    if (project) {
      EXPECT_LT(worst, 1e-12);
      EXPECT_GT(plant.max_quaternion_norm_error(), 0.0);  // the drift of one sample, reported
      EXPECT_LT(plant.max_quaternion_norm_error(), 1e-8);
    } else {
      // Without it the drift adds up: the case the projection is for.
      EXPECT_GT(worst, 1e-9);
      EXPECT_DOUBLE_EQ(plant.max_quaternion_norm_error(), worst);
    }
  }
}

TEST(PlantMismatch, RotorLagCostsItsSixStatesNotAccuracy) {
  // A lag of tau = 1 us is over within a sample: the plant then nearly equals the one without.
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  p.rotors.time_constant = 1e-6;
  IntegratorSettings s;
  s.method = IntegratorMethod::bdf;  // stiff at this tau
  CvodePlant lagged(p, s, 0.0, tumbling());
  CvodePlant instant(a, s, 0.0, tumbling());
  for (int k = 1; k <= 200; ++k) {
    Thrusts u;
    for (int i = 0; i < kRotorCount; ++i) u[i] = 2.0 + std::sin(0.05 * k * (i + 1));
    lagged.advance(k * 1e-3, u);
    instant.advance(k * 1e-3, u);
  }
  EXPECT_LT((lagged.state() - instant.state()).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PlantMismatch, ValidationNamesTheField) {
  PlantSettings p;
  const auto field_of = [](const PlantSettings& q) {
    try {
      validate(q);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of(p), "(accepted)");
  PlantSettings q = p;
  q.rotors.time_constant = -1e-3;
  EXPECT_EQ(field_of(q), "/rotor_time_constant");
  q = p;
  q.efficiency[4] = 1.0 + 1e-12;
  EXPECT_EQ(field_of(q), "/efficiency/4");
  q = p;
  q.rotors.rate_limit = 10.0;
  EXPECT_EQ(field_of(q), "/thrust_rate_limit");
  q = p;
  q.airframe.inertia(1, 1) = -q.airframe.inertia(1, 1);
  EXPECT_EQ(field_of(q), "/inertia");
  q = p;
  q.mass_scale = 0.0;
  EXPECT_EQ(field_of(q), "/mass_scale");
}

TEST(Disturbances, ConstantOnlyHasNoNoise) {
  DisturbanceSettings d;
  d.force = {1.0, 0.0, -2.0};
  Disturbances g(d, 1e-3);
  for (int k = 0; k < 5; ++k) {
    g.next();
    EXPECT_EQ(g.force(), Vec3(1.0, 0.0, -2.0));
    EXPECT_EQ(g.torque(), Vec3::Zero());
  }
}

TEST(Disturbances, GustHasItsStandardDeviationAndCorrelationAndIsSeeded) {
  DisturbanceSettings d;
  d.force_noise_std = 0.5;
  d.correlation_time = 0.05;
  d.seed = 7;
  const double dt = 1e-3;
  Disturbances g(d, dt), same(d, dt);
  const int n = 400000;
  double sum2 = 0.0, lag1 = 0.0, prev = 0.0;
  for (int k = 0; k < n; ++k) {
    g.next();
    same.next();
    ASSERT_EQ(g.force(), same.force());
    const double f = g.force()[0];
    sum2 += f * f;
    if (k > 0) lag1 += f * prev;
    prev = f;
  }
  // 400 s = 8000 correlation times: the estimates are within a few per cent.
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.03);
  EXPECT_NEAR(lag1 / sum2, std::exp(-dt / 0.05), 0.01);
  d.seed = 8;
  Disturbances other(d, dt);
  other.next();
  d.seed = 7;
  Disturbances first(d, dt);
  first.next();
  EXPECT_NE(other.force(), first.force());
}

TEST(SensorLimits, GyroSaturationClipsAndBiasAdds) {
  SensorSettings s;
  s.ideal = false;
  s.body_rates.saturation = 2.0;
  s.body_rates.bias = {0.1, 0.0, 0.0};
  Sensors sensors(s, 1e-3);
  State x = level_at_rest();
  x.segment<3>(6) = Vec3(3.0, -5.0, 1.0);
  const State& r = sensors.measure(0.0, x);
  EXPECT_EQ(r.segment<3>(6), Vec3(2.0, -2.0, 1.0));
  x.segment<3>(6) = Vec3(1.5, 0.0, -1.0);
  EXPECT_EQ(sensors.measure(1e-3, x).segment<3>(6), Vec3(1.6, 0.0, -1.0));
  const State reading = sensors.measure(2e-3, x);
  EXPECT_EQ(reading.head<6>(), x.head<6>());  // the other channels untouched
  EXPECT_EQ(reading.segment<4>(9), x.segment<4>(9));
}

TEST(SensorLimits, AttitudeSaturationClipsTheEulerAngles) {
  SensorSettings s;
  s.ideal = false;
  s.attitude.saturation = 0.5;  // [rad]
  Sensors sensors(s, 1e-3);
  State x = level_at_rest();
  // Roll beyond the range is clipped; a heading beyond it is not (a spinning vehicle's yaw
  // sweeps through +-pi).
  x.segment<4>(9) = model::euler_to_quaternion(Vec3(0.8, -0.2, 2.5));
  const Vec3 eta = model::quaternion_to_euler(sensors.measure(0.0, x).segment<4>(9));
  EXPECT_NEAR((eta - Vec3(0.5, -0.2, 2.5)).norm(), 0.0, 1e-12);
}

TEST(Disturbances, NoiseIsNotTheSensorsNoiseForTheSameSeed) {
  // Both seeds default to 1: with one stream the position error would carry the coming gust.
  DisturbanceSettings d;
  d.force_noise_std = 1.0;
  d.seed = 1;
  Disturbances g(d, 1e-3);
  NormalNoise sensors_stream(1), own_stream(1 ^ Disturbances::kStream);
  g.next();
  const double s1 = sensors_stream(), o1 = own_stream(), o2 = own_stream(), o3 = own_stream();
  EXPECT_NE(g.force()[0], s1);
  EXPECT_EQ(g.force(), Vec3(o1, o2, o3));
}

}  // namespace
}  // namespace hexmpc::sim

namespace hexmpc::sim {
namespace {

TEST(SensorNoise, ComponentsAreDrawnInOrderXYZOnEveryCompiler) {
  // The noise must not depend on the compiler's order of evaluating function arguments.
  SensorSettings s;
  s.ideal = false;
  s.position.noise_std = 1.0;
  s.seed = 42;
  Sensors sensors(s, 1e-3);
  State x = level_at_rest();
  const State& r = sensors.measure(0.0, x);
  NormalNoise n(42);
  const double n1 = n(), n2 = n(), n3 = n();
  EXPECT_EQ(r[0], n1);
  EXPECT_EQ(r[1], n2);
  EXPECT_EQ(r[2], n3);
}

}  // namespace
}  // namespace hexmpc::sim
