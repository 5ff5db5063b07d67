#pragma once
// The C/GMRES controller of Algorithm 1 behind the Controller seam, for either attitude model.
// At the first sample it solves (17) (step 1); at every sample it applies u(t) = u_0(t) (step 2)
// and advances U to t + dt from the measured state (steps 3-4). Only update() is timed.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ocp/problem.hpp"
#include "sim/cgmres_report.hpp"
#include "sim/controller.hpp"
#include "solver/cgmres_solver.hpp"

namespace hexmpc::sim {

namespace detail {
template <class Model, class = void>
struct singular_at_pitch90 : std::false_type {};
template <class Model>
struct singular_at_pitch90<Model, std::void_t<decltype(Model::kSingularAtPitch90)>>
    : std::bool_constant<Model::kSingularAtPitch90> {};
}  // namespace detail

class CgmresControllerBase : public Controller {
 public:
  const CgmresReport& report() const { return report_; }
  std::vector<ControllerPhase> phases() const override {
    return {{name(), report_figures(report_), &report_.update_us, 0.0, std::nullopt,
             &report_.update_evaluations, report_timing(report_)}};
  }
  TraceSchema trace_columns() const override { return columns_; }
  void trace_values(RowCursor& out) const override {
    for (int i = 0; i < kRotorCount; ++i) out.put(last_dummy_[i]);
    out.put(last_opt_error_);
    out.put(last_update_us_);
    if (gmres_tolerance_) out.put(last_gmres_iterations_);
    if (with_corrections_) {
      out.put(last_newton_steps_);
      out.put(last_corrected_opt_error_);
    }
    if (multiple_shooting_) out.put(last_defect_norm_);
    if (report_.settings.prediction_diagnostics) {
      for (double v : last_diagnostics_) out.put(v);
    }
  }

 protected:
  explicit CgmresControllerBase(const solver::SolverSettings& settings, std::string_view dummy_unit)
      : columns_(cgmres_trace_columns(settings, dummy_unit)),
        with_corrections_(solver::corrections_enabled(settings)),
        multiple_shooting_(settings.shooting == solver::Shooting::multiple),
        gmres_tolerance_(settings.gmres_tolerance > 0.0) {
    report_.settings = settings;
  }
  CgmresReport report_;
  TraceSchema columns_;
  bool with_corrections_, multiple_shooting_, gmres_tolerance_;
  Thrusts last_dummy_ = Thrusts::Zero();
  double last_opt_error_ = 0.0, last_update_us_ = 0.0, last_gmres_iterations_ = 0.0;
  double last_newton_steps_ = 0.0, last_corrected_opt_error_ = 0.0;
  double last_defect_norm_ = 0.0;  // multiple shooting: ||(F_X, F_Lambda)|| at the update's start
  std::array<double, 3> last_diagnostics_{0.0, 0.0, 0.0};  // T(t), max and min |q_i| (NaN: Euler model)
};

template <class Model, class Bounds = ocp::DummyInputBounds>
class CgmresController final : public CgmresControllerBase {
 public:
  using Problem = ocp::Problem<Model, Bounds>;

  CgmresController(const model::Airframe& airframe, const model::RotorFailure& failure,
                   const ocp::CostWeights& weights, const ocp::References& references,
                   const solver::SolverSettings& settings, long expected_updates,
                   const Bounds& bounds = Bounds(), const model::ModelSettings& model_settings = {})
      : CgmresControllerBase(settings, Bounds::dummy_unit),
        problem_(Model(airframe, model_settings), ocp::ThrustBounds(airframe), failure, weights, references,
                 bounds),
        solver_(problem_, settings) {
    report_.model = std::string(Model::name);
    report_.bounds = std::string(Bounds::name);
    report_.stage_layout = std::string(Bounds::stage_layout);
    report_.decision_dimension = solver_.decision_dimension();
    report_.working_rotors = problem_.working_count();
    const auto reserved = static_cast<std::size_t>(std::max(0L, expected_updates));
    report_.update_us.reserve(reserved);
    report_.update_path.reserve(reserved);
    report_.update_evaluations.reserve(reserved);
  }

  std::string name() const override { return "cgmres-" + std::string(Model::name); }

  /// Algorithm 1 at the sample t: the start-up solve of (17) at the first (step 1), u(t) = u_0(t)
  /// (step 2), and U advanced to t + dt from the measured state (steps 3-4).
  ControlOutput control(double t, const State& measured) override {
    const typename Model::State x = Model::from_plant_state(measured);
    ControlOutput out;
    track_closest_pitch(t, x);
    if (!started_ && !start(t, x, out)) return out;
    const auto t0 = std::chrono::steady_clock::now();
    long correction_evaluations = 0;
    if (solver_.settings().method == solver::Method::converged &&
        !converge(t, x, out, correction_evaluations))
      return out;
    out.thrusts = solver_.control();  // u(t) = u_0(t), step 2
    last_dummy_ = solver_.dummy_inputs();
    if (report_.settings.prediction_diagnostics) record_prediction(t, x);
    const solver::UpdateResult r = solver_.update(t, x);  // U(t + dt), steps 3-4
    last_update_us_ =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    record_update(t, r, correction_evaluations);
    if (r.status != solver::UpdateStatus::ok) return fail_update(out, t, x, r);
    return out;
  }

