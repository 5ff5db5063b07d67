#include "sim/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "model/attitude.hpp"

namespace hexmpc::sim {

namespace {

std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

constexpr double kTwoPi = 2.0 * kPi;

}  // namespace

NormalNoise::NormalNoise(std::uint64_t seed) {
  std::uint64_t s = seed;
  for (auto& w : s_) w = splitmix64(s);
}

double NormalNoise::uniform() {
  // xoshiro256**: the top 53 bits as a double in [0, 1), shifted to (0, 1).
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return (static_cast<double>(result >> 11) + 0.5) * 0x1.0p-53;
}

double NormalNoise::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double a = kTwoPi * uniform();
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

Sensors::Sensors(const SensorSettings& settings, double dt)
    : settings_(settings),
      dt_(dt),
      noise_(settings.seed),
      accelerometer_noise_(settings.seed ^ 0xA5C3E1F0D2B49687ULL),
      esc_noise_(settings.seed ^ 0x3C6EF372FE94F82BULL) {
  double longest = dt;
  for (const SensorChannel* c : {&settings.position, &settings.attitude, &settings.body_rates}) {
    if (c->rate > 0.0) longest = std::max(longest, 1.0 / c->rate);
  }
  if (settings.has_accelerometer && settings.accelerometer.rate > 0.0)
    longest = std::max(longest, 1.0 / settings.accelerometer.rate);
  if (settings.has_esc && settings.esc.rate > 0.0) longest = std::max(longest, 1.0 / settings.esc.rate);
  // Enough true states to reach back past the delay and two samples of the slowest channel.
  const auto capacity = static_cast<std::size_t>(std::ceil((settings.delay + 2.0 * longest) / dt)) + 4;
  history_.resize(settings.ideal ? 1 : capacity);
  if (settings.has_accelerometer) accelerometer_.history.resize(capacity);
  if (settings.has_esc) esc_.history.resize(capacity);
}

template <int N>
const typename Sensors::HeldChannel<N>::Value* Sensors::new_instant(HeldChannel<N>& h, const SensorChannel& c,
                                                                    double t,
                                                                    const typename HeldChannel<N>::Value& v) {
  const std::size_t cap = h.history.size();
  h.history[h.head] = {t, v};
  h.head = (h.head + 1) % cap;
  h.count = std::min(h.count + 1, cap);
  const long sample = latest_index(c, t);
  if (sample < 0) {
    if (h.index == -2) h.reading = v;  // before the first instant: the value at 0
    h.index = -1;
    return nullptr;
  }
  if (sample <= h.index) return nullptr;
  // The first kept control sample at or after the instant (1e-9: instants on a control sample).
  const double s = sample_time(c, sample);
  const auto* truth = &h.history[(h.head + cap - 1) % cap].second;
  for (std::size_t b = 1; b < h.count; ++b) {
    const auto& older = h.history[(h.head + cap - 1 - b) % cap];
    if (older.first < s - 1e-9) break;
    truth = &older.second;
  }
  h.index = sample;
  return truth;
}

const Vec3& Sensors::measure_specific_force(double t, const Vec3& f) {
  if (!settings_.has_accelerometer) return accelerometer_.reading;
  const SensorChannel& c = settings_.accelerometer;
  const Vec3* truth = new_instant(accelerometer_, c, t, f);
  if (!truth) return accelerometer_.reading;
  Vec3 n = Vec3::Zero();
  if (c.noise_std > 0.0) {
    n[0] = accelerometer_noise_();
    n[1] = accelerometer_noise_();
    n[2] = accelerometer_noise_();
    n *= c.noise_std;
  }
  Vec3 v = *truth + n;
  for (int i = 0; i < 3; ++i) {
    v[i] = std::clamp(v[i] + c.bias[static_cast<std::size_t>(i)], -c.saturation, c.saturation);
  }
  accelerometer_.reading = v;
  return accelerometer_.reading;
}

const Thrusts& Sensors::measure_rotor_speeds(double t, const Thrusts& thrust) {
  if (!settings_.has_esc) return esc_.reading;
  const Thrusts speed = (thrust.cwiseMax(0.0) / settings_.esc_thrust_coefficient).cwiseSqrt();
  const SensorChannel& c = settings_.esc;
  const Thrusts* truth = new_instant(esc_, c, t, speed);
  if (!truth) return esc_.reading;
  Thrusts v = *truth;
  if (c.noise_std > 0.0) {
    for (int i = 0; i < kRotorCount; ++i) v[i] += c.noise_std * esc_noise_();
  }
  esc_.reading = v.cwiseMax(0.0);  // a speed reading is never negative
  return esc_.reading;
}

long Sensors::latest_index(const SensorChannel& c, double t) const {
  const double s = t - settings_.delay;
  const double per_second = c.rate > 0.0 ? c.rate : 1.0 / dt_;
  // The tolerance keeps instants that land on a control sample from slipping by rounding.
  const double k = std::floor(s * per_second + 1e-6);
  return k < 0.0 ? -1 : static_cast<long>(k);
}

double Sensors::sample_time(const SensorChannel& c, long index) const {
  return c.rate > 0.0 ? static_cast<double>(index) / c.rate : static_cast<double>(index) * dt_;
}

Sensors::State Sensors::truth_at(double s) const {
  // Walk back from the newest state to the pair that brackets s.
  const std::size_t cap = history_.size();
  auto at = [&](std::size_t back) -> const Sample& { return history_[(head_ + cap - 1 - back) % cap]; };
  const Sample* newer = &at(0);
  if (s >= newer->t) return newer->x;
  for (std::size_t b = 1; b < count_; ++b) {
    const Sample& older = at(b);
    if (s >= older.t) {
      const double w = (s - older.t) / (newer->t - older.t);
      State x = (1.0 - w) * older.x + w * newer->x;
      x.segment<4>(9).normalize();
      return x;
    }
    newer = &older;
  }
  return newer->x;  // before the oldest kept state: only at the start (s <= 0)
}

namespace {

// Bias, then the sensor's range on the first `limited` components (attitude: roll and pitch;
// a heading is not clipped: a spinning vehicle's yaw sweeps through +-pi).
Vec3 limit(const SensorChannel& c, const Vec3& v, int limited) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    out[i] = v[i] + c.bias[static_cast<std::size_t>(i)];
    if (i < limited) out[i] = std::clamp(out[i], -c.saturation, c.saturation);
  }
  return out;
}

}  // namespace

