// Smoke measurements, not unit tests (DISABLED_; run with --gtest_also_run_disabled_tests):
// the closed loop of case 1 with an RK4 plant at dt = 1 ms from the paper's initial state, and
// the time of one update at N = 50, kmax = 5.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "model/attitude.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::solver {
namespace {

using model::QuaternionModel;
using State = QuaternionModel::State;

State rk4_step(const QuaternionModel& m, const State& x, const Thrusts& u, double dt) {
  State k1, k2, k3, k4;
  m.f(x, u, k1);
  m.f(x + 0.5 * dt * k1, u, k2);
  m.f(x + 0.5 * dt * k2, u, k3);
  m.f(x + dt * k3, u, k4);
  return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

void closed_loop(int kmax, double duration, bool verbose = true) {
  const model::Airframe a;
  SolverSettings s;
  s.kmax = kmax;
  CgmresSolver<ocp::Problem<QuaternionModel>> solver(test::paper_case1_problem(a), s);
  const QuaternionModel plant(a);
  State x = test::paper_initial_state();
  const InitialResult init = solver.initialize(0.0, x);
  if (verbose) std::printf("kmax %d: newton iterations %d residual %.3e, ||F(0)|| %.3e, u0 = [%.3f %.3f %.3f %.3f %.3f %.3f]\n", kmax,
              init.iterations, init.residual_norm, init.optimality_error, solver.control()[0], solver.control()[1],
              solver.control()[2], solver.control()[3], solver.control()[4], solver.control()[5]);
  if (verbose) std::printf("%6s %10s %9s %9s %9s %7s %6s %6s %6s %6s %6s | %7s %7s %7s %7s %7s\n", "t", "||F||", "x", "y", "z",
              "tilt", "u1", "u2", "u3", "u4", "u5", "u'1", "u'2", "u'3", "u'4", "u'5");
  const int steps = static_cast<int>(duration / s.dt + 0.5);
  double max_f = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * s.dt;
    const Thrusts u = solver.control();  // u(t) = u_0(t), Algorithm 1 step 2, before U advances
    const UpdateResult r = solver.update(t, x);
    max_f = std::max(max_f, r.optimality_error);
    if (r.status != UpdateStatus::ok || (verbose ? k % 250 == 0 : k == steps)) {
      const Thrusts d = solver.dummy_inputs();
      std::printf("%6.3f %10.3e %9.3f %9.3f %9.3f %7.1f %6.2f %6.2f %6.2f %6.2f %6.2f | %7.3f %7.3f %7.3f %7.3f %7.3f\n", t,
                  r.optimality_error, x[0], x[1], x[2], model::tilt_angle(x.segment<4>(9)) * 180 / 3.14159265358979, u[0],
                  u[1], u[2], u[3], u[4], d[0], d[1], d[2], d[3], d[4]);
    }
    if (r.status != UpdateStatus::ok) {
      std::printf("stopped at t = %.3f: %s (%s, stage %d)\n", t, to_string(r.status), to_string(r.non_finite),
                  r.non_finite_stage);
      break;
    }
    x = rk4_step(plant, x, u, s.dt);
  }
  std::printf("kmax %d: max ||F|| %.3e\n\n", kmax, max_f);
}

TEST(CgmresSmoke, DISABLED_Case1ClosedLoopKmax5And30) {
  closed_loop(5, 10.0);
  closed_loop(30, 10.0);
}

TEST(CgmresSmoke, DISABLED_Case1KmaxSweep) {
  for (int kmax : {5, 10, 20, 30, 40, 50}) closed_loop(kmax, 20.0, false);
}

TEST(CgmresSmoke, DISABLED_Case1UpdateTime) {
  const model::Airframe a;
  SolverSettings s;  // N = 50, kmax = 5
  CgmresSolver<ocp::Problem<QuaternionModel>> solver(test::paper_case1_problem(a), s);
  const QuaternionModel plant(a);
  State x = test::paper_initial_state();
  solver.initialize(0.0, x);
  std::vector<double> us;
  for (int k = 0; k < 1500; ++k) {  // the first 1.5 s of the closed loop
    const Thrusts u = solver.control();
    const auto t0 = std::chrono::steady_clock::now();
    const UpdateResult r = solver.update(k * s.dt, x);
    const auto t1 = std::chrono::steady_clock::now();
    ASSERT_EQ(r.status, UpdateStatus::ok);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    x = rk4_step(plant, x, u, s.dt);
  }
  std::sort(us.begin(), us.end());
  std::printf("update time over %zu updates (N = 50, kmax = 5, dim U = %d): median %.2f us, p99 %.2f us, min %.2f us\n",
              us.size(), solver.decision_dimension(), us[us.size() / 2], us[us.size() * 99 / 100], us.front());
}

}  // namespace
}  // namespace hexmpc::solver
