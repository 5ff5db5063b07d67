#pragma once
// The C/GMRES controller of Algorithm 1 behind the Controller seam, for either attitude model.
// At the first sample it solves (17) (step 1); at every sample it applies u(t) = u_0(t) (step 2)
// and advances U to t + dt from the measured state (steps 3-4). Only update() is timed.
#include <chrono>
#include <memory>
#include <sstream>
#include <vector>

#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "model/state_conversion.hpp"
#include "ocp/problem.hpp"
#include "sim/controller.hpp"
#include "solver/cgmres_solver.hpp"

namespace hexmpc::sim {

/// Figures a C/GMRES run reports in its summary.
struct CgmresReport {
  std::string model;
  int decision_dimension = 0;
  int working_rotors = 0;
  solver::InitialResult initial;
  long updates = 0;
  double max_optimality_error = 0.0;
  double max_optimality_error_t = 0.0;
  std::vector<double> update_us;  // one per update, steady clock, reserved up front
};

class CgmresControllerBase : public Controller {
 public:
  const CgmresReport& report() const { return report_; }
  std::vector<std::string> extra_columns() const override {
    return {"u1_dummy", "u2_dummy", "u3_dummy", "u4_dummy", "u5_dummy", "u6_dummy", "opt_error", "update_us"};
  }
  void extra_values(double* out) const override {
    for (int i = 0; i < kRotorCount; ++i) out[i] = last_dummy_[i];
    out[6] = last_opt_error_;
    out[7] = last_update_us_;
  }

 protected:
  CgmresReport report_;
  Thrusts last_dummy_ = Thrusts::Zero();
  double last_opt_error_ = 0.0, last_update_us_ = 0.0;
};

template <class Model>
class CgmresController final : public CgmresControllerBase {
 public:
  using Problem = ocp::Problem<Model>;

  CgmresController(const model::Airframe& airframe, const model::RotorFailure& failure,
                   const ocp::CostWeights& weights, const ocp::References& references,
                   const solver::SolverSettings& settings, long expected_updates)
      : problem_(Model(airframe), ocp::ThrustBounds(airframe), failure, weights, references),
        solver_(problem_, settings) {
    report_.model = std::string(Model::name);
    report_.decision_dimension = solver_.decision_dimension();
    report_.working_rotors = problem_.working_count();
    report_.update_us.reserve(static_cast<std::size_t>(std::max(0L, expected_updates)));
  }

  std::string name() const override { return "cgmres-" + std::string(Model::name); }

  ControlOutput control(double t, const State& measured) override {
    const typename Model::State x = to_model_state(measured);
    ControlOutput out;
    if (!started_) {
      started_ = true;
      report_.initial = solver_.initialize(t, x);
      if (report_.initial.status != solver::UpdateStatus::ok) {
        return fail(out, t, report_.initial.status, "the start-up solve of (17) failed: " +
                                                        std::string(solver::to_string(report_.initial.status)));
      }
    }
    out.thrusts = solver_.control();  // u(t) = u_0(t), step 2
    last_dummy_ = solver_.dummy_inputs();
    const auto t0 = std::chrono::steady_clock::now();
    const solver::UpdateResult r = solver_.update(t, x);  // U(t + dt), steps 3-4
    last_update_us_ = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    report_.update_us.push_back(last_update_us_);
    ++report_.updates;
    last_opt_error_ = r.optimality_error;
    if (r.optimality_error > report_.max_optimality_error || !std::isfinite(r.optimality_error)) {
      report_.max_optimality_error = r.optimality_error;
      report_.max_optimality_error_t = t;
    }
    if (r.status != solver::UpdateStatus::ok) {
      std::ostringstream os;
      os << "C/GMRES update at t = " << t << ": " << solver::to_string(r.status);
      if (r.status == solver::UpdateStatus::non_finite) {
        os << " in " << solver::to_string(r.non_finite);
        if (r.non_finite_stage >= 0) os << " at horizon stage " << r.non_finite_stage;
      }
      if (r.status == solver::UpdateStatus::residual_limit) {
        os << " (||F|| = " << r.optimality_error << " > residual_limit " << solver_.settings().residual_limit << ")";
      }
      return fail(out, t, r.status, os.str());
    }
    return out;
  }

 private:
  static typename Model::State to_model_state(const State& xq) {
    if constexpr (std::is_same_v<Model, model::EulerModel>) {
      return model::to_euler_state(xq);
    } else {
      return xq;
    }
  }

  ControlOutput& fail(ControlOutput& out, double, solver::UpdateStatus s, const std::string& message) {
    out.status = s == solver::UpdateStatus::model_singular ? ControllerStatus::singular : ControllerStatus::diverged;
    out.message = message;
    return out;
  }

  Problem problem_;
  solver::CgmresSolver<Problem> solver_;
  bool started_ = false;
};

}  // namespace hexmpc::sim
