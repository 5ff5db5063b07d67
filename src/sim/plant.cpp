#include "sim/plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <sstream>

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
    case CV_TOO_MUCH_WORK: return "too many internal steps in one sample (raise simulation.integrator.max_steps)";
    case CV_TOO_MUCH_ACC: return "the requested accuracy cannot be met (loosen rtol/atol)";
    case CV_ERR_FAILURE: return "repeated error-test failures (the state is probably blowing up)";
    case CV_CONV_FAILURE: return "repeated nonlinear-solver convergence failures";
    case CV_RHSFUNC_FAIL: return "the state became non-finite";
    case CV_FIRST_RHSFUNC_ERR: return "the state is non-finite at the start of the sample";
    case CV_ILL_INPUT: return "an illegal input to CVODE";
    case CV_MEM_FAIL: return "memory allocation failed";
    default: return "CVODE failed";
  }
}

}  // namespace

struct CvodePlant::Impl {
  model::QuaternionModel model;
  Thrusts u = Thrusts::Constant(std::numeric_limits<double>::quiet_NaN());
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  std::string last_message;
  bool started = false;

  explicit Impl(const model::Airframe& a) : model(a) {}

  static int rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    Eigen::Map<const State> x(N_VGetArrayPointer(y));
    Eigen::Map<State> dx(N_VGetArrayPointer(ydot));
    if (!x.allFinite()) return -1;
    State out;
    self->model.f(x, self->u, out);
    dx = out;
    return out.allFinite() ? 0 : -1;
  }

  static void on_error(int /*code*/, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_message = std::string(module) + "::" + function + ": " + msg;
  }

  void check(int flag, const char* what) {
    if (flag < 0) throw IntegratorError(flag, flag_name(flag), 0.0, std::string("CVODE set-up failed in ") + what);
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

CvodePlant::CvodePlant(const model::Airframe& airframe, const IntegratorSettings& s, double t0, const State& x0)
    : impl_(std::make_unique<Impl>(airframe)), t_(t0), x_(x0) {
  Impl& m = *impl_;
  m.check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(model::QuaternionModel::nx, m.ctx);
  Eigen::Map<State>(N_VGetArrayPointer(m.y)) = x0;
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
    m.A = SUNDenseMatrix(model::QuaternionModel::nx, model::QuaternionModel::nx, m.ctx);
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

void CvodePlant::advance(double t_next, const Thrusts& u) {
  Impl& m = *impl_;
  if (!(t_next > t_)) {
    std::ostringstream os;
    os << "plant asked to advance from t = " << t_ << " to t = " << t_next;
    throw IntegratorError(CV_ILL_INPUT, "CV_ILL_INPUT", t_, os.str());
  }
  if (m.started && u != m.u) {
    // The held input jumps here: restart the multistep method from the current state. CVODE's
    // step counter restarts with it, so the steps so far are kept first.
    long n = 0;
    CVodeGetNumSteps(m.mem, &n);
    steps_before_reinit_ += n;
    CVodeReInit(m.mem, t_, m.y);
    ++reinits_;
  }
  m.started = true;
  m.u = u;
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
  x_ = Eigen::Map<const State>(N_VGetArrayPointer(m.y));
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
