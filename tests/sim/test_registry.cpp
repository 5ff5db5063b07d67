// The registries of sim/registry.hpp and the closed sets' name tables: every value has one name,
// every name reads back to its value, and dispatch builds the entry it names.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "batch/sweep_spec.hpp"
#include "io/recovery_judge.hpp"
#include "io/scenario.hpp"
#include "sim/registry.hpp"
#include "solver/solver_settings.hpp"

namespace hexmpc::test {
namespace {

template <class E, std::size_t N>
void expect_bijective(const NameTable<E, N>& table) {
  std::set<std::string> names;
  std::set<int> values;
  for (const auto& n : table) {
    EXPECT_TRUE(names.insert(std::string(n.name)).second) << n.name;
    EXPECT_TRUE(values.insert(static_cast<int>(n.value)).second) << n.name;
    EXPECT_EQ(name_of(table, n.value), n.name);
    EXPECT_EQ(value_named(table, n.name), n.value);
  }
  // The enums count from 0 without gaps: every value below N has a name.
  for (int v = 0; v < static_cast<int>(N); ++v) EXPECT_NE(name_of(table, static_cast<E>(v)), "?") << v;
  EXPECT_FALSE(value_named(table, "no-such-name").has_value());
}

TEST(Registry, EveryClosedSetNamesEachValueOnce) {
  expect_bijective(sim::AttitudeModels::names);
  expect_bijective(sim::BoundPolicies::names);
  expect_bijective(solver::kPreconditionerNames);
  expect_bijective(io::kControllerTypeNames);
  expect_bijective(io::kRunVerdictNames);
  expect_bijective(sim::kStoppedThrustNames);
  expect_bijective(sim::kVelocitySourceNames);
  expect_bijective(sim::kIntegratorMethodNames);
  expect_bijective(batch::kDistributionNames);
}

TEST(Registry, NamesAreTheScenarioNames) {
  EXPECT_EQ(name_of(sim::AttitudeModels::names, sim::AttitudeModel::quaternion), "quaternion");
  EXPECT_EQ(name_of(sim::AttitudeModels::names, sim::AttitudeModel::euler), "euler");
  EXPECT_EQ(name_of(sim::BoundPolicies::names, ocp::BoundFormulation::dummy), "dummy");
  EXPECT_EQ(name_of(sim::BoundPolicies::names, ocp::BoundFormulation::fischer_burmeister), "fischer_burmeister");
}

TEST(Registry, DispatchBuildsTheEntryItNames) {
  for (const auto& n : sim::AttitudeModels::names) {
    const int nx = sim::AttitudeModels::dispatch(n.value, [](auto e) { return decltype(e)::Type::nx; });
    EXPECT_EQ(nx, n.value == sim::AttitudeModel::quaternion ? 13 : 12) << n.name;
    const std::string_view name = sim::AttitudeModels::dispatch(n.value, [](auto e) { return decltype(e)::Type::name; });
    EXPECT_EQ(name, n.name);
  }
  ocp::BoundSettings s;
  s.fb_smoothing = 0.07;
  for (const auto& n : sim::BoundPolicies::names) {
    const auto formulation = sim::BoundPolicies::dispatch(n.value, [&](auto e) {
      using B = typename decltype(e)::Type;
      const B policy(s);  // every policy is built from the bound settings
      return B::formulation;
    });
    EXPECT_EQ(formulation, n.value);
  }
  EXPECT_DOUBLE_EQ(ocp::FischerBurmeisterBounds(s).smoothing(), 0.07);
}

// Defaults live in one place: a C/GMRES scenario section takes solver::SolverSettings' own.
TEST(Registry, ScenarioSolverDefaultsAreTheSolversOwn) {
  const io::CgmresSection g;
  const solver::SolverSettings d;
  EXPECT_EQ(g.solver.N, d.N);
  EXPECT_EQ(g.solver.kmax, d.kmax);
  EXPECT_EQ(g.solver.Tf, d.Tf);
  EXPECT_EQ(g.solver.preconditioner, d.preconditioner);
  EXPECT_EQ(g.bound_settings.fb_smoothing, ocp::FischerBurmeisterBounds().smoothing());
}

}  // namespace
}  // namespace hexmpc::test
