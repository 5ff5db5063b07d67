#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace hexmpc::io {

/// The CPU model from /proc/cpuinfo ("unknown" elsewhere).
std::string cpu_model();
/// Software version, compiler, build type and flags, CPU model and core count, for summaries.
nlohmann::json software_and_machine();

}  // namespace hexmpc::io
