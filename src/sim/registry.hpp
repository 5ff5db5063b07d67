#pragma once
// The closed sets a C/GMRES controller is built from, each listed once: the attitude models and
// the bound formulations. An entry gives its scenario name and its enum value; the scenario
// reader (names), the controller factory (io/controller_factory.cpp) and `hexmpc bench` dispatch
// through these lists, so a new model or bound policy is added here and in its own files only
// (README, "Where to add ...").
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "model/euler_model.hpp"
#include "model/named_enum.hpp"
#include "model/quaternion_model.hpp"
#include "ocp/bound_formulations.hpp"
#include "ocp/euler_state_cost.hpp"
#include "ocp/quaternion_state_cost.hpp"

namespace hexmpc::sim {

/// A list of entries, each with `Type`, a constexpr `id` and a constexpr `name`.
template <class... Entry>
struct Registry {
  using Id = std::common_type_t<decltype(Entry::id)...>;
  static constexpr NameTable<Id, sizeof...(Entry)> names{{{Entry::id, Entry::name}...}};

  /// f(Entry{}) for the entry with this id: one instantiation per entry, a run-time choice. Every
  /// f(Entry{}) must have the same type.
  template <class F>
  static decltype(auto) dispatch(Id id, F&& f) {
    return dispatch_from<F, Entry...>(id, f);
  }

 private:
  template <class F, class E, class... Rest>
  static decltype(auto) dispatch_from(Id id, F& f) {
    if constexpr (sizeof...(Rest) == 0) {
      if (E::id != id) throw std::logic_error("registry: no entry for this id");
      return f(E{});
    } else {
      if (E::id == id) return f(E{});
      return dispatch_from<F, Rest...>(id, f);
    }
  }
};

/// The attitude models (/controller/model).
enum class AttitudeModel { quaternion, euler };

template <class M, AttitudeModel Id>
struct ModelEntry {
  using Type = M;
  static constexpr AttitudeModel id = Id;
  static constexpr std::string_view name = M::name;
};

using AttitudeModels = Registry<ModelEntry<model::QuaternionModel, AttitudeModel::quaternion>,
                                ModelEntry<model::EulerModel, AttitudeModel::euler>>;

/// The bound formulations of (18) (/controller/bounds): ocp/bound_formulations.hpp.
template <class B>
struct BoundEntry {
  using Type = B;
  static constexpr ocp::BoundFormulation id = B::formulation;
  static constexpr std::string_view name = B::name;
};

using BoundPolicies = Registry<BoundEntry<ocp::DummyInputBounds>, BoundEntry<ocp::FischerBurmeisterBounds>>;

}  // namespace hexmpc::sim
