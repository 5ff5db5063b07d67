// One finite-difference harness over the registries of sim/registry.hpp (as crocoddyl's NumDiff
// factory runs the same checks over every registered action model): every attitude model of
// sim::AttitudeModels, and every pair of it with a bound policy of sim::BoundPolicies, gets the
// checks of support/derivative_checks.hpp, from type lists generated from the registries
// (support/registry_types.hpp). A new registry entry is tested here with nothing to write; the
// type-parameterised suites can also be instantiated on test-only types.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "model/types.hpp"
#include "support/derivative_checks.hpp"
#include "support/registry_types.hpp"

namespace hexmpc::test {
namespace {

// The models' adjoint products of (12b) and (12d).
template <class Model>
class ModelDerivatives : public ::testing::Test {};
TYPED_TEST_SUITE_P(ModelDerivatives);

TYPED_TEST_P(ModelDerivatives, AdjointProductsMatchFiniteDifferences) {
  std::mt19937 rng(11);
  expect_adjoint_products_match<TypeParam>(model::ModelSettings{}, rng, 50);
}

// With the quaternion model's norm-restoring term on (a model without one ignores it); on the unit
// sphere its derivative -2 kappa q q^T is not zero.
TYPED_TEST_P(ModelDerivatives, AdjointProductsWithNormStabilisationMatchFiniteDifferences) {
  model::ModelSettings settings;
  settings.quaternion_stabilisation = 20.0;
  std::mt19937 rng(23);
  expect_adjoint_products_match<TypeParam>(settings, rng, 50);
}

REGISTER_TYPED_TEST_SUITE_P(ModelDerivatives, AdjointProductsMatchFiniteDifferences,
                            AdjointProductsWithNormStabilisationMatchFiniteDifferences);
INSTANTIATE_TYPED_TEST_SUITE_P(Registry, ModelDerivatives, RegisteredModels, RegistryNames);

// Problem<Model, Bounds>: H (11), phi (21), the bound functions and the stage Jacobian of F (13).
template <class Pair>
class ProblemDerivatives : public ::testing::Test {};
TYPED_TEST_SUITE_P(ProblemDerivatives);

TYPED_TEST_P(ProblemDerivatives, HamiltonianAndTerminalDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(41);
  expect_hamiltonian_derivatives_match<typename TypeParam::Model, typename TypeParam::Bounds>(rng, 200);
}

TYPED_TEST_P(ProblemDerivatives, DerivativesMatchAlongTheUnitQuaternionSphere) {
  std::mt19937 rng(43);
  expect_derivatives_match_along_the_attitude_manifold<typename TypeParam::Model, typename TypeParam::Bounds>(
      rng, 200);
}

TYPED_TEST_P(ProblemDerivatives, ConstraintJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(44);
  expect_constraint_jacobian_matches<typename TypeParam::Model, typename TypeParam::Bounds>(rng, 200);
}

TYPED_TEST_P(ProblemDerivatives, StageJacobianMatchesFiniteDifferencesOfTheResidual) {
  std::mt19937 rng(45);
  expect_stage_jacobians_match<typename TypeParam::Model, typename TypeParam::Bounds>(rng, 100);
}

REGISTER_TYPED_TEST_SUITE_P(ProblemDerivatives, HamiltonianAndTerminalDerivativesMatchFiniteDifferences,
                            DerivativesMatchAlongTheUnitQuaternionSphere,
                            ConstraintJacobianMatchesFiniteDifferences,
                            StageJacobianMatchesFiniteDifferencesOfTheResidual);
INSTANTIATE_TYPED_TEST_SUITE_P(Registry, ProblemDerivatives, RegisteredPairs<>, RegistryNames);

std::vector<std::string> sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// The suites GoogleTest registered are one per registry entry and pair, by name: the harness's type
// lists cannot drift from the registries unnoticed.
TEST(DerivativeHarness, CoversEveryRegistryEntry) {
  EXPECT_EQ(registered_instances("Registry/ModelDerivatives"), sorted(registry_model_names()));
  EXPECT_EQ(registered_instances("Registry/ProblemDerivatives"), sorted(registry_pair_names()));
  EXPECT_EQ(registry_model_names().size(), registry_size<sim::AttitudeModels>);
  EXPECT_EQ(registry_pair_names().size(),
            registry_size<sim::AttitudeModels> * registry_size<sim::BoundPolicies>);
}

}  // namespace
}  // namespace hexmpc::test
