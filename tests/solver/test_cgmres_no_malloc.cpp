// update() must not allocate, for every (model, bound policy) pair of sim/registry.hpp (a typed
// test over the pairs generated from the registries, support/registry_types.hpp) and every solver
// variant. Two independent checks, both armed only around update():
//  - Eigen's EIGEN_RUNTIME_NO_MALLOC. Under NDEBUG eigen_assert is a no-op, so this TU defines
//    eigen_assert to count failures instead. It must come before any header that includes Eigen.
//  - The replacement global operator new (support/new_via_malloc.cpp) counts calls while armed
//    (std::vector, new, ...).
// ODR: other TUs instantiate the same Eigen templates without the check, and the linker may keep
// their copies. The solver here runs on model types local to this TU (NoMallocModel<M>), so every
// solver and Problem function is this TU's own instantiation, and a positive control (a dynamic
// Eigen allocation made while armed must be caught) proves the check is live in this binary.
#define EIGEN_RUNTIME_NO_MALLOC
void hexmpc_test_count_eigen_assert_failure();
#define eigen_assert(x) ((x) ? static_cast<void>(0) : hexmpc_test_count_eigen_assert_failure())

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "sim/esc_detector.hpp"
#include "sim/wrench_detector.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/new_via_malloc.hpp"
#include "support/paper_case1.hpp"
#include "support/registry_types.hpp"

namespace {
int g_eigen_assert_failures = 0;
}  // namespace

void hexmpc_test_count_eigen_assert_failure() { ++g_eigen_assert_failures; }

