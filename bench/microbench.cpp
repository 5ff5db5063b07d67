// Google Benchmark microbenchmarks of the C/GMRES pieces (issue 5). Run by scripts/run_microbench.sh,
// not by ctest.
//
//   BM_Update/<model>/case<c>/<preconditioner>  one CgmresSolver::update, N = 50, kmax = 5
//   BM_OptimalityResidual/<model>/case<c>       one evaluation of F(U, x, t) (13)
//   BM_GmresSolve/<model>/case<c>/fd_product    one MatrixFreeGmres::solve of (15) with the
//                                               forward-difference product dF/dU v (kmax + 1 F's)
//   BM_GmresSolve/diagonal/dim<n>               the same solve with a diagonal operator: GMRES's
//                                               own work (Arnoldi, Gram-Schmidt, Givens) alone
//   BM_UpdateFischerBurmeister/<model>/case<c>/stage_block   the same with the Fischer-Burmeister bounds
//   BM_ModelF, BM_ModelFxT, BM_ModelFuT /<model>/case1     f, (f_x)^T lambda, (f_u)^T lambda
//   BM_ModelAdjoint/<model>/case1                          both adjoint products in one pass
//   BM_HamiltonianX, BM_HamiltonianU /<model>/case1        Problem::hamiltonian_x / hamiltonian_u
//   BM_PredictionStage/<model>/case1                       the forward sweep's work per grid point
//   BM_OptimalityStageAndCostate/<model>/case1             the backward sweep's work per grid point
//   BM_PreconditionerFactor, BM_PreconditionerApply /case<c>   M^-1 of stage_block: form, apply
//   BM_WrenchDetectorObserve/healthy, /alarmed, /ambiguous   one sample of the failure detector (issue 27)
//   BM_EscDetectorObserve/healthy, /alarmed   one sample of the ESC detector (issue 27)
//
// The problems are built as io::make_controller builds them from a scenario that gives only the
// failure case: airframe of Table 4, weights and references of Tables 1-3 (paper_case_design),
// terminal weights = stage weights, x_ref = 0, q_ref = 1, the yaw-rate reference (22) for cases 4
// (-11.2 rad/s), 6 and 7 (w3bar of the Appendix B equilibrium), Table 5 solver settings.
//
// Every solver is started from a benign state x0, a 20 degree roll at rest (regular for the Euler
// model): initialize(0, x0), then kWarmUpUpdates = 200 updates at t_k = k dt along the same x0, so
// the horizon has grown (T(0.2 s) = 0.095 s) and U, U_dot are the continuation's, not the Newton
// start's. What is timed is update(t_w, x0) repeated at the frozen end point t_w = 0.2 s. An update
// does a fixed amount of work (kmax + 2 evaluations of F, kmax GMRES iterations; the only early exit
// is a lucky breakdown, which the gmres_iters counter would show), so this is the steady-state cost.
// Repeating the update at one (t, x) does not run away: it is the continuation (14) at a fixed
// point, U settles where zeta F balances the predicted drift of F; the opt_error counter (||F|| at
// the start of the last timed update) shows it stays bounded. A failed update in the timed loop
// marks the benchmark as an error.
//
// Why not a closed-loop warm-up (the quaternion model as plant, one RK4 step per update): tried
// first; from this x0 it hit residual_limit during the warm-up with stage_block in case 4 (both
// models, update 16) and the Euler model in case 6, and the Euler model without preconditioner in
// case 4 failed in the timed loop. A benchmark of the update's cost should not depend on that.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <type_traits>

#include "equilibrium/dynamic_equilibrium.hpp"
#include "io/paper_tables.hpp"
#include "model/airframe.hpp"
#include "model/attitude.hpp"
#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "model/rotors.hpp"
#include "model/state_conversion.hpp"
#include "ocp/cost_weights.hpp"
#include "ocp/problem.hpp"
#include "ocp/thrust_bounds.hpp"
#include "sim/esc_detector.hpp"
#include "sim/wrench_detector.hpp"
#include "solver/cgmres_solver.hpp"
#include "solver/gmres.hpp"
#include "solver/solver_settings.hpp"
#include "solver/solver_status.hpp"
#include "solver/stage_block_preconditioner.hpp"

