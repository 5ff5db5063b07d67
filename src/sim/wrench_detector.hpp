#pragma once
// A model-based rotor-failure detector (issue 27): it compares the wrench the vehicle shows with
// the wrench the commands predict through the rotor effectiveness of Eq. (3) and (8), in the
// controller's model of the airframe (the true vehicle's /plant is hidden from it).
//
// Residuals, each a first-order filter of gain K (1/s) of (measured - predicted):
//  - torque: the momentum observer r = K (J w - J w_0 - int (T u - w x J w - D w + r) dt) of
//    Euler's equation (6), w from the gyro (no differentiation);
//  - thrust: r_T' = K (m a_z - sum(u) - r_T), a_z the accelerometer's specific force along body z.
// Predicted thrusts are the commands clipped to [u_min, u_max] times the efficiency isolated so
// far, through the detector's own rotor lag when it models one.
//
// Decision: the statistic g = || [r_T / thrust_scale, r / torque_scale] || over the threshold for
// `persistence` seconds. Isolation: every hypothesis of 1 to 3 rotors not yet stopped is fitted by
// least squares (projected: a loss outside [0, 1] is clamped and the rest solved again, at most
// three passes, close to but not always the bounded optimum), residual ~ -sum_i B_i u_i delta_i with each
// loss delta_i in [0, 1]. The fewest rotors whose best set leaves a misfit within `misfit_floor` (noise: a
// healthy flight's statistic) are taken; when no size does, a larger set is taken only when it leaves less
// than 1 / hypothesis_margin of the best smaller set's misfit. An efficiency 1 - delta below `stop_below`
// counts as a stop. After an isolation the observer restarts from the reading, with the isolated efficiencies
// in its prediction, and watches for the next failure.
//
// One sample cannot separate every multi-rotor hypothesis: the effectiveness matrix is 4 x 6, so
// any three rotors' columns can fit most residuals. The hypothesis margin favours the fewest
// rotors; a simultaneous double or triple failure may be isolated as fewer rotors at first and
// completed by the next isolation. At equal thrusts an opposite pair (1-4, 2-5, 3-6) gives no
// torque and no thrust difference from another: {3, 5, 6} and {1, 4, 5} leave the same wrench.
// Such a tie is broken only by the commands moving apart, so when the runner-up of the chosen size
// is within ambiguity_gap the decision waits (up to ambiguity_wait) for it. A guess (an isolation
// that waited out the wait) can be revised: the controller it starts never commands the rotors it
// believes stopped, so a wrong guess shows as the true rotors' commanded thrust missing; when a set
// of as many rotors as the guess added fits that within misfit_floor, better than any addition, it
// replaces the guess (Isolation::revises).
#include <array>
#include <cstdint>

#include "model/airframe.hpp"
#include "sim/detection_parts.hpp"
#include "sim/failure_detector.hpp"

namespace hexmpc::sim {

struct WrenchDetectorSettings {
  double threshold = 5.0;            // on the normalised statistic g
  double persistence = 0.01;         // [s] g above the threshold this long before an isolation
  double observer_gain = 200.0;      // K [1/s] of both residual filters
  double thrust_scale = 1.0;         // [N] what one unit of g is in thrust
  double torque_scale = 0.05;        // [N m] and in torque
  double rotor_time_constant = 0.0;  // [s] the detector's own model of a rotor lag (0: none)
  double stop_below = 0.3;           // an isolated efficiency below this is a stop
  double misfit_floor = 2.0;  // a set that leaves at most this misfit (in g) is taken, fewest rotors first
  double hypothesis_margin = 3.0;  // >= 1: else, how much better a larger set must fit
  /// Two sets of as many rotors whose misfits differ by less than this (in g) are ambiguous: the
  /// decision waits, up to ambiguity_wait, for the commands to tell them apart (0: never waits).
  /// From hover (results/detection) a set with an opposite pair has a gap below 0.6 at the first
  /// chance to isolate and a triple separates beyond 1 within 26 ms; every other set's gap is above 2.4.
  double ambiguity_gap = 1.0;
  double ambiguity_wait = 0.05;  // [s]
  int max_stopped = 3;           // stopped rotors in all, at most
};

/// Throws ParameterError naming the field (relative to /detector) when a setting is out of range.
void validate(const WrenchDetectorSettings& s);

class WrenchDetector final : public FailureDetector {
 public:
  WrenchDetector(const model::Airframe& model, const WrenchDetectorSettings& settings, double dt);

  std::string name() const override { return "wrench"; }
  bool observe(const DetectorInput& in) override;
  const std::vector<Isolation>& isolations() const override { return isolations_; }
  const std::vector<Alarm>& alarms() const override { return watch_.alarms(); }
  TraceSchema trace_columns() const override { return columns(); }
  static TraceSchema columns();
  void trace_values(RowCursor& out) const override;
  Report figures() const override;

  /// The residuals of the last sample: thrust [N], torque [N m], and the statistic.
  double thrust_residual() const { return r_thrust_; }
  const Vec3& torque_residual() const { return r_torque_; }
  double statistic() const { return statistic_; }

 private:
  void restart(const Vec3& w);
  // Takes the isolation: the prediction's efficiencies (and its lag state) follow it, the observer restarts.
  void accept(const Isolation& iso, const Vec3& w);
  // The best and the next-best set of each size (1..3) over the rotors not stopped yet.
  struct Ranking {
    std::array<double, 4> misfit{}, runner_up_misfit{};
    std::array<unsigned, 4> best{}, runner_up{};  // bit i: rotor i + 1
    std::array<std::array<double, kRotorCount>, 4> delta{};
    std::size_t chosen = 0;  // the size the rule of misfit_floor and hypothesis_margin takes
  };
  // Over the rotors neither in `before` nor predicted at 0, at most `room` more.
  void rank(const model::RotorFailure& before, int room, Ranking& out) const;
  // The isolation of the ranking's choice on top of `before`; `base` is each rotor's efficiency
  // before it (a revision's withdrawn guess counts as working again).
  Isolation isolate(double t, const Ranking& r, const model::RotorFailure& before,
                    const std::array<double, kRotorCount>& base) const;
  // The least-squares losses of the rotors of `mask` for the present residual, each in [0, 1];
  // returns the misfit left (in units of g).
  double fit(unsigned mask, std::array<double, kRotorCount>& delta) const;

  model::Airframe model_;
  WrenchDetectorSettings s_;
  double dt_;
  PredictedThrusts prediction_;  // over the sample that just ended (after the lag)
  AlarmWatch watch_;
  Eigen::Matrix<double, 4, kRotorCount> effectiveness_;  // [1 ... 1; T of (3)]: thrust and torque per thrust
  std::array<double, kRotorCount> efficiency_{1, 1, 1, 1, 1, 1};
  bool started_ = false;
  Vec3 momentum_start_ = Vec3::Zero(), integral_ = Vec3::Zero(), w_previous_ = Vec3::Zero();
  Vec3 r_torque_ = Vec3::Zero();
  double r_thrust_ = 0.0, statistic_ = 0.0;
  double ambiguous_since_ = -1.0;  // < 0: not waiting on an ambiguity
  double next_rank_t_ = 0.0;       // while waiting, the next sample that ranks the sets again
  // The last isolation, when it was a guess (it waited out ambiguity_wait): the rotors it added and
  // the stopped set before it. A later residual that those rotors' twins explain revises it.
  unsigned guessed_ = 0u;
  model::RotorFailure before_guess_;
  static constexpr double kAmbiguityRecheck = 0.005;  // [s]
  std::vector<Isolation> isolations_;
};

}  // namespace hexmpc::sim
