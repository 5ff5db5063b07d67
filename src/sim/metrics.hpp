#pragma once
// Flight figures accumulated along a run: extremes over the whole run and errors over a final
// window (used to judge recovery).
#include <cmath>
#include <limits>
#include <string>

#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

class FlightMetrics {
 public:
  using State = model::QuaternionModel::State;
  struct Reference {
    Vec3 position = Vec3::Zero();
    double window = 2.0;  // final window [s]
  };

  void reset(const Reference& ref, double duration) {
    *this = FlightMetrics{};
    ref_ = ref;
    window_start_ = duration - ref.window;
  }

  void add(double t, const State& x) {
    const Vec3 e = x.head<3>() - ref_.position;
    const double tilt = model::tilt_angle(x.segment<4>(9));
    if (x[2] < min_altitude) {
      min_altitude = x[2];
      min_altitude_t = t;
    }
    max_tilt_deg = std::max(max_tilt_deg, tilt * 180.0 / kPi);
    if (t >= window_start_ - 1e-9) {
      if (!window_started_) {
        window_started_ = true;
        window_first_position_ = x.head<3>();
        window_first_t_ = t;
      }
      window_max_horizontal_error = std::max(window_max_horizontal_error, e.head<2>().norm());
      window_max_vertical_error = std::max(window_max_vertical_error, std::abs(e[2]));
      window_max_tilt_deg = std::max(window_max_tilt_deg, tilt * 180.0 / kPi);
      if (t > window_first_t_)
        window_mean_drift = (x.head<3>() - window_first_position_).norm() / (t - window_first_t_);
    }
    final_position_error = e.norm();
    final_tilt_deg = tilt * 180.0 / kPi;
  }

  bool window_reached() const { return window_started_; }

  double min_altitude = std::numeric_limits<double>::infinity();
  double min_altitude_t = 0.0;
  double max_tilt_deg = 0.0;
  double final_position_error = 0.0;
  double final_tilt_deg = 0.0;
  double window_max_horizontal_error = 0.0;
  double window_max_vertical_error = 0.0;
  double window_max_tilt_deg = 0.0;
  double window_mean_drift = 0.0;  // |p(end) - p(window start)| / window length [m/s]

 private:
  Reference ref_;
  double window_start_ = 0.0;
  bool window_started_ = false;
  Vec3 window_first_position_ = Vec3::Zero();
  double window_first_t_ = 0.0;
};

/// Figures over a window [t_from, t_to] of a run, e.g. the seconds after a rotor failure (did the
/// vehicle lose control?) or after a controller switch (did it hold its position?). Altitude drop
/// is measured from the altitude at the window's first sample; errors from the reference.
class WindowMetrics {
 public:
  using State = model::QuaternionModel::State;
  struct Spec {
    std::string name;
    double t_from = 0.0, t_to = 0.0;
    Vec3 reference = Vec3::Zero();
    double altitude_drop_limit = std::numeric_limits<double>::infinity();  // [m]
    double tilt_limit_deg = std::numeric_limits<double>::infinity();
  };

  explicit WindowMetrics(const Spec& spec) : spec(spec) {}

  void add(double t, const State& x) {
    if (t < spec.t_from - 1e-9 || t > spec.t_to + 1e-9) return;
    constexpr double kDeg = 180.0 / kPi;
    if (!started) {
      started = true;
      t_first = t;
      start_altitude = x[2];
    }
    t_last = t;
    const Vec3 e = x.head<3>() - spec.reference;
    const double drop = start_altitude - x[2];
    const double tilt = model::tilt_angle(x.segment<4>(9)) * kDeg;
    if (drop > max_altitude_drop) max_altitude_drop = drop, max_altitude_drop_t = t;
    if (tilt > max_tilt_deg) max_tilt_deg = tilt, max_tilt_t = t;
    max_vertical_error = std::max(max_vertical_error, std::abs(e[2]));
    max_horizontal_error = std::max(max_horizontal_error, e.head<2>().norm());
    if (std::isnan(altitude_drop_exceeded_t) && drop > spec.altitude_drop_limit) altitude_drop_exceeded_t = t;
    if (std::isnan(tilt_exceeded_t) && tilt > spec.tilt_limit_deg) tilt_exceeded_t = t;
  }

  /// Whether the run reached the end of the window (it may have ended early): the last sample
  /// at or before t_to is less than one sample period dt from it.
  bool complete(double dt) const { return started && t_last > spec.t_to - dt - 1e-9; }

  Spec spec;
  bool started = false;
  double t_first = 0.0, t_last = 0.0;
  double start_altitude = 0.0;
  double max_altitude_drop = -std::numeric_limits<double>::infinity(), max_altitude_drop_t = 0.0;
  double max_tilt_deg = 0.0, max_tilt_t = 0.0;
  double max_vertical_error = 0.0, max_horizontal_error = 0.0;
  double altitude_drop_exceeded_t = std::numeric_limits<double>::quiet_NaN();  // first time over the limit
  double tilt_exceeded_t = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace hexmpc::sim
