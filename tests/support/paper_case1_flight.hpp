#pragma once
// A C/GMRES solver flown in closed loop from the paper's case-1 start (Sec. 4.2), with the
// solver's own model as a forward-Euler plant: the solver tests' way to reach a sample where the
// horizon T(t) is no longer 0.
#include <gtest/gtest.h>

#include "solver/cgmres_solver.hpp"
#include "support/paper_case1.hpp"

namespace hexmpc::test {

/// Initialises `solver` at t = 0 from the paper's start and flies `steps` samples (each update
/// expected ok); returns the state reached at t = steps dt, the solver at that sample.
template <class Solver>
model::QuaternionModel::State fly_paper_case1(Solver& solver, const model::Airframe& a, int steps) {
  model::QuaternionModel::State x = paper_initial_state();
  solver.initialize(0.0, x);
  const model::QuaternionModel plant(a);
  const double dt = solver.settings().dt;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(solver.update(k * dt, x).status, solver::UpdateStatus::ok) << "k = " << k;
    model::QuaternionModel::State dx;
    plant.f(x, solver.control(), dx);
    x += dt * dx;
  }
  return x;
}

}  // namespace hexmpc::test
