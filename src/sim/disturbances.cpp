#include "sim/disturbances.hpp"

#include <cmath>

namespace hexmpc::sim {

Disturbances::Disturbances(const DisturbanceSettings& settings, double dt)
    : s_(settings),
      noisy_(settings.force_noise_std > 0.0 || settings.torque_noise_std > 0.0),
      noise_(settings.seed ^ kStream) {
  if (s_.correlation_time > 0.0) {
    a_ = std::exp(-dt / s_.correlation_time);
    b_ = std::sqrt(1.0 - a_ * a_);
  }
  force_ = Vec3(s_.force[0], s_.force[1], s_.force[2]);
  torque_ = Vec3(s_.torque[0], s_.torque[1], s_.torque[2]);
}

Vec3 Disturbances::draw(double std) {
  if (!(std > 0.0)) return Vec3::Zero();
  const double x = noise_(), y = noise_(), z = noise_();
  return Vec3(x, y, z) * std;
}

void Disturbances::next() {
  if (!noisy_) return;
  const Vec3 nf = draw(s_.force_noise_std), nt = draw(s_.torque_noise_std);
  if (first_) {  // the gust starts from its stationary distribution
    force_noise_ = nf;
    torque_noise_ = nt;
    first_ = false;
  } else {
    force_noise_ = a_ * force_noise_ + b_ * nf;
    torque_noise_ = a_ * torque_noise_ + b_ * nt;
  }
  force_ = Vec3(s_.force[0], s_.force[1], s_.force[2]) + force_noise_;
  torque_ = Vec3(s_.torque[0], s_.torque[1], s_.torque[2]) + torque_noise_;
}

}  // namespace hexmpc::sim
