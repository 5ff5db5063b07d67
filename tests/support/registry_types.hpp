#pragma once
// The registries of sim/registry.hpp as GoogleTest type lists: every attitude model, every bound
// policy, and every (model, bound policy) pair, generated from sim::AttitudeModels and
// sim::BoundPolicies, so a typed test over them runs for a new registry entry with nothing to add
// (the derivative harness, tests/ocp/test_derivative_harness.cpp, and the no-allocation check,
// tests/solver/test_cgmres_no_malloc.cpp). A Wrap template maps each model (the no-allocation
// check runs on a model type of its own translation unit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "sim/registry.hpp"

namespace hexmpc::test {

/// The registry's entries' types, as a tuple.
template <class Registry>
struct EntryTypes;
template <class... Entry>
struct EntryTypes<sim::Registry<Entry...>> {
  using type = std::tuple<typename Entry::Type...>;
};

/// A registry's number of entries.
template <class Registry>
constexpr std::size_t registry_size = std::tuple_size_v<typename EntryTypes<Registry>::type>;

template <class M>
using Unwrapped = M;

/// One (model, bound policy) pair of the harness; Model may be a wrapper of RegistryModel.
template <class RegistryModel, class B, template <class> class Wrap = Unwrapped>
struct ModelAndBounds {
  using Model = Wrap<RegistryModel>;
  using Bounds = B;
  static std::string name() { return std::string(RegistryModel::name) + "_" + std::string(B::name); }
};

/// Every model with every bound policy, model-major, as a tuple of ModelAndBounds.
template <class Models, class Bounds, template <class> class Wrap>
struct CrossProduct;
template <class... M, class... B, template <class> class Wrap>
struct CrossProduct<std::tuple<M...>, std::tuple<B...>, Wrap> {
  template <class One>
  using Row = std::tuple<ModelAndBounds<One, B, Wrap>...>;
  using type = decltype(std::tuple_cat(std::declval<Row<M>>()...));
};

template <class Tuple>
struct AsTypes;
template <class... T>
struct AsTypes<std::tuple<T...>> {
  using type = ::testing::Types<T...>;
};

using ModelTuple = EntryTypes<sim::AttitudeModels>::type;
using BoundTuple = EntryTypes<sim::BoundPolicies>::type;
template <template <class> class Wrap = Unwrapped>
using PairTuple = typename CrossProduct<ModelTuple, BoundTuple, Wrap>::type;

/// Every attitude model of sim::AttitudeModels.
using RegisteredModels = AsTypes<ModelTuple>::type;
/// Every (model, bound policy) pair of sim::AttitudeModels x sim::BoundPolicies.
template <template <class> class Wrap = Unwrapped>
using RegisteredPairs = typename AsTypes<PairTuple<Wrap>>::type;

// The lists are the registries' own: as many types as entries (a third model or policy makes the
// harness instantiate for it, and CoversEveryRegistryEntry checks the suites registered).
static_assert(std::tuple_size_v<ModelTuple> == sim::AttitudeModels::names.size());
static_assert(std::tuple_size_v<BoundTuple> == sim::BoundPolicies::names.size());
static_assert(std::tuple_size_v<PairTuple<>> ==
              sim::AttitudeModels::names.size() * sim::BoundPolicies::names.size());

/// Names the typed tests' instances by the registry's names ("quaternion", "euler_dummy", ...).
struct RegistryNames {
  template <class T>
  static std::string GetName(int) {
    if constexpr (std::is_class_v<decltype(T::name)>) {
      return std::string(T::name);  // a model: its std::string_view name
    } else {
      return T::name();  // a ModelAndBounds
    }
  }
};

/// Every name the registries give to a model or a (model, bound policy) pair, as RegistryNames
/// names them, to compare with the suites GoogleTest registered.
inline std::vector<std::string> registry_model_names() { return names_of(sim::AttitudeModels::names); }
inline std::vector<std::string> registry_pair_names() {
  std::vector<std::string> out;
  for (const auto& m : sim::AttitudeModels::names) {
    for (const auto& b : sim::BoundPolicies::names)
      out.push_back(std::string(m.name) + "_" + std::string(b.name));
  }
  return out;
}

/// The instance names of the typed suite `suite` that GoogleTest registered ("suite/<name>"),
/// sorted: registration happens at start-up, whatever a filter then runs.
inline std::vector<std::string> registered_instances(const std::string& suite) {
  std::vector<std::string> out;
  const auto& unit = *::testing::UnitTest::GetInstance();
  const std::string prefix = suite + "/";
  for (int i = 0; i < unit.total_test_suite_count(); ++i) {
    const std::string name = unit.GetTestSuite(i)->name();
    if (name.compare(0, prefix.size(), prefix) == 0) out.push_back(name.substr(prefix.size()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hexmpc::test