namespace {

using namespace hexmpc;
using solver::Preconditioner;
using solver::UpdateStatus;

constexpr int kWarmUpUpdates = 200;
constexpr double kRoll0 = 0.349;  // 20 degrees

/// Weights and references of case c as a scenario with only "failure": {"case": c} gets them.
struct CaseDesign {
  model::Airframe airframe;
  model::RotorFailure failure;
  ocp::CostWeights weights;
  ocp::References references;
};

/// w3bar of the Appendix B equilibrium, solved once per case (not timed).
double equilibrium_w3bar(const model::Airframe& airframe, const model::RotorFailure& failure, int c) {
  static std::map<int, double> cache;
  auto it = cache.find(c);
  if (it != cache.end()) return it->second;
  const auto eq = equilibrium::solve_dynamic_equilibrium(airframe, failure, equilibrium::Settings{});
  const double w = eq.status == equilibrium::Status::found ? eq.w3bar : 0.0;
  cache[c] = w;
  return w;
}

CaseDesign make_case(int c) {
  CaseDesign d;
  d.failure = model::RotorFailure::paper_case(c);
  const io::PaperCaseDesign p = io::paper_case_design(c, d.airframe.mass(), d.airframe.gravity());
  for (int i = 0; i < 13; ++i) d.weights.state[i] = p.state_weights[static_cast<std::size_t>(i)];
  d.weights.terminal_state = d.weights.state;
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.weights.input[i] = p.input_weights[k];
    d.weights.dummy[i] = p.dummy_weights[k];
    d.references.u_ref[i] = p.input_reference[k];
  }
  if (p.spinning) {
    d.references.yaw_rate.enabled = true;
    d.references.yaw_rate.w3bar =
        c == 4 ? io::kPaperCase4YawRate : equilibrium_w3bar(d.airframe, d.failure, c);
  }
  return d;
}

const char* name_of(Preconditioner p) { return p == Preconditioner::stage_block ? "stage_block" : "none"; }

/// A problem and solver for one model and case, warmed up at the fixed state described above.
template <class Model, class Bounds = ocp::DummyInputBounds>
struct Rig {
  using Problem = ocp::Problem<Model, Bounds>;
  using Solver = solver::CgmresSolver<Problem>;
  using State = typename Model::State;

  static solver::SolverSettings settings(Preconditioner pre) {
    solver::SolverSettings s;  // Table 5: N = 50, kmax = 5, Tf = 1, alpha = 0.5, zeta = 1000, dt = 1 ms
    s.preconditioner = pre;
    return s;
  }

  static State to_model(const model::QuaternionModel::State& xq) {
    if constexpr (std::is_same_v<Model, model::EulerModel>) {
      return model::to_euler_state(xq);
    } else {
      return xq;
    }
  }

  Rig(int c, Preconditioner pre)
      : design(make_case(c)),
        problem(Model(design.airframe), ocp::ThrustBounds(design.airframe), design.failure, design.weights,
                design.references),
        solver(problem, settings(pre)) {
    model::QuaternionModel::State xq = model::QuaternionModel::State::Zero();
    xq.segment<4>(9) = model::euler_to_quaternion(Vec3(kRoll0, 0.0, 0.0));
    x = to_model(xq);
    const double dt = solver.settings().dt;
    t = 0.0;
    if (solver.initialize(t, x).status != UpdateStatus::ok) {
      error = "initialize failed";
      return;
    }
    for (int k = 0; k < kWarmUpUpdates; ++k, t += dt) {
      const solver::UpdateResult r = solver.update(t, x);
      if (r.status != UpdateStatus::ok) {
        error = "warm-up update " + std::to_string(k) + ": " + solver::to_string(r.status) +
                " (||F|| = " + std::to_string(r.optimality_error) + ")";
        return;
      }
    }
  }

  CaseDesign design;
  Problem problem;
  Solver solver;
  double t = 0.0;
  State x = State::Zero();
  std::string error;
};

