#include "sim/plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "model/attitude.hpp"
#include "model/errors.hpp"

namespace hexmpc::sim {

namespace {

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "CV_UNKNOWN";
  std::free(name);
  return s;
}

std::string explain(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return "too many internal steps in one sample (raise simulation.integrator.max_steps)";
    case CV_TOO_MUCH_ACC:
      return "the requested accuracy cannot be met (loosen rtol/atol)";
    case CV_ERR_FAILURE:
      return "repeated error-test failures (the state is probably blowing up)";
    case CV_CONV_FAILURE:
      return "repeated nonlinear-solver convergence failures";
    case CV_RHSFUNC_FAIL:
      return "the state became non-finite";
    case CV_FIRST_RHSFUNC_ERR:
      return "the state is non-finite at the start of the sample";
    case CV_ILL_INPUT:
      return "an illegal input to CVODE";
    case CV_MEM_FAIL:
      return "memory allocation failed";
    default:
      return "CVODE failed";
  }
}

}  // namespace

struct CvodePlant::Impl {
  model::Airframe airframe;      // the true one (scales applied)
  model::QuaternionModel model;  // of it
  double inverse_mass;
  Thrusts efficiency;
  bool lag;                  // six thrust states after the 13 of (8)
  double inverse_tau = 0.0;  // 1 / tau
  double rate_limit = 0.0;   // 0: none
  sunindextype n;            // 13 or 19
  Thrusts set = Thrusts::Constant(std::numeric_limits<double>::quiet_NaN());  // efficiency * command
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  bool disturbed = false;  // force or torque non-zero this sample
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  std::string last_message;
  bool started = false;
  bool must_reinit = false;  // y was changed outside CVODE (projection)

  explicit Impl(const PlantSettings& p)
      : airframe(p.true_airframe()),
        model(airframe),
        inverse_mass(1.0 / airframe.mass()),
        efficiency(Eigen::Map<const Thrusts>(p.efficiency.data())),
        lag(p.has_rotor_lag()),
        inverse_tau(lag ? 1.0 / p.rotors.time_constant : 0.0),
        rate_limit(p.rotors.rate_limit),
        n(lag ? model::QuaternionModel::nx + kRotorCount : model::QuaternionModel::nx) {}

  // (8) with the rotors' thrusts and the external force and torque; the lag tau T_dot = T_set - T.
  static int rhs(realtype /*t*/, N_Vector yv, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    const double* y = N_VGetArrayPointer(yv);
    double* dy = N_VGetArrayPointer(ydot);
    Eigen::Map<const State> x(y);
    if (!x.allFinite()) return -1;
    const Thrusts thrust =
        self->lag ? Thrusts(Eigen::Map<const Thrusts>(y + model::QuaternionModel::nx)) : self->set;
    State out;
    self->model.f(x, thrust, out);
    if (self->disturbed) {
      out.segment<3>(3) += self->inverse_mass * self->force;
      out.segment<3>(6) += self->airframe.inertia_inverse() * self->torque;
    }
    Eigen::Map<State>{dy} = out;
    if (self->lag) {
      for (int i = 0; i < kRotorCount; ++i) {
        double rate = (self->set[i] - thrust[i]) * self->inverse_tau;
        if (self->rate_limit > 0.0) rate = std::clamp(rate, -self->rate_limit, self->rate_limit);
        dy[model::QuaternionModel::nx + i] = rate;
      }
    }
    return out.allFinite() ? 0 : -1;
  }

  static void on_error(int /*code*/, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_message = std::string(module) + "::" + function + ": " + msg;
  }

