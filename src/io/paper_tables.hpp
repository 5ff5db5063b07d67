#pragma once
// The paper's per-case design values, used as the defaults of a scenario's cost section:
// Table 1 (input references), Table 2 (state weights), Table 3 (input and dummy weights), and
// Eq. (22) with w3bar = -11.2 rad/s for case 4 (Sec. 3.3).
#include <array>

namespace hexmpc::io {

struct PaperCaseDesign {
  std::array<double, 13> state_weights;
  std::array<double, 6> input_weights;
  std::array<double, 6> dummy_weights;
  std::array<double, 6> input_reference;  // [N], from the mg fractions of Table 1
  bool spinning;                          // cases 4, 6, 7 use the yaw-rate reference (22)
};

/// Case 1..7 of Sec. 2.2. Case 0 (six rotors) takes Table 7/9's six-rotor row for the inputs and
/// Table 2's case 1 row for the state (Table 8's six-rotor row is cut off in the paper).
PaperCaseDesign paper_case_design(int failure_case, double mass, double gravity);

inline constexpr double kPaperCase4YawRate = -11.2;  // rad/s, Sec. 3.3

}  // namespace hexmpc::io
