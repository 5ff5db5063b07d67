// The same solver template on the Euler-angle model (cost policy ocp/euler_state_cost.hpp).
#include <gtest/gtest.h>

#include "model/euler_model.hpp"
#include "model/state_conversion.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::solver {
namespace {

using model::EulerModel;

TEST(CgmresEuler, StartsAndUpdatesOnCase1) {
  const model::Airframe a;
  const ocp::Problem<EulerModel> problem(EulerModel{a}, ocp::ThrustBounds{a}, model::RotorFailure::paper_case(1),
                                         test::paper_case1_weights(), test::paper_case1_references(a));
  SolverSettings s;
  s.kmax = 10;
  CgmresSolver<ocp::Problem<EulerModel>> solver(problem, s);
  EXPECT_EQ(solver.decision_dimension(), 750);
  // The paper's initial attitude is pitched 91.6 degrees, next to the Euler model's singularity
  // (its Euler angles are phi = psi = 180 deg, theta = 88.4 deg); start from a milder tilt.
  model::QuaternionModel::State xq = test::paper_initial_state();
  xq.segment<4>(9) = model::euler_to_quaternion(Vec3(0.3, -0.2, 0.1));
  EulerModel::State x = model::to_euler_state(xq);
  const InitialResult init = solver.initialize(0.0, x);
  EXPECT_TRUE(init.converged);
  EXPECT_LT(init.residual_norm, 1e-10);
  const EulerModel plant(a);
  for (int k = 0; k < 50; ++k) {
    const Thrusts u = solver.control();
    const UpdateResult r = solver.update(k * s.dt, x);
    ASSERT_EQ(r.status, UpdateStatus::ok);
    EXPECT_LT(r.optimality_error, 0.1);
    EulerModel::State dx;
    plant.f(x, u, dx);
    x += s.dt * dx;
  }
  EXPECT_EQ(solver.control()[5], 0.0);
}

}  // namespace
}  // namespace hexmpc::solver
