#pragma once
// The external force and torque on the true vehicle over each control sample
// (PlantSettings::disturbance): the constant part plus seeded Gaussian noise, white or a
// first-order Gauss-Markov gust, d_k+1 = a d_k + sqrt(1 - a^2) sigma n_k with a = exp(-dt / T_c),
// which keeps the standard deviation sigma at every sample (exact discretisation of the
// Ornstein-Uhlenbeck process). The noise comes from NormalNoise, so it is the same on every
// platform for the same seed.
#include <cstdint>

#include "sim/plant.hpp"
#include "sim/sensors.hpp"

namespace hexmpc::sim {

class Disturbances {
 public:
  /// Mixed into the seed: the disturbance has a stream of its own, so that with equal seeds (both
  /// default to 1) its noise is not the sensors' noise, which would let the controller read the
  /// coming gust off its position error.
  static constexpr std::uint64_t kStream = 0x9E3779B97F4A7C15ULL;

  Disturbances(const DisturbanceSettings& settings, double dt);

  /// Draws the next sample's force (world frame) and torque (body frame). Call once per sample.
  void next();
  const Vec3& force() const { return force_; }
  const Vec3& torque() const { return torque_; }

 private:
  Vec3 draw(double std);
  DisturbanceSettings s_;
  double a_ = 0.0, b_ = 1.0;  // d_k+1 = a d_k + b sigma n_k
  bool noisy_;
  bool first_ = true;
  NormalNoise noise_;
  Vec3 force_noise_ = Vec3::Zero(), torque_noise_ = Vec3::Zero();
  Vec3 force_ = Vec3::Zero(), torque_ = Vec3::Zero();
};

}  // namespace hexmpc::sim