template <class Model, class Bounds = ocp::DummyInputBounds>
void bm_update(benchmark::State& st, int c, Preconditioner pre) {
  Rig<Model, Bounds> rig(c, pre);
  if (!rig.error.empty()) {
    st.SkipWithError(rig.error.c_str());
    return;
  }
  const double t = rig.t;
  const typename Model::State x = rig.x;
  long failed = 0, iters = 0;
  solver::UpdateResult r;
  for (auto _ : st) {
    r = rig.solver.update(t, x);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(rig.solver.decision().data());
    benchmark::ClobberMemory();
    failed += r.status != UpdateStatus::ok;
    iters += r.gmres.iterations;
  }
  st.counters["opt_error"] = r.optimality_error;
  st.counters["gmres_iters"] = static_cast<double>(iters) / static_cast<double>(st.iterations());
  st.counters["dim_U"] = rig.solver.decision_dimension();
  if (failed > 0) st.SkipWithError((std::to_string(failed) + " timed updates failed").c_str());
}

template <class Model>
void bm_residual(benchmark::State& st, int c) {
  Rig<Model> rig(c, Preconditioner::none);
  if (!rig.error.empty()) {
    st.SkipWithError(rig.error.c_str());
    return;
  }
  Eigen::VectorXd F(rig.solver.decision_dimension());
  long failed = 0;
  for (auto _ : st) {
    failed += rig.solver.evaluate_optimality_residual(rig.t, rig.x, F) != model::ModelStatus::ok;
    benchmark::DoNotOptimize(F.data());
    benchmark::ClobberMemory();
  }
  st.counters["norm_F"] = F.norm();
  const auto& yaw = rig.design.references.yaw_rate;
  st.counters["w3bar"] = yaw.enabled ? yaw.w3bar : 0.0;  // the yaw-rate reference (22) in use
  if (failed > 0) st.SkipWithError("F evaluation reported singular");
}

/// GMRES on (15) exactly as update() sets it up (b, the product, the warm start U_dot), with the
/// product evaluated on a copy of the warmed solver: set_decision(U + h v) then F(U + h v, x1, t1).
/// set_decision copies dim U doubles per product, which update() does not (it has U_trial_).
template <class Model>
void bm_gmres_fd(benchmark::State& st, int c) {
  Rig<Model> rig(c, Preconditioner::none);
  if (!rig.error.empty()) {
    st.SkipWithError(rig.error.c_str());
    return;
  }
  const auto& s = rig.solver.settings();
  const int n = rig.solver.decision_dimension(), m = rig.problem.stage_dimension();
  const double h = s.fd_step, t1 = rig.t + h;
  const Eigen::VectorXd U = rig.solver.decision(), U_dot0 = rig.solver.decision_rate();
  typename Model::State x_dot;
  rig.problem.dynamics(rig.x, U.head(m), x_dot);
  const typename Model::State x1 = rig.x + h * x_dot;
  auto scratch = rig.solver;
  Eigen::VectorXd F(n), F1(n), trial(n), Fv(n);
  scratch.evaluate_optimality_residual(rig.t, rig.x, F);
  scratch.evaluate_optimality_residual(t1, x1, F1);
  const Eigen::VectorXd b = -s.zeta * F - (F1 - F) / h;
  auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    trial = U + h * v;
    scratch.set_decision(trial);
    scratch.evaluate_optimality_residual(t1, x1, Fv);
    out = (Fv - F1) / h;
  };
  solver::MatrixFreeGmres gmres(n, s.kmax);
  Eigen::VectorXd sol(n);
  solver::GmresResult r;
  for (auto _ : st) {
    sol = U_dot0;
    r = gmres.solve(product, b, sol);
    benchmark::DoNotOptimize(sol.data());
    benchmark::ClobberMemory();
  }
  st.counters["residual_ratio"] = r.residual_norm / r.initial_residual_norm;
  st.counters["gmres_iters"] = r.iterations;
}

