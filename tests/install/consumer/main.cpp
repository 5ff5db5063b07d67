// One controller update from the installed library: the scenario file's controller, started at
// its initial state (the start-up solve of (17) and the first update). Prints the six commanded
// thrusts in the trace's number format, for the ctest to compare with `hexmpc run`'s first row.
#include <charconv>
#include <iostream>

#include "io/controller_factory.hpp"
#include "io/errors.hpp"
#include "io/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: hexmpc_consumer SCENARIO.json\n";
    return 2;
  }
  try {
    namespace io = hexmpc::io;
    const io::Scenario s = io::load_scenario(argv[1]);
    const auto controller = io::make_controller(s, io::resolve_yaw_rate(s, io::failure_equilibrium(s)));
    const hexmpc::sim::ControlOutput out = controller->control(0.0, s.initial_state.x);
    if (out.status != hexmpc::sim::ControllerStatus::ok) {
      std::cerr << "hexmpc_consumer: " << out.message << "\n";
      return 3;
    }
    for (int i = 0; i < 6; ++i) {
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, out.thrusts[i]);
      std::cout << (i ? "," : "") << std::string(buf, r.ptr);
    }
    std::cout << "\n";
  } catch (const hexmpc::io::InputError& e) {
    std::cerr << "hexmpc_consumer: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
