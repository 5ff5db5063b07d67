#pragma once
// States of the plant that the plant tests start from.
#include "sim/plant.hpp"

namespace hexmpc::test {

/// Level (q = 1) and at rest at the origin.
inline sim::CvodePlant::State level_at_rest() {
  sim::CvodePlant::State x = sim::CvodePlant::State::Zero();
  x[9] = 1.0;
  return x;
}

}  // namespace hexmpc::test