/// GMRES with a diagonal operator: what the solve costs besides the products.
void bm_gmres_diagonal(benchmark::State& st, int n, int kmax) {
  Eigen::VectorXd d(n), b(n), x(n);
  for (int i = 0; i < n; ++i) {
    d[i] = 1.0 + 0.01 * i;
    b[i] = 1.0 / (1.0 + i);
  }
  auto product = [&](const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
    out = d.cwiseProduct(v);
  };
  solver::MatrixFreeGmres gmres(n, kmax);
  solver::GmresResult r;
  for (auto _ : st) {
    x.setZero();
    r = gmres.solve(product, b, x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  st.counters["gmres_iters"] = r.iterations;
}

/// Stage-level inputs: the warmed state, u_0 and stage 0 of U, the reference p(t), and a costate
/// lambda = phi_x^T(x) + 0.1 (nonzero in every component).
template <class Model>
struct StageInputs {
  explicit StageInputs(int c) : rig(c, Preconditioner::none) {
    const int m = rig.problem.stage_dimension();
    x = rig.x;
    stage = rig.solver.decision().head(m);
    u = rig.solver.control();
    p = rig.problem.parameter(rig.t);
    rig.problem.terminal_cost_x(x, p, lambda);
    lambda.array() += 0.1;
    out_stage.resize(2 * rig.problem.working_count());
    out_full.resize(m);
    rig.problem.stage_thrusts(stage, terms);
    rig.problem.prediction_stage(x, p, 0.02, terms, out);  // the terms the backward stage reuses
  }
  Rig<Model> rig;
  typename Rig<Model>::Problem::StageTerms terms;
  typename Model::State x, lambda, out;
  Eigen::VectorXd stage, out_stage, out_full;
  Thrusts u, out_u;
  ocp::StageReference p;
};

enum class StageFn {
  f,
  f_x_transpose,
  f_u_transpose,
  adjoint_products,
  hamiltonian_x,
  hamiltonian_u,
  prediction_stage,
  optimality_stage_and_costate
};

template <class Model, StageFn fn>
void bm_stage(benchmark::State& st, int c) {
  StageInputs<Model> in(c);
  if (!in.rig.error.empty()) {
    st.SkipWithError(in.rig.error.c_str());
    return;
  }
  const Model& model = in.rig.problem.model();
  const auto& problem = in.rig.problem;
  for (auto _ : st) {
    benchmark::DoNotOptimize(in.x);  // the inputs may change: nothing is hoisted out of the loop
    benchmark::DoNotOptimize(in.lambda);
    model::ModelStatus s;
    if constexpr (fn == StageFn::f) {
      s = model.f(in.x, in.u, in.out);
      benchmark::DoNotOptimize(in.out);
    } else if constexpr (fn == StageFn::f_x_transpose) {
      s = model.f_x_transpose(in.x, in.u, in.lambda, in.out);
      benchmark::DoNotOptimize(in.out);
    } else if constexpr (fn == StageFn::f_u_transpose) {
      s = model.f_u_transpose(in.x, in.u, in.lambda, in.out_u);
      benchmark::DoNotOptimize(in.out_u);
    } else if constexpr (fn == StageFn::adjoint_products) {
      s = model.adjoint_products(in.x, in.u, in.lambda, in.out, in.out_u);
      benchmark::DoNotOptimize(in.out);
      benchmark::DoNotOptimize(in.out_u);
    } else if constexpr (fn == StageFn::hamiltonian_x) {
      s = problem.hamiltonian_x(in.x, in.lambda, in.stage, in.p, in.out);
      benchmark::DoNotOptimize(in.out);
    } else if constexpr (fn == StageFn::hamiltonian_u) {
      s = problem.hamiltonian_u(in.x, in.lambda, in.stage, in.p, in.out_stage);
      benchmark::DoNotOptimize(in.out_stage.data());
    } else if constexpr (fn == StageFn::prediction_stage) {
      s = problem.prediction_stage(in.x, in.p, 0.02, in.terms, in.out);
      benchmark::DoNotOptimize(in.out);
      benchmark::DoNotOptimize(in.terms);
    } else {
      s = problem.optimality_stage_and_costate(in.x, in.lambda, in.stage, in.terms, 0.02, in.out_full,
                                               in.out);
      benchmark::DoNotOptimize(in.out_full.data());
      benchmark::DoNotOptimize(in.out);
    }
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
}

template <class Model, StageFn fn>
void register_stage(const std::string& name) {
  benchmark::RegisterBenchmark(name.c_str(), [](benchmark::State& st) { bm_stage<Model, fn>(st, 1); });
}

template <class Model>
void register_model() {
  const std::string mn(Model::name);
  for (Preconditioner pre : {Preconditioner::none, Preconditioner::stage_block}) {
    for (int c = 1; c <= 7; ++c) {
      benchmark::RegisterBenchmark(
          ("BM_Update/" + mn + "/case" + std::to_string(c) + "/" + name_of(pre)).c_str(),
          [c, pre](benchmark::State& st) { bm_update<Model>(st, c, pre); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (int c = 1; c <= 7; ++c) {
    benchmark::RegisterBenchmark(("BM_OptimalityResidual/" + mn + "/case" + std::to_string(c)).c_str(),
                                 [c](benchmark::State& st) { bm_residual<Model>(st, c); })
        ->Unit(benchmark::kMicrosecond);
  }
  for (int c = 1; c <= 7; ++c) {
    benchmark::RegisterBenchmark(
        ("BM_GmresSolve/" + mn + "/case" + std::to_string(c) + "/fd_product").c_str(),
        [c](benchmark::State& st) { bm_gmres_fd<Model>(st, c); })
        ->Unit(benchmark::kMicrosecond);
  }
  register_stage<Model, StageFn::f>("BM_ModelF/" + mn + "/case1");
  register_stage<Model, StageFn::f_x_transpose>("BM_ModelFxT/" + mn + "/case1");
  register_stage<Model, StageFn::f_u_transpose>("BM_ModelFuT/" + mn + "/case1");
  register_stage<Model, StageFn::adjoint_products>("BM_ModelAdjoint/" + mn + "/case1");
  register_stage<Model, StageFn::hamiltonian_x>("BM_HamiltonianX/" + mn + "/case1");
  register_stage<Model, StageFn::hamiltonian_u>("BM_HamiltonianU/" + mn + "/case1");
  register_stage<Model, StageFn::prediction_stage>("BM_PredictionStage/" + mn + "/case1");
  register_stage<Model, StageFn::optimality_stage_and_costate>("BM_OptimalityStageAndCostate/" + mn +
                                                               "/case1");
  for (int c : {1, 4, 7}) {
    benchmark::RegisterBenchmark(
        ("BM_UpdateFischerBurmeister/" + mn + "/case" + std::to_string(c) + "/stage_block").c_str(),
        [c](benchmark::State& st) {
          bm_update<Model, ocp::FischerBurmeisterBounds>(st, c, Preconditioner::stage_block);
        })
        ->Unit(benchmark::kMicrosecond);
  }
}

/// The stage-block preconditioner alone (solver/stage_block_preconditioner.hpp), at the warmed U.
void bm_preconditioner(benchmark::State& st, int c, bool apply) {
  Rig<model::QuaternionModel> rig(c, Preconditioner::stage_block);
  if (!rig.error.empty()) {
    st.SkipWithError(rig.error.c_str());
    return;
  }
  const Eigen::VectorXd& U = rig.solver.decision();
  solver::StageBlockPreconditioner M(rig.solver.settings().N, rig.problem.working_count());
  M.factor(rig.problem, U);
  Eigen::VectorXd v = rig.solver.decision_rate(), out(U.size());
  for (auto _ : st) {
    if (apply) {
      M.apply_inverse(v, out);
      benchmark::DoNotOptimize(out.data());
    } else {
      M.factor(rig.problem, U);
    }
    benchmark::ClobberMemory();
  }
}

// Issue 27: one sample of the wrench detector (its residuals and statistic), healthy hover, and
// one under an alarm that has not yet persisted (the same arithmetic; isolation is an event); and
// the worst sample, one that waits on an ambiguity: past the persistence it ranks every set of one
// to three rotors (41 bounded least-squares fits), as it does at most ambiguity_wait / dt times.
enum class DetectorSample { healthy, alarmed, ambiguous };
void bm_detector(benchmark::State& st, DetectorSample kind) {
  const model::Airframe a;
  sim::WrenchDetectorSettings settings;
  settings.persistence = kind == DetectorSample::ambiguous ? 0.0 : 1e9;  // alarmed samples never isolate
  if (kind == DetectorSample::ambiguous) {
    settings.ambiguity_gap = 1e9;  // every ranking is ambiguous: it never ends the wait
    settings.ambiguity_wait = 1e9;
  }
  sim::WrenchDetector d(a, settings, 1e-3);
  sim::Controller::State x = sim::Controller::State::Zero();
  x[9] = 1;
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  const Vec3 f(0.0, 0.0, kind == DetectorSample::healthy ? a.gravity() : 0.5 * a.gravity());
  d.observe({0.0, &x, &f, &u});
  double t = 0.0;
  for (auto _ : st) {
    t += 1e-3;
    benchmark::DoNotOptimize(d.observe({t, &x, &f, &u}));
    benchmark::ClobberMemory();
  }
  st.counters["statistic"] = d.statistic();
  st.counters["isolations"] = static_cast<double>(d.isolations().size());
}

// One sample of the ESC detector in hover: healthy (each speed as predicted) or alarmed (rotor 6
// reads 0 rad/s; the persistence never runs out, so it never isolates).
void bm_esc_detector(benchmark::State& st, bool alarmed) {
  const model::Airframe a;
  sim::EscDetectorSettings settings;
  settings.persistence = 1e9;
  sim::EscDetector d(a, settings, 1e-3);
  sim::Controller::State x = sim::Controller::State::Zero();
  x[9] = 1;
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  Thrusts speeds = (u / settings.thrust_coefficient).cwiseSqrt();
  if (alarmed) speeds[5] = 0.0;
  const Vec3 f(0.0, 0.0, a.gravity());
  d.observe({0.0, &x, &f, &u, &speeds});
  double t = 0.0;
  for (auto _ : st) {
    t += 1e-3;
    benchmark::DoNotOptimize(d.observe({t, &x, &f, &u, &speeds}));
    benchmark::ClobberMemory();
  }
  st.counters["statistic"] = d.statistic();
  st.counters["isolations"] = static_cast<double>(d.isolations().size());
}

void register_all() {
  for (const bool alarmed : {false, true}) {
    benchmark::RegisterBenchmark(alarmed ? "BM_EscDetectorObserve/alarmed" : "BM_EscDetectorObserve/healthy",
                                 [alarmed](benchmark::State& st) { bm_esc_detector(st, alarmed); })
        ->Unit(benchmark::kNanosecond);
  }
  for (const auto& [kind, name] :
       {std::pair{DetectorSample::healthy, "healthy"}, std::pair{DetectorSample::alarmed, "alarmed"},
        std::pair{DetectorSample::ambiguous, "ambiguous"}}) {
    benchmark::RegisterBenchmark((std::string("BM_WrenchDetectorObserve/") + name).c_str(),
                                 [kind = kind](benchmark::State& st) { bm_detector(st, kind); })
        ->Unit(benchmark::kNanosecond);
  }
  register_model<model::QuaternionModel>();
  register_model<model::EulerModel>();
  for (int c : {1, 4, 7}) {
    for (bool apply : {false, true}) {
      benchmark::RegisterBenchmark(
          ((apply ? "BM_PreconditionerApply/case" : "BM_PreconditionerFactor/case") + std::to_string(c))
              .c_str(),
          [c, apply](benchmark::State& st) { bm_preconditioner(st, c, apply); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  const solver::SolverSettings s;
  std::map<int, bool> seen;
  for (int c = 1; c <= 7; ++c) {
    const int n = s.N * 3 * model::RotorFailure::paper_case(c).working_count();
    if (seen[n]) continue;
    seen[n] = true;
    benchmark::RegisterBenchmark(("BM_GmresSolve/diagonal/dim" + std::to_string(n)).c_str(),
                                 [n, k = s.kmax](benchmark::State& st) { bm_gmres_diagonal(st, n, k); })
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
