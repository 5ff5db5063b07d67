#pragma once
// The true system: the quaternion model (8) integrated by SUNDIALS CVODE under zero-order-hold
// thrusts. CVODE stops exactly at every sample boundary (CVodeSetStopTime) and is re-initialised
// wherever the input jumps, so no step straddles a discontinuity.
#include <memory>
#include <stdexcept>
#include <string>

#include "model/airframe.hpp"
#include "model/named_enum.hpp"
#include "model/quaternion_model.hpp"

namespace hexmpc::sim {

enum class IntegratorMethod { adams, bdf };
/// Their scenario names (/simulation/integrator/method).
inline constexpr NameTable<IntegratorMethod, 2> kIntegratorMethodNames{
    {{IntegratorMethod::adams, "adams"}, {IntegratorMethod::bdf, "bdf"}}};

struct IntegratorSettings {
  IntegratorMethod method = IntegratorMethod::adams;  // Adams-Moulton: the plant is not stiff
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps = 100000;  // per sample interval
};

/// CVODE failed. `flag` is CVODE's return code, `flag_name` its symbolic name.
class IntegratorError : public std::runtime_error {
 public:
  IntegratorError(int flag, std::string flag_name, double t, const std::string& what)
      : std::runtime_error(what), flag_(flag), flag_name_(std::move(flag_name)), t_(t) {}
  int flag() const { return flag_; }
  const std::string& flag_name() const { return flag_name_; }
  double t() const { return t_; }

 private:
  int flag_;
  std::string flag_name_;
  double t_;
};

class CvodePlant {
 public:
  using State = model::QuaternionModel::State;

  /// One SUNContext per plant, so plants in different threads share nothing.
  CvodePlant(const model::Airframe& airframe, const IntegratorSettings& settings, double t0, const State& x0);
  ~CvodePlant();
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  /// Integrates from t() to t_next with thrusts u held constant. Throws IntegratorError.
  void advance(double t_next, const Thrusts& u);

  double t() const { return t_; }
  const State& state() const { return x_; }
  long steps() const;         // CVODE's internal steps so far, over every reinitialisation
  long reinitialisations() const { return reinits_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_;
  State x_;
  long reinits_ = 0;
  long steps_before_reinit_ = 0;  // CVodeGetNumSteps counts from the last CVodeReInit only
};

/// A classical fixed-step RK4 of the same model under the same held input, for checking CVODE.
CvodePlant::State rk4_advance(const model::QuaternionModel& m, const CvodePlant::State& x, const Thrusts& u,
                              double duration, int substeps);

}  // namespace hexmpc::sim
