#pragma once
// Flight figures accumulated along a run: extremes over the whole run and errors over a final
// window (used to judge recovery).
#include <limits>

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
    max_tilt_deg = std::max(max_tilt_deg, tilt * 180.0 / 3.14159265358979323846);
    if (t >= window_start_ - 1e-9) {
      if (!window_started_) {
        window_started_ = true;
        window_first_position_ = x.head<3>();
        window_first_t_ = t;
      }
      window_max_horizontal_error = std::max(window_max_horizontal_error, e.head<2>().norm());
      window_max_vertical_error = std::max(window_max_vertical_error, std::abs(e[2]));
      window_max_tilt_deg = std::max(window_max_tilt_deg, tilt * 180.0 / 3.14159265358979323846);
      if (t > window_first_t_) window_mean_drift = (x.head<3>() - window_first_position_).norm() / (t - window_first_t_);
    }
    final_position_error = e.norm();
    final_tilt_deg = tilt * 180.0 / 3.14159265358979323846;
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

}  // namespace hexmpc::sim
