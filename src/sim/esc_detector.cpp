#include "sim/esc_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/errors.hpp"

namespace hexmpc::sim {

void validate(const EscDetectorSettings& s) {
  const auto positive = [](double v, const char* field, const char* what) {
    if (!(std::isfinite(v) && v > 0.0)) throw ParameterError(field, std::string("expected ") + what);
  };
  validate_decision(s.threshold, s.persistence, s.rotor_time_constant, s.stop_below);
  positive(s.filter_gain, "/filter_gain", "a gain > 0 [1/s]");
  positive(s.speed_scale, "/speed_scale", "a scale > 0 [rad/s]");
  positive(s.thrust_coefficient, "/thrust_coefficient", "a thrust coefficient k_T > 0 [N/(rad/s)^2]");
  if (!(s.lag_uncertainty >= 0.0 && s.lag_uncertainty < 1.0))
    throw ParameterError("/lag_uncertainty", "expected a fraction in [0, 1)");
}

EscDetector::EscDetector(const model::Airframe& model, const EscDetectorSettings& settings, double dt)
    : model_(model),
      s_(settings),
      dt_(dt),
      filter_step_(1.0 - std::exp(-settings.filter_gain * dt)),
      prediction_(model.u_min(), model.u_max(), settings.rotor_time_constant, dt),
      fast_(model.u_min(), model.u_max(), settings.rotor_time_constant * (1.0 - settings.lag_uncertainty),
            dt),
      slow_(model.u_min(), model.u_max(), settings.rotor_time_constant * (1.0 + settings.lag_uncertainty),
            dt),
      banded_(settings.rotor_time_constant > 0.0 && settings.lag_uncertainty > 0.0),
      watch_(settings.threshold, settings.persistence) {
  validate(s_);
  isolations_.reserve(8);
  ratio_history_.assign(static_cast<std::size_t>(std::lround(kSettleSpan / dt)) + 1, Thrusts::Ones());
  const double span = static_cast<double>(ratio_history_.size()) * dt;  // 6 ms at dt = 1 ms
  if (s_.rotor_time_constant > 0.0) settle_factor_ = 1.0 / std::expm1(span / s_.rotor_time_constant);
}

bool EscDetector::observe(const DetectorInput& in) {
  if (!started_) {  // t = 0: nothing commanded yet
    started_ = true;
    return false;
  }
  if (!in.rotor_speeds) throw std::invalid_argument("the ESC detector needs the rotor speeds (/sensors/esc)");
  const bool first = !prediction_.started();
  const auto speed_of = [&](const Thrusts& thrust) -> Thrusts {
    return (thrust.cwiseMax(0.0) / s_.thrust_coefficient).cwiseSqrt();
  };
  const Thrusts speed = speed_of(prediction_.advance(*in.command, efficiency_));
  // Both filters start at the first prediction: a start from one noisy reading would be a
  // transient of the noise's full size (a rotor already failed shows within a few 1 / K).
  if (first) filtered_predicted_ = filtered_measured_ = filtered_fast_ = filtered_slow_ = speed;
  filtered_predicted_ += filter_step_ * (speed - filtered_predicted_);
  filtered_measured_ += filter_step_ * (*in.rotor_speeds - filtered_measured_);
  if (banded_) {  // the same command through the shortest and the longest lag it allows
    filtered_fast_ += filter_step_ * (speed_of(fast_.advance(*in.command, efficiency_)) - filtered_fast_);
    filtered_slow_ += filter_step_ * (speed_of(slow_.advance(*in.command, efficiency_)) - filtered_slow_);
  }
  // A stopped rotor's speeds decay towards 0 without end; below 1e-9 rad/s they are 0 (else they
  // become subnormal numbers after a few seconds, and every operation on them slow).
  for (int i = 0; i < kRotorCount; ++i) {
    if (std::abs(filtered_predicted_[i]) < 1e-9) filtered_predicted_[i] = 0.0;
    if (std::abs(filtered_measured_[i]) < 1e-9) filtered_measured_[i] = 0.0;
  }
  // The residual: how far the measured speed lies outside the predictions (positive: slower). The
  // nominal prediction is one of them, so the band only ever lowers the statistic.
  if (banded_) {
    for (int i = 0; i < kRotorCount; ++i) {
      const double lo = std::min({filtered_predicted_[i], filtered_fast_[i], filtered_slow_[i]});
      const double hi = std::max({filtered_predicted_[i], filtered_fast_[i], filtered_slow_[i]});
      const double m = filtered_measured_[i];
      residual_[i] = m < lo ? lo - m : m > hi ? hi - m : 0.0;
    }
  } else {
    residual_ = filtered_predicted_ - filtered_measured_;
  }
  // Each rotor's thrust ratio (measured / predicted, at most 4: a rotor predicted at rest),
  // kept over kSettleSpan.
  const Thrusts ratio = (filtered_measured_.cwiseMax(0.0).array() /
                         filtered_predicted_.cwiseMax(std::numeric_limits<double>::min()).array())
                            .min(2.0)
                            .square()
                            .matrix();
  const Thrusts ratio_then = ratio_history_[ratio_head_];  // about kSettleSpan ago (once filled)
  const bool history_full = ratio_count_ == ratio_history_.size();
  const model::RotorFailure before = isolations_.empty() ? model::RotorFailure{} : isolations_.back().stopped;
  statistic_ = 0.0;
  for (int i = 0; i < kRotorCount; ++i)
    if (before.is_working(i + 1)) statistic_ = std::max(statistic_, std::abs(residual_[i]) / s_.speed_scale);
  ratio_history_[ratio_head_] = ratio;
  ratio_head_ = (ratio_head_ + 1) % ratio_history_.size();
  ratio_count_ = std::min(ratio_count_ + 1, ratio_history_.size());
  if (!watch_.persists(in.t, statistic_)) return false;

  // Every rotor over the threshold, each on its own speeds; stops beyond max_stopped are left
  // out, the largest residuals first. With a modelled lag a stopping rotor's thrust decays over a
  // few time constants: each rotor's efficiency is then the one its ratio is heading for, and
  // while a loss has more than kSettleTolerance still to come the isolation waits, up to 3 time
  // constants after the alarm (rotors stopping together are named in one isolation).
  const bool may_wait =
      s_.rotor_time_constant > 0.0 && in.t - watch_.since() < 3.0 * s_.rotor_time_constant - 1e-9;
  Isolation iso;
  iso.t = in.t;
  iso.statistic = statistic_;
  iso.efficiency = efficiency_;
  int room = s_.max_stopped - (kRotorCount - before.working_count());
  std::array<int, kRotorCount> order{0, 1, 2, 3, 4, 5};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(residual_[a]) > std::abs(residual_[b]); });
  bool named = false;
  for (const int i : order) {
    const auto k = static_cast<std::size_t>(i);
    if (before.is_stopped(i + 1) || std::abs(residual_[i]) / s_.speed_scale <= s_.threshold) continue;
    const double measured = std::max(filtered_measured_[i], 0.0);
    const double predicted = filtered_predicted_[i];
    // Its thrust against a healthy rotor's: above 1 it turns faster than any working rotor under
    // its command, stuck at a thrust (a stop for the controller); a loss isolated before that now
    // reads faster than its prediction is revised upwards.
    double e = predicted > 0.0 ? efficiency_[k] * std::pow(measured / predicted, 2) : 0.0;
    if (e > 1.0) e = 0.0;
    if (s_.rotor_time_constant > 0.0 && e > 0.0 && e < efficiency_[k]) {
      if (!history_full) return false;
      // Through a first-order lag the ratio approaches its end value as r(t) = eta + c exp(-t / tau):
      // over the kept span h, eta - r = (r - r_then) / (exp(h / tau) - 1), the part still to come.
      const double to_come = efficiency_[k] * (ratio[i] - ratio_then[i]) * settle_factor_;
      const double heading = std::clamp(e + to_come, 0.0, efficiency_[k]);
      if (heading >= s_.stop_below && std::abs(to_come) > kSettleTolerance && may_wait)
        return false;  // a loss still moving: the whole isolation waits (rotors stopping together)
      e = heading;
    }
    if (e == efficiency_[k]) continue;  // nothing to change
    if (e < s_.stop_below || e <= 0.0) {
      if (room <= 0) continue;
      --room;
      e = 0.0;
    }
    iso.efficiency[k] = e;
    named = true;
  }
  if (!named) return false;  // only stops, and no room for them
  std::vector<int> stopped;
  for (int i = 0; i < kRotorCount; ++i)
    if (iso.efficiency[static_cast<std::size_t>(i)] == 0.0) stopped.push_back(i + 1);
  iso.stopped = model::RotorFailure::stopped(stopped);
  // What the isolation leaves unexplained: the largest residual of a rotor it did not name.
  for (int i = 0; i < kRotorCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (iso.efficiency[k] == efficiency_[k] && before.is_working(i + 1))
      iso.residual_left = std::max(iso.residual_left, std::abs(residual_[i]) / s_.speed_scale);
  }
  // The prediction takes the isolated efficiencies, its lag state too; each named rotor's filters
  // restart from its reading.
  for (int i = 0; i < kRotorCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (iso.efficiency[k] == efficiency_[k]) continue;
    prediction_.rescale(i, efficiency_[k], iso.efficiency[k]);
    fast_.rescale(i, efficiency_[k], iso.efficiency[k]);
    slow_.rescale(i, efficiency_[k], iso.efficiency[k]);
    filtered_predicted_[i] = filtered_fast_[i] = filtered_slow_[i] = filtered_measured_[i];
    for (auto& r : ratio_history_) r[i] = 1.0;  // its ratio restarts at the reading
    efficiency_[k] = iso.efficiency[k];
  }
  isolations_.push_back(iso);
  watch_.end();
  return true;
}

TraceSchema EscDetector::columns() {
  TraceSchema c{{"det_statistic", "", "detector"}};
  for (int i = 1; i <= kRotorCount; ++i) c.push_back({"det_r_w" + std::to_string(i), "rad/s", "detector"});
  c.push_back({"det_alarm", "", "detector"});
  return c;
}

void EscDetector::trace_values(RowCursor& out) const {
  out.put(statistic_);
  for (int i = 0; i < kRotorCount; ++i) out.put(residual_[i]);
  out.put(watch_.alarmed() ? 1.0 : 0.0);
}

Report EscDetector::figures() const {
  return {{"threshold", "", s_.threshold},
          {"persistence", "s", s_.persistence},
          {"rotor_time_constant", "s", s_.rotor_time_constant},
          {"stop_below", "", s_.stop_below},
          {"filter_gain", "1/s", s_.filter_gain},
          {"speed_scale", "rad/s", s_.speed_scale},
          {"thrust_coefficient", "N s^2", s_.thrust_coefficient},
          {"lag_uncertainty", "", s_.lag_uncertainty},
          {"max_statistic", "", watch_.max_statistic()},
          {"max_statistic_t", "s", watch_.max_statistic_t()}};
}

}  // namespace hexmpc::sim