  /// A failed Euler-model update is reported as singular, not merely diverged, when the measured
  /// pitch during the run or the last prediction came this close to +-90 degrees, where
  /// 1/cos(pitch) in W(eta)^-1 of (B.14) exceeds 11.5.
  static constexpr double kEulerSingularMarginDeg = 5.0;

 private:
  /// Visits x_0 = x0 and the states x_1..x_N predicted by (12a) from it with the current U (the
  /// single-shooting prediction, whatever the solver's shooting), as visit(i, x_i); stops early,
  /// returning the stage, where the model reports a singular state (else -1). Outside the timed
  /// update: for diagnostics and failure messages only.
  template <class Visit>
  int for_each_predicted_state(double t, const typename Model::State& x0, Visit visit) const {
    const int N = solver_.settings().N, m = problem_.stage_dimension();
    const double dtau = solver_.horizon_length(t) / N;
    typename Model::State x = x0, dx;
    visit(0, x);
    for (int i = 0; i < N; ++i) {
      if (problem_.dynamics(x, solver_.decision().segment(i * m, m), dx) != model::ModelStatus::ok) return i;
      x += dtau * dx;
      visit(i + 1, x);
    }
    return -1;
  }

  /// The predicted pitch closest to +-90 degrees along the horizon (12a) from x with the current U,
  /// and its stage (the stage where the model turned singular, if it did).
  std::pair<double, int> closest_predicted_pitch(double t, const typename Model::State& x0) const {
    double worst = x0[Model::kAttitude + 1];
    int worst_stage = 0;
    double last = worst;
    const int singular = for_each_predicted_state(t, x0, [&](int i, const typename Model::State& x) {
      last = x[Model::kAttitude + 1];
      if (std::abs(std::cos(last)) < std::abs(std::cos(worst))) {
        worst = last;
        worst_stage = i;
      }
    });
    if (singular >= 0) return {last, singular};
    return {worst, worst_stage};
  }

  /// The diagnostics columns: T(t) and the range of |q_i| along the prediction (12a) of the U
  /// applied at t (not timed).
  void record_prediction(double t, const typename Model::State& x0) {
    last_diagnostics_ = {solver_.horizon_length(t), std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::quiet_NaN()};
    if constexpr (Model::kUnitQuaternionAttitude) {
      double hi = 0.0, lo = std::numeric_limits<double>::infinity();
      for_each_predicted_state(t, x0, [&](int, const typename Model::State& x) {
        const double n = x.template segment<4>(Model::kAttitude).norm();
        hi = std::max(hi, n);
        lo = std::min(lo, n);
      });
      last_diagnostics_[1] = hi;
      last_diagnostics_[2] = lo;
    }
  }

  /// Euler model: the measured pitch nearest +-90 degrees so far, for the failure message.
  void track_closest_pitch(double t, const typename Model::State& x) {
    if constexpr (detail::singular_at_pitch90<Model>::value) {
      if (std::abs(std::cos(x[Model::kAttitude + 1])) < std::abs(std::cos(closest_pitch_))) {
        closest_pitch_ = x[Model::kAttitude + 1];
        closest_pitch_t_ = t;
      }
    }
  }

  /// Step 1: the Newton solve of (17) at the first sample. False (and `out` failed) when it fails.
  bool start(double t, const typename Model::State& x, ControlOutput& out) {
    started_ = true;
    report_.initial = solver_.initialize(t, x);
    if (report_.initial.status == solver::UpdateStatus::ok) return true;
    fail(out, t, report_.initial.status,
         "the start-up solve of (17) failed: " + std::string(solver::to_string(report_.initial.status)));
    return false;
  }

  /// The converged reference: F(U, x(t), t) = 0 to the tolerance first, and its u_0 at once.
  /// `evaluations` gets the F evaluations of its corrections.
  bool converge(double t, const typename Model::State& x, ControlOutput& out, long& evaluations) {
    const solver::SolverSettings& settings = solver_.settings();
    const solver::CorrectionResult c =
        solver_.correct(t, x, settings.solve_max_iterations, settings.solve_tolerance);
    evaluations = c.evaluations;
    report_.corrections.add(t, c);
    last_newton_steps_ = c.steps;
    last_corrected_opt_error_ = c.final_norm;
    if (std::isfinite(c.final_norm)) return true;
    fail(out, t, solver::UpdateStatus::non_finite,
         "converged reference at t = " + std::to_string(t) + ": ||F|| is not finite after " +
             std::to_string(c.steps) + " Newton steps");
    return false;
  }

