#pragma once
// The open-loop "method" (/controller/type = "open_loop"): constant thrusts or a schedule, no
// feedback. Read, written, documented and built in io/method_open_loop.cpp.
#include <optional>
#include <string>

#include "model/types.hpp"
#include "sim/open_loop.hpp"

namespace hexmpc::io {

struct ControllerMethod;

/// /controller with type open_loop.
struct OpenLoopSection {
  std::optional<Thrusts> thrusts;            // constant thrusts
  std::optional<std::string> schedule_file;  // resolved path of a t,u1..u6 CSV
  sim::ThrustSchedule schedule;
};

/// Its entry of the method table.
const ControllerMethod& open_loop_method();

}  // namespace hexmpc::io