namespace hexmpc {
namespace {

/// A registry's model under a name of this TU (see the ODR note above).
template <class M>
struct NoMallocModel : M {
  using M::M;
};

}  // namespace

namespace ocp {
template <class M>
class StateCost<NoMallocModel<M>> : public StateCost<M> {
 public:
  using StateCost<M>::StateCost;
};
}  // namespace ocp

namespace {

class Armed {
 public:
  Armed() {
    g_eigen_assert_failures = 0;
    test::operator_new_calls = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    test::count_operator_new = true;
  }
  ~Armed() {
    test::count_operator_new = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

TEST(CgmresNoMalloc, PositiveControlCatchesAllocations) {
  const int n = 1000 + static_cast<int>(test::operator_new_calls);  // a runtime size
  {
    Armed armed;
    Eigen::VectorXd v(n);
    v.setZero();
    int* volatile p = new int[64];  // volatile: the allocation cannot be elided
    delete[] p;
    test::count_operator_new = false;
    EXPECT_GE(g_eigen_assert_failures, 1) << "EIGEN_RUNTIME_NO_MALLOC is not live in this TU";
    EXPECT_GE(test::operator_new_calls, 1) << "the operator new counter is not live";
  }
}

/// Runs 20 updates along a closed loop from the plant state x0 (the model's view of it) with both
/// allocation checks armed around update().
template <class Model, class Bounds>
void expect_updates_do_not_allocate(const solver::SolverSettings& s, const PlantState& x0) {
  const model::Airframe a;
  const ocp::Problem<Model, Bounds> problem(Model{a}, ocp::ThrustBounds{a},
                                            model::RotorFailure::paper_case(1), test::paper_case1_weights(),
                                            test::paper_case1_references(a), Bounds(ocp::BoundSettings{}));
  solver::CgmresSolver<ocp::Problem<Model, Bounds>> solver(problem, s);
  typename Model::State x = Model::from_plant_state(x0);
  solver.initialize(0.0, x);
  const Model plant(a);
  int eigen_failures = 0, new_calls = 0;
  for (int k = 0; k < 20; ++k) {
    solver::UpdateResult r;
    {
      Armed armed;
      r = solver.update(k * s.dt, x);
      eigen_failures += g_eigen_assert_failures;
      new_calls += test::operator_new_calls;
    }
    ASSERT_EQ(r.status, solver::UpdateStatus::ok) << "update " << k;
    typename Model::State dx;
    plant.f(x, solver.control(), dx);
    x += s.dt * dx;
  }
  EXPECT_EQ(eigen_failures, 0);
  EXPECT_EQ(new_calls, 0);
}

/// The paper's initial state x0 of Sec. 4.2, pitched 91.6 degrees.
PlantState paper_start() { return test::paper_initial_state(); }

/// x0 with a milder tilt, ZYX Euler angles (0.3, -0.2, 0.1) rad: regular for every attitude model
/// (the paper's start is 1.6 degrees from the Euler model's singularity).
PlantState mild_start() {
  PlantState x = test::paper_initial_state();
  x.segment<4>(9) = model::euler_to_quaternion(Vec3(0.3, -0.2, 0.1));
  return x;
}

/// Every (model, bound policy) pair of the registries, on this TU's model types.
template <class Pair>
class CgmresNoMallocPairs : public ::testing::Test {
 protected:
  using Model = typename Pair::Model;
  using Bounds = typename Pair::Bounds;
  static void expect_none(const solver::SolverSettings& s) {
    expect_updates_do_not_allocate<Model, Bounds>(s, mild_start());
    if (::testing::Test::HasFatalFailure()) return;
    expect_updates_do_not_allocate<Model, Bounds>(s, paper_start());
  }
};
TYPED_TEST_SUITE(CgmresNoMallocPairs, test::RegisteredPairs<NoMallocModel>, test::RegistryNames);

TYPED_TEST(CgmresNoMallocPairs, UpdateDoesNotAllocate) {
  TestFixture::expect_none(solver::SolverSettings{});  // Table 5: N = 50, kmax = 5
}

// The recommended configs' setting: the stage-block preconditioner.
TYPED_TEST(CgmresNoMallocPairs, PreconditionedUpdateDoesNotAllocate) {
  solver::SolverSettings s;
  s.preconditioner = solver::Preconditioner::stage_block;
  TestFixture::expect_none(s);
}

// The recommended setting of issue 15: with the safeguard firing at every update (threshold below
// any residual) and the step limit, the corrections' buffers are allocated up front too.
TYPED_TEST(CgmresNoMallocPairs, SafeguardAndStepLimitDoNotAllocate) {
  solver::SolverSettings s;
  s.preconditioner = solver::Preconditioner::stage_block;
  s.safeguard_corrections = 2;
  s.safeguard_threshold = 1e-300;
  s.correction_kmax = 10;
  s.step_limit = 1e-3;
  TestFixture::expect_none(s);
}

// Multiple shooting (X, Lambda as unknowns), with the safeguard firing at every update so that its
// condensed Newton steps and line search run too.
TYPED_TEST(CgmresNoMallocPairs, MultipleShootingWithSafeguardDoesNotAllocate) {
  solver::SolverSettings s;
  s.preconditioner = solver::Preconditioner::stage_block;
  s.shooting = solver::Shooting::multiple;
  s.safeguard_corrections = 2;
  s.safeguard_threshold = 1e-300;
  s.correction_kmax = 10;
  s.step_limit = 1e-3;
  TestFixture::expect_none(s);
}

// Issue 27: the detector's per-sample work allocates nothing, on healthy samples and on samples
// under an alarm that has not yet persisted (its alarm list is reserved). An isolation, a rare
// event, may allocate (its rotor set and the controller it starts).
TEST(DetectorNoMalloc, ObserveDoesNotAllocate) {
  const model::Airframe a;
  sim::WrenchDetectorSettings settings;
  settings.persistence = 1.0;  // an alarm that never isolates within the test
  sim::WrenchDetector d(a, settings, 1e-3);
  sim::Controller::State x = sim::Controller::State::Zero();
  x[9] = 1;
  Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  Vec3 f(0.0, 0.0, a.gravity());
  d.observe({0.0, &x, &f, &u});
  for (int k = 1; k <= 200; ++k) {
    if (k == 100) f[2] = 0.5 * a.gravity();  // half the thrust lost: the alarm rises
    x[6] += k >= 100 ? 1e-3 : 0.0;
    Armed armed;
    d.observe({1e-3 * k, &x, &f, &u});
    test::count_operator_new = false;
    ASSERT_EQ(g_eigen_assert_failures, 0) << k;
    ASSERT_EQ(test::operator_new_calls, 0) << k;
  }
  EXPECT_EQ(d.alarms().size(), 1u);
  EXPECT_TRUE(d.isolations().empty());
}

// The ESC detector's too, with the ESC's reading (the same rule: an isolation may allocate).
TEST(DetectorNoMalloc, EscObserveDoesNotAllocate) {
  const model::Airframe a;
  sim::EscDetectorSettings settings;
  settings.persistence = 1.0;
  sim::EscDetector d(a, settings, 1e-3);
  sim::Controller::State x = sim::Controller::State::Zero();
  x[9] = 1;
  const Thrusts u = Thrusts::Constant(a.hover_thrust_six());
  Thrusts speeds = (u / settings.thrust_coefficient).cwiseSqrt();
  const Vec3 f(0.0, 0.0, a.gravity());
  d.observe({0.0, &x, &f, &u, &speeds});
  for (int k = 1; k <= 200; ++k) {
    if (k == 100) speeds[5] = 0.0;  // rotor 6 reads no speed: the alarm rises
    Armed armed;
    d.observe({1e-3 * k, &x, &f, &u, &speeds});
    test::count_operator_new = false;
    ASSERT_EQ(g_eigen_assert_failures, 0) << k;
    ASSERT_EQ(test::operator_new_calls, 0) << k;
  }
  EXPECT_EQ(d.alarms().size(), 1u);
  EXPECT_TRUE(d.isolations().empty());
}

// One instance per registry pair, by name (support/registry_types.hpp).
TEST(CgmresNoMalloc, CoversEveryRegistryPair) {
  std::vector<std::string> expected = test::registry_pair_names();
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(test::registered_instances("CgmresNoMallocPairs"), expected);
}

}  // namespace
}  // namespace hexmpc
