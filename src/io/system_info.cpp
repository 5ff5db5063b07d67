#include "io/system_info.hpp"

#include <fstream>
#include <thread>

#include "solver/cpu_dispatch.hpp"

namespace hexmpc::io {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

nlohmann::json software_and_machine() {
  return {{"hexmpc_version", HEXMPC_VERSION},
          {"build_type", HEXMPC_BUILD_TYPE},
          {"compiler", HEXMPC_COMPILER},
          {"cxx_flags", HEXMPC_CXX_FLAGS},
#ifdef NDEBUG
          {"assertions", false},
#else
          {"assertions", true},
#endif
          {"kernels", solver::kernel_target()},  // the clone of the hot kernels that runs (issue 26)
          {"cpu_model", cpu_model()},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

}  // namespace hexmpc::io