  void check(int flag, const char* what) {
    if (flag < 0)
      throw IntegratorError(flag, flag_name(flag), 0.0, std::string("CVODE set-up failed in ") + what);
  }

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (NLS) SUNNonlinSolFree(NLS);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

bool DisturbanceSettings::active() const {
  const auto nonzero = [](const std::array<double, 3>& v) {
    return v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0;
  };
  return nonzero(force) || nonzero(torque) || force_noise_std > 0.0 || torque_noise_std > 0.0;
}

PlantSettings PlantSettings::ideal(const model::AirframeParameters& a) {
  PlantSettings p;
  p.airframe = a;
  return p;
}

model::AirframeParameters PlantSettings::true_airframe() const {
  model::AirframeParameters a = airframe;
  a.mass *= mass_scale;
  a.inertia *= inertia_scale;
  return a;
}

void validate(const PlantSettings& p) {
  if (!(std::isfinite(p.mass_scale) && p.mass_scale > 0.0))
    throw ParameterError("/mass_scale", "expected a scale > 0");
  if (!(std::isfinite(p.inertia_scale) && p.inertia_scale > 0.0)) {
    throw ParameterError("/inertia_scale", "expected a scale > 0");
  }
  model::Airframe check(p.true_airframe());  // throws ParameterError("/mass", ...) etc.
  for (std::size_t i = 0; i < p.efficiency.size(); ++i) {
    const double e = p.efficiency[i];
    if (!(std::isfinite(e) && e > 0.0 && e <= 1.0)) {
      std::ostringstream os;
      os << "expected a thrust efficiency in (0, 1] for rotor " << i + 1 << ", got " << e;
      throw ParameterError("/efficiency/" + std::to_string(i), os.str());
    }
  }
  const RotorDynamics& r = p.rotors;
  if (!(std::isfinite(r.time_constant) && r.time_constant >= 0.0)) {
    throw ParameterError("/rotor_time_constant", "expected a time constant >= 0 [s] (0: no lag)");
  }
  if (!(std::isfinite(r.rate_limit) && r.rate_limit >= 0.0)) {
    throw ParameterError("/thrust_rate_limit", "expected a rate limit >= 0 [N/s] (0: none)");
  }
  if (r.rate_limit > 0.0 && r.time_constant == 0.0) {
    throw ParameterError("/thrust_rate_limit",
                         "a thrust rate limit needs a rotor lag: give /plant/rotor_time_constant > 0");
  }
  const DisturbanceSettings& d = p.disturbance;
  for (double v : {d.force[0], d.force[1], d.force[2], d.torque[0], d.torque[1], d.torque[2]}) {
    if (!std::isfinite(v)) throw ParameterError("/disturbance", "expected finite forces and torques");
  }
  if (!(d.force_noise_std >= 0.0) || !std::isfinite(d.force_noise_std)) {
    throw ParameterError("/disturbance/force_noise_std", "expected a standard deviation >= 0 [N]");
  }
  if (!(d.torque_noise_std >= 0.0) || !std::isfinite(d.torque_noise_std)) {
    throw ParameterError("/disturbance/torque_noise_std", "expected a standard deviation >= 0 [N m]");
  }
  if (!(d.correlation_time >= 0.0) || !std::isfinite(d.correlation_time)) {
    throw ParameterError("/disturbance/correlation_time", "expected a correlation time >= 0 [s] (0: white)");
  }
}

CvodePlant::CvodePlant(const model::Airframe& airframe, const IntegratorSettings& s, double t0,
                       const State& x0)
    : CvodePlant(PlantSettings::ideal(airframe.parameters()), s, t0, x0) {}

CvodePlant::CvodePlant(const PlantSettings& plant, const IntegratorSettings& s, double t0, const State& x0)
    : impl_(nullptr), t_(t0), x_(x0), quaternion_projection_(plant.quaternion_projection) {
  validate(plant);
  impl_ = std::make_unique<Impl>(plant);
  Impl& m = *impl_;
  m.check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(m.n, m.ctx);
  double* y = N_VGetArrayPointer(m.y);
  Eigen::Map<State>{y} = x0;
  if (m.lag) Eigen::Map<Thrusts>(y + model::QuaternionModel::nx).setZero();  // set at the first sample
  const bool bdf = s.method == IntegratorMethod::bdf;
  m.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, m.ctx);
  if (!m.mem) throw IntegratorError(CV_MEM_FAIL, "CV_MEM_FAIL", t0, "CVodeCreate failed");
  m.check(CVodeSetErrHandlerFn(m.mem, &Impl::on_error, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.mem, &Impl::rhs, t0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  m.check(CVodeSStolerances(m.mem, s.rtol, s.atol), "CVodeSStolerances");
  m.check(CVodeSetMaxNumSteps(m.mem, s.max_steps), "CVodeSetMaxNumSteps");
  if (bdf) {
    // Newton iteration with a dense difference-quotient Jacobian.
    m.A = SUNDenseMatrix(m.n, m.n, m.ctx);
    m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
    m.check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
  } else {
    // Functional (fixed-point) iteration: the usual pairing with Adams-Moulton for non-stiff systems.
    m.NLS = SUNNonlinSol_FixedPoint(m.y, 0, m.ctx);
    m.check(CVodeSetNonlinearSolver(m.mem, m.NLS), "CVodeSetNonlinearSolver");
  }
}

CvodePlant::~CvodePlant() = default;

long CvodePlant::steps() const {
  long n = 0;
  CVodeGetNumSteps(impl_->mem, &n);
  return steps_before_reinit_ + n;
}

Vec3 CvodePlant::specific_force(const Thrusts& u, const Vec3& force) const {
  const Mat3 R = model::rotation_matrix(x_.segment<4>(9));
  return impl_->inverse_mass * (Vec3(0.0, 0.0, rotor_thrusts(u).sum()) + R.transpose() * force);
}

Thrusts CvodePlant::rotor_thrusts(const Thrusts& u) const {
  const Impl& m = *impl_;
  if (m.lag && m.started)
    return Eigen::Map<const Thrusts>(N_VGetArrayPointer(m.y) + model::QuaternionModel::nx);
  return m.efficiency.cwiseProduct(u);
}

void CvodePlant::advance(double t_next, const Thrusts& u, const Vec3& force, const Vec3& torque) {
  Impl& m = *impl_;
  if (!(t_next > t_)) {
    std::ostringstream os;
    os << "plant asked to advance from t = " << t_ << " to t = " << t_next;
    throw IntegratorError(CV_ILL_INPUT, "CV_ILL_INPUT", t_, os.str());
  }
  const Thrusts set = m.efficiency.cwiseProduct(u);
  if (!m.started && m.lag) {
    // The rotors start spun up to their first set-point: no start-up transient of the lag.
    Eigen::Map<Thrusts>(N_VGetArrayPointer(m.y) + model::QuaternionModel::nx) = set;
    m.check(CVodeReInit(m.mem, t_, m.y), "CVodeReInit");
  }
  if (m.started && (m.must_reinit || set != m.set || force != m.force || torque != m.torque)) {
    // The input jumps here (or projection moved the state): restart the multistep method from the
    // current state. CVODE's step counter restarts with it, so the steps so far are kept first.
    long n = 0;
    CVodeGetNumSteps(m.mem, &n);
    steps_before_reinit_ += n;
    m.check(CVodeReInit(m.mem, t_, m.y), "CVodeReInit");
    ++reinits_;
  }
  m.started = true;
  m.must_reinit = false;
  m.set = set;
  m.force = force;
  m.torque = torque;
  m.disturbed = !force.isZero(0.0) || !torque.isZero(0.0);
  CVodeSetStopTime(m.mem, t_next);
  realtype t_reached = t_;
  const int flag = CVode(m.mem, t_next, m.y, &t_reached, CV_NORMAL);
  if (flag < 0) {
    std::ostringstream os;
    os << "plant integration failed at t = " << t_reached << " (sample [" << t_ << ", " << t_next
       << "]): " << explain(flag) << " [" << flag_name(flag) << "]";
    if (!m.last_message.empty()) os << "; CVODE says: " << m.last_message;
    throw IntegratorError(flag, flag_name(flag), t_reached, os.str());
  }
  t_ = t_next;
  double* y = N_VGetArrayPointer(m.y);
  Eigen::Map<Vec4> q(y + 9);
  const double norm = q.norm();
  max_norm_error_ = std::max(max_norm_error_, std::abs(norm - 1.0));
  if (quaternion_projection_ && norm != 1.0) {
    // Projection onto |q| = 1 at the sample boundary, then a restart from the projected state.
    // (CVODE's own CVodeSetProjFn serves BDF only; Adams-Moulton is the default here.)
    q /= norm;
    m.must_reinit = true;
  }
  x_ = Eigen::Map<const State>(y);
}

CvodePlant::State rk4_advance(const model::QuaternionModel& m, const CvodePlant::State& x0, const Thrusts& u,
                              double duration, int substeps) {
  const double h = duration / substeps;
  CvodePlant::State x = x0, k1, k2, k3, k4;
  for (int i = 0; i < substeps; ++i) {
    m.f(x, u, k1);
    m.f(x + 0.5 * h * k1, u, k2);
    m.f(x + 0.5 * h * k2, u, k3);
    m.f(x + h * k3, u, k4);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

}  // namespace hexmpc::sim
