#pragma once
// The registry of the real-time methods a scenario can name (/controller/type): the type's
// enum value and name, its settings section and its entry of the method table
// (io/controller_methods.hpp). A method lives in io/method_NAME.{hpp,cpp} (its section, its
// field list, how it is read, written, documented and built); this file lists it.
#include <array>

#include "io/method_cgmres.hpp"
#include "io/method_open_loop.hpp"
#include "model/named_enum.hpp"

namespace hexmpc::io {

/// /controller/type.
enum class ControllerType { open_loop, cgmres };
inline constexpr NameTable<ControllerType, 2> kControllerTypeNames{
    {{ControllerType::open_loop, "open_loop"}, {ControllerType::cgmres, "cgmres"}}};

/// /controller: the type, the sample period and the settings of every method (only the type's are
/// read; the others keep their defaults).
struct ControllerSection {
  ControllerType type = ControllerType::open_loop;
  double dt = 1e-3;  // control sample period [s]
  OpenLoopSection open_loop;
  CgmresSection cgmres;
};

/// Every method's table entry, in the order of ControllerType.
inline constexpr std::array kControllerMethods{&open_loop_method, &cgmres_method};
static_assert(kControllerMethods.size() == kControllerTypeNames.size(),
              "every /controller/type has a method");

}  // namespace hexmpc::io
