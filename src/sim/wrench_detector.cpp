#include "sim/wrench_detector.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>

#include "model/errors.hpp"

namespace hexmpc::sim {

void validate(const WrenchDetectorSettings& s) {
  const auto positive = [](double v, const char* field, const char* what) {
    if (!(std::isfinite(v) && v > 0.0)) throw ParameterError(field, std::string("expected ") + what);
  };
  validate_decision(s.threshold, s.persistence, s.rotor_time_constant, s.stop_below);
  positive(s.observer_gain, "/observer_gain", "a gain > 0 [1/s]");
  positive(s.thrust_scale, "/thrust_scale", "a scale > 0 [N]");
  positive(s.torque_scale, "/torque_scale", "a scale > 0 [N m]");
  if (!(std::isfinite(s.misfit_floor) && s.misfit_floor >= 0.0))
    throw ParameterError("/misfit_floor", "expected a misfit >= 0");
  if (!(std::isfinite(s.hypothesis_margin) && s.hypothesis_margin >= 1.0))
    throw ParameterError("/hypothesis_margin", "expected a factor >= 1");
  if (!(std::isfinite(s.ambiguity_gap) && s.ambiguity_gap >= 0.0))
    throw ParameterError("/ambiguity_gap", "expected a misfit difference >= 0");
  if (!(std::isfinite(s.ambiguity_wait) && s.ambiguity_wait >= 0.0))
    throw ParameterError("/ambiguity_wait", "expected a time >= 0 [s]");
}

WrenchDetector::WrenchDetector(const model::Airframe& model, const WrenchDetectorSettings& settings,
                               double dt)
    : model_(model),
      s_(settings),
      dt_(dt),
      prediction_(model.u_min(), model.u_max(), settings.rotor_time_constant, dt),
      watch_(settings.threshold, settings.persistence) {
  validate(s_);
  effectiveness_.row(0).setOnes();
  effectiveness_.bottomRows<3>() = model.thrust_to_torque();
  isolations_.reserve(8);
}

void WrenchDetector::restart(const Vec3& w) {
  momentum_start_ = model_.inertia() * w;
  integral_.setZero();
  r_torque_.setZero();
  r_thrust_ = 0.0;
  statistic_ = 0.0;
  watch_.end();
  ambiguous_since_ = -1.0;
}

bool WrenchDetector::observe(const DetectorInput& in) {
  const Vec3 w = in.reading->segment<3>(6);
  if (!started_) {  // t = 0: nothing commanded yet
    started_ = true;
    restart(w);
    w_previous_ = w;
    return false;
  }
  // The thrusts the model predicts over the sample that just ended.
  const Thrusts& predicted = prediction_.advance(*in.command, efficiency_);
  const double K = s_.observer_gain;
  // (6): J w_dot = T u - w x J w - D w; the momentum observer integrates it with the residual.
  const Mat3& J = model_.inertia();
  const Vec3 Jw = J * w_previous_;
  integral_ += dt_ * (model_.thrust_to_torque() * predicted - w_previous_.cross(Jw) -
                      model_.drag() * w_previous_ + r_torque_);
  r_torque_ = K * (J * w - momentum_start_ - integral_);
  // (8): m a_z = sum(T) along body z, read by the accelerometer; a first-order filter of gain K.
  const double thrust_measured = model_.mass() * (*in.specific_force)[2];
  r_thrust_ += (1.0 - std::exp(-K * dt_)) * (thrust_measured - predicted.sum() - r_thrust_);
  w_previous_ = w;

  statistic_ =
      std::sqrt(std::pow(r_thrust_ / s_.thrust_scale, 2) + (r_torque_ / s_.torque_scale).squaredNorm());
  if (!watch_.persists(in.t, statistic_)) {
    if (!watch_.alarmed()) ambiguous_since_ = -1.0;  // the statistic fell back
    return false;
  }
  const model::RotorFailure before = isolations_.empty() ? model::RotorFailure{} : isolations_.back().stopped;
  const int room = s_.max_stopped - (kRotorCount - before.working_count());
  if (room <= 0 && guessed_ == 0u) return false;  // nothing more it may isolate
  // While it waits on an ambiguity it ranks again every kAmbiguityRecheck (a ranking is 41 fits,
  // about 8.6 us; every sample would be a fifth of an update), and at the end of the wait.
  // With no room left, only a revision of the guess is possible: that check too runs every
  // kAmbiguityRecheck while the alarm lasts, not at every sample.
  const bool waiting = ambiguous_since_ >= 0.0 && in.t - ambiguous_since_ < s_.ambiguity_wait - 1e-9;
  if ((waiting || room <= 0) && in.t < next_rank_t_ - 1e-9) return false;
  Ranking ranking;
  if (room > 0) rank(before, room, ranking);
  if (guessed_ != 0u) {  // the twins of the last guess, in its place
    const auto k = static_cast<std::size_t>(std::bitset<kRotorCount>(guessed_).count());
    Ranking twin;
    rank(before_guess_, static_cast<int>(k), twin);
    // A twin stops each of its rotors (a loss of at most stop_below each) and fits the residual
    // hypothesis_margin times better than any addition to the guess, or the guess stands: a later
    // failure of one more rotor is an addition, which a twin containing it fits no better.
    bool whole = twin.best[k] != 0u;
    for (int i = 0; i < kRotorCount; ++i) {
      if ((twin.best[k] & (1u << i)) && 1.0 - twin.delta[k][static_cast<std::size_t>(i)] >= s_.stop_below)
        whole = false;
    }
    const double best_addition = room > 0 ? ranking.misfit[ranking.chosen] : INFINITY;
    if (whole && twin.best[k] != guessed_ && twin.misfit[k] <= s_.misfit_floor &&
        twin.misfit[k] * s_.hypothesis_margin < best_addition) {
      twin.chosen = k;
      std::array<double, kRotorCount> base = efficiency_;
      for (int i = 0; i < kRotorCount; ++i)
        if (guessed_ & (1u << i)) base[static_cast<std::size_t>(i)] = 1.0;
      Isolation iso = isolate(in.t, twin, before_guess_, base);
      iso.revises = true;
      guessed_ = 0u;  // one revision: a revised set is no guess
      accept(iso, w);
      return true;
    }
  }
  if (room <= 0) {
    next_rank_t_ = in.t + kAmbiguityRecheck;
    return false;
  }
  const std::size_t c = ranking.chosen;
  if (ranking.runner_up_misfit[c] - ranking.misfit[c] < s_.ambiguity_gap) {
    if (ambiguous_since_ < 0.0) ambiguous_since_ = in.t;
    next_rank_t_ = in.t + kAmbiguityRecheck;
    if (in.t - ambiguous_since_ < s_.ambiguity_wait - 1e-9) return false;  // wait for them to separate
  }
  Isolation iso = isolate(in.t, ranking, before, efficiency_);
  iso.ambiguous_for = ambiguous_since_ < 0.0 ? 0.0 : in.t - ambiguous_since_;
  // A guess: it waited out the wait with the runner-up still within the gap.
  const bool guess = ranking.runner_up_misfit[c] - ranking.misfit[c] < s_.ambiguity_gap;
  guessed_ = 0u;
  if (guess) {
    for (int i = 0; i < kRotorCount; ++i)
      if (iso.stopped.is_stopped(i + 1) && !before.is_stopped(i + 1)) guessed_ |= 1u << i;
    before_guess_ = before;
  }
  accept(iso, w);
  return true;
}

void WrenchDetector::accept(const Isolation& iso, const Vec3& w) {
  for (int i = 0; i < kRotorCount; ++i) {  // its lag state too: the isolated rotor has been losing thrust
    const auto k = static_cast<std::size_t>(i);
    prediction_.rescale(i, efficiency_[k], iso.efficiency[k]);
  }
  for (int i = 0; i < kRotorCount; ++i)
    efficiency_[static_cast<std::size_t>(i)] = iso.efficiency[static_cast<std::size_t>(i)];
  isolations_.push_back(iso);
  restart(w);
}

double WrenchDetector::fit(unsigned mask, std::array<double, kRotorCount>& delta) const {
  // residual rho ~ -A delta, A's columns W B_i u_i: min || rho + A delta ||, delta in [0, 1].
  Eigen::Vector4d rho;
  rho << r_thrust_ / s_.thrust_scale, r_torque_ / s_.torque_scale;
  Eigen::Matrix<double, 4, 3> A = Eigen::Matrix<double, 4, 3>::Zero();
  std::array<int, 3> rotor{};
  int n = 0;
  for (int i = 0; i < kRotorCount && n < 3; ++i) {
    if (!(mask & (1u << i))) continue;
    Eigen::Vector4d col = effectiveness_.col(i) * prediction_.thrusts()[i];  // the loss is a fraction of it
    col[0] /= s_.thrust_scale;
    col.tail<3>() /= s_.torque_scale;
    A.col(n) = col;
    rotor[static_cast<std::size_t>(n)] = i;
    ++n;
  }
  // Projected least squares: solve, clamp to [0, 1], and solve again for the ones left free.
  std::array<bool, 3> fixed{};
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Vector4d target = -rho;
    for (int j = 0; j < n; ++j)
      if (fixed[static_cast<std::size_t>(j)]) target -= A.col(j) * d[j];
    Eigen::Matrix3d N = Eigen::Matrix3d::Identity();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) {
      if (fixed[static_cast<std::size_t>(j)]) continue;
      b[j] = A.col(j).dot(target);
      for (int k = 0; k < n; ++k)
        if (!fixed[static_cast<std::size_t>(k)]) N(j, k) = A.col(j).dot(A.col(k));
    }
    const Eigen::Vector3d free = N.ldlt().solve(b);
    bool changed = false;
    for (int j = 0; j < n; ++j) {
      if (fixed[static_cast<std::size_t>(j)]) continue;
      d[j] = free[j];
      if (d[j] < 0.0 || d[j] > 1.0) {
        d[j] = std::clamp(d[j], 0.0, 1.0);
        fixed[static_cast<std::size_t>(j)] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  delta.fill(0.0);
  Eigen::Vector4d misfit = rho;
  for (int j = 0; j < n; ++j) {
    delta[static_cast<std::size_t>(rotor[static_cast<std::size_t>(j)])] = d[j];
    misfit += A.col(j) * d[j];
  }
  return misfit.norm();
}

void WrenchDetector::rank(const model::RotorFailure& before, int room, Ranking& r) const {
  r.misfit.fill(INFINITY);
  r.runner_up_misfit.fill(INFINITY);
  r.best.fill(0u);
  r.runner_up.fill(0u);
  for (unsigned mask = 1; mask < (1u << kRotorCount); ++mask) {
    const auto size = static_cast<std::size_t>(std::bitset<kRotorCount>(mask).count());
    if (static_cast<int>(size) > room || size > 3) continue;
    bool usable = true;
    for (int i = 0; i < kRotorCount; ++i)
      if ((mask & (1u << i)) && (before.is_stopped(i + 1) || prediction_.thrusts()[i] <= 0.0)) usable = false;
    if (!usable) continue;
    std::array<double, kRotorCount> delta{};
    const double m = fit(mask, delta);
    if (m < r.misfit[size]) {  // the best so far becomes the runner-up
      r.runner_up_misfit[size] = r.misfit[size];
      r.runner_up[size] = r.best[size];
      r.misfit[size] = m;
      r.best[size] = mask;
      r.delta[size] = delta;
    } else if (m < r.runner_up_misfit[size]) {
      r.runner_up_misfit[size] = m;
      r.runner_up[size] = mask;
    }
  }
  r.chosen = 0;
  for (std::size_t size = 1; size <= 3 && r.chosen == 0; ++size) {
    if (r.misfit[size] <= s_.misfit_floor) r.chosen = size;
  }
  if (r.chosen == 0) {
    r.chosen = 1;
    for (std::size_t size = 2; size <= 3; ++size) {
      if (r.misfit[size] * s_.hypothesis_margin < r.misfit[r.chosen]) r.chosen = size;
    }
  }
}

Isolation WrenchDetector::isolate(double t, const Ranking& r, const model::RotorFailure& before,
                                  const std::array<double, kRotorCount>& base) const {
  const std::size_t chosen = r.chosen;
  const auto& best_delta = r.delta;
  const auto& best_misfit = r.misfit;
  Isolation iso;
  iso.t = t;
  iso.statistic = statistic_;
  iso.residual_left = best_misfit[chosen];
  std::vector<int> stopped = before.stopped_rotors();
  for (int i = 0; i < kRotorCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double e = base[k] * (1.0 - best_delta[chosen][k]);
    if (before.is_stopped(i + 1) || e < s_.stop_below) {
      e = 0.0;
      if (!before.is_stopped(i + 1)) stopped.push_back(i + 1);
    }
    iso.efficiency[k] = e;
  }
  std::sort(stopped.begin(), stopped.end());
  iso.stopped = model::RotorFailure::stopped(stopped);
  if (r.runner_up[chosen] != 0u) {
    std::vector<int> other = before.stopped_rotors();
    for (int i = 0; i < kRotorCount; ++i)
      if (r.runner_up[chosen] & (1u << i)) other.push_back(i + 1);
    std::sort(other.begin(), other.end());
    iso.runner_up = model::RotorFailure::stopped(other);
    iso.runner_up_left = r.runner_up_misfit[chosen];
  }
  return iso;
}

TraceSchema WrenchDetector::columns() {
  return {{"det_statistic", "", "detector"}, {"det_r_thrust", "N", "detector"},
          {"det_r_tx", "N m", "detector"},   {"det_r_ty", "N m", "detector"},
          {"det_r_tz", "N m", "detector"},   {"det_alarm", "", "detector"}};
}

void WrenchDetector::trace_values(RowCursor& out) const {
  out.put(statistic_);
  out.put(r_thrust_);
  for (int i = 0; i < 3; ++i) out.put(r_torque_[i]);
  out.put(watch_.alarmed() ? 1.0 : 0.0);
}

Report WrenchDetector::figures() const {
  return {{"threshold", "", s_.threshold},
          {"persistence", "s", s_.persistence},
          {"observer_gain", "1/s", s_.observer_gain},
          {"thrust_scale", "N", s_.thrust_scale},
          {"torque_scale", "N m", s_.torque_scale},
          {"rotor_time_constant", "s", s_.rotor_time_constant},
          {"stop_below", "", s_.stop_below},
          {"misfit_floor", "", s_.misfit_floor},
          {"hypothesis_margin", "", s_.hypothesis_margin},
          {"ambiguity_gap", "", s_.ambiguity_gap},
          {"ambiguity_wait", "s", s_.ambiguity_wait},
          {"max_statistic", "", watch_.max_statistic()},
          {"max_statistic_t", "s", watch_.max_statistic_t()}};
}

}  // namespace hexmpc::sim