const Sensors::State& Sensors::measure(double t, const State& x) {
  if (settings_.ideal) {
    reading_ = x;
    return reading_;
  }
  history_[head_] = {t, x};
  head_ = (head_ + 1) % history_.size();
  count_ = std::min(count_ + 1, history_.size());
  if (position_index_ == -2) reading_ = x;  // first call: every channel starts from x(0)
  read_position(t);  // the draws of noise in this order: position, attitude, body rates
  read_attitude(t);
  read_body_rates(t);
  return reading_;
}

Vec3 Sensors::draw3(double std) {
  Vec3 n = Vec3::Zero();
  if (std > 0.0) {
    // One statement per draw: the arguments of Vec3(noise_(), noise_(), noise_()) would be
    // evaluated in an unspecified order (GCC: right to left, Clang: left to right).
    n[0] = noise_();
    n[1] = noise_();
    n[2] = noise_();
    n *= std;
  }
  return n;
}

// Position, and the velocity: the true one plus noise, or the difference of the last two positions.
void Sensors::read_position(double t) {
  const SensorChannel& pc = settings_.position;
  const long sample = latest_index(pc, t);
  if (sample < 0) {
    position_index_ = -1;
    return;
  }
  if (sample <= position_index_) return;
  const double s = sample_time(pc, sample);
  const State xs = truth_at(s);
  if (settings_.velocity == VelocitySource::position_difference && sample > position_index_ + 1 &&
      have_previous_position_) {
    // More than one position instant passed since the last reading: the difference uses the
    // instant just before this one, sampled (with its own noise) now.
    previous_position_t_ = sample_time(pc, sample - 1);
    previous_position_ = truth_at(previous_position_t_).head<3>() + draw3(pc.noise_std);
  } else if (have_previous_position_) {
    previous_position_ = position_;
    previous_position_t_ = position_t_;
  }
  position_ = xs.head<3>() + draw3(pc.noise_std);
  position_t_ = s;
  reading_.head<3>() = position_;
  if (settings_.velocity == VelocitySource::true_state) {
    reading_.segment<3>(3) = xs.segment<3>(3) + draw3(settings_.velocity_noise_std);
  } else if (have_previous_position_) {
    reading_.segment<3>(3) = (position_ - previous_position_) / (position_t_ - previous_position_t_);
  } else {
    reading_.segment<3>(3) = xs.segment<3>(3);  // no earlier position yet: the true velocity
  }
  have_previous_position_ = true;
  position_index_ = sample;
}

// Attitude: Euler angles (A.8-A.10) plus noise, converted back to a quaternion (A.7); the sign
// is kept on the side of the previous reading, as an estimator that tracks it would.
void Sensors::read_attitude(double t) {
  const SensorChannel& ac = settings_.attitude;
  const long sample = latest_index(ac, t);
  if (sample >= 0 && sample > attitude_index_) {
    Vec4 q = truth_at(sample_time(ac, sample)).segment<4>(9);
    if (ac.noise_std > 0.0 || ac.limited()) {
      Vec3 eta = model::quaternion_to_euler(q) + draw3(ac.noise_std);
      if (ac.limited()) eta = limit(ac, eta, 2);
      q = model::euler_to_quaternion(eta);
      if (q.dot(reading_.segment<4>(9)) < 0.0) q = -q;
    }
    reading_.segment<4>(9) = q;
    attitude_index_ = sample;
  } else if (sample < 0) {
    attitude_index_ = -1;
  }
}

// Body rates (the gyro) plus noise and bias, within the gyro's range.
void Sensors::read_body_rates(double t) {
  const SensorChannel& rc = settings_.body_rates;
  const long sample = latest_index(rc, t);
  if (sample >= 0 && sample > rates_index_) {
    const Vec3 w = truth_at(sample_time(rc, sample)).segment<3>(6) + draw3(rc.noise_std);
    reading_.segment<3>(6) = rc.limited() ? limit(rc, w, 3) : w;
    rates_index_ = sample;
  } else if (sample < 0) {
    rates_index_ = -1;
  }
}

}  // namespace hexmpc::sim
