#pragma once
#include <filesystem>

#include "sim/open_loop.hpp"

namespace hexmpc::io {

/// Reads a thrust schedule CSV with the header t,u1,u2,u3,u4,u5,u6 (extra columns are an
/// error), times strictly increasing from <= 0, finite thrusts. Errors name the file and line.
sim::ThrustSchedule read_thrust_schedule(const std::filesystem::path& file);

}  // namespace hexmpc::io