  /// The update's figures into the per-sample columns and the run's report; the converged
  /// reference's corrections before it took correction_evaluations.
  void record_update(double t, const solver::UpdateResult& r, long correction_evaluations) {
    if (solver_.settings().method == solver::Method::continuation) {
      last_newton_steps_ = r.safeguard_fired ? r.correction.steps : 0;
      last_corrected_opt_error_ = r.safeguard_fired ? r.correction.final_norm : r.optimality_error;
      if (r.safeguard_fired) report_.corrections.add(t, r.correction);
    }
    if (r.step_limited) ++report_.step_limited;
    if (r.restarted) {
      if (report_.restarts++ == 0) report_.first_restart_t = t;
      report_.last_restart_t = t;
    }
    const bool converged = solver_.settings().method == solver::Method::converged;
    if (report_.largest_update_index < 0 ||
        last_update_us_ > report_.update_us[report_.largest_update_index]) {
      report_.largest_update_index = static_cast<long>(report_.update_us.size());
      report_.largest_update_t = t;
    }
    report_.update_us.push_back(last_update_us_);
    report_.update_path.push_back(converged ? solver::UpdatePath::converged : r.path);
    report_.update_evaluations.push_back(static_cast<std::int32_t>(r.evaluations + correction_evaluations));
    ++report_.updates;
    if (r.status == solver::UpdateStatus::ok) {  // (a failed update may stop before GMRES)
      report_.gmres.add(r.gmres);
      last_gmres_iterations_ = r.gmres.iterations;
    }
    last_opt_error_ = r.optimality_error;
    if (multiple_shooting_) {
      last_defect_norm_ = r.defect_norm;
      if (r.defect_norm > report_.max_defect_norm || !std::isfinite(r.defect_norm)) {
        report_.max_defect_norm = r.defect_norm;
        report_.max_defect_norm_t = t;
      }
    }
    if (r.optimality_error > report_.max_optimality_error || !std::isfinite(r.optimality_error)) {
      report_.max_optimality_error = r.optimality_error;
      report_.max_optimality_error_t = t;
    }
  }

  /// A failed update's status and message: where it went non-finite, or the residual limit; for
  /// the Euler model near +-90 degrees of pitch, the singularity of (B.14) named as the cause.
  ControlOutput& fail_update(ControlOutput& out, double t, const typename Model::State& x,
                             const solver::UpdateResult& r) {
    std::ostringstream os;
    os << "C/GMRES update at t = " << t << ": " << solver::to_string(r.status);
    if (r.status == solver::UpdateStatus::non_finite) {
      os << " in " << solver::to_string(r.non_finite);
      if (r.non_finite_stage >= 0) os << " at horizon stage " << r.non_finite_stage;
    }
    if (r.status == solver::UpdateStatus::residual_limit) {
      os << " (||F|| = " << r.optimality_error << " > residual_limit " << solver_.settings().residual_limit
         << ")";
    }
    if constexpr (detail::singular_at_pitch90<Model>::value) {
      const auto [pitch, stage] = closest_predicted_pitch(t, x);
      const double limit = std::sin(kEulerSingularMarginDeg * kPi / 180.0);
      if (std::abs(std::cos(pitch)) < limit || std::abs(std::cos(closest_pitch_)) < limit) {
        os << "; near the singularity of W(eta) (B.14) at pitch +-90 deg: the measured pitch reached "
           << closest_pitch_ * 180.0 / kPi << " deg at t = " << closest_pitch_t_ << " s, the last prediction "
           << pitch * 180.0 / kPi << " deg at horizon stage " << stage << " (1/cos(pitch) up to "
           << 1.0 / std::min(std::abs(std::cos(pitch)), std::abs(std::cos(closest_pitch_))) << ")";
        return fail(out, t, solver::UpdateStatus::model_singular, os.str());
      }
    }
    return fail(out, t, r.status, os.str());
  }

  ControlOutput& fail(ControlOutput& out, double, solver::UpdateStatus s, const std::string& message) {
    out.status =
        s == solver::UpdateStatus::model_singular ? ControllerStatus::singular : ControllerStatus::diverged;
    out.message = message;
    return out;
  }

  Problem problem_;
  solver::CgmresSolver<Problem> solver_;
  bool started_ = false;
  double closest_pitch_ = 0.0, closest_pitch_t_ = 0.0;  // Euler model: measured pitch nearest +-90 deg
};

}  // namespace hexmpc::sim
