#pragma once
// The paper's per-case design values, used as the defaults of a scenario's cost section:
// Table 1 (input references), Table 2 (state weights), Table 3 (input and dummy weights), and
// Eq. (22) with w3bar = -11.2 rad/s for case 4 (Sec. 3.3).
#include <array>

#include "model/rotor_symmetry.hpp"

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
/// configs/recommended/case6.json's w3bar: case 6 at case 4's rate, since its Appendix B rate (-56.6
/// rad/s, 1.1 rad per prediction step at N = 50) defeats the forward-Euler prediction (paper-notes).
inline constexpr double kRecommendedCase6YawRate = -11.2;  // rad/s

/// The design of a controller for any set of stopped rotors: the paper case's own for none (case 0)
/// or a case's set; for any other set of one to three, that of the case the set is an image of under
/// the hexagon's symmetries (model/rotor_symmetry.hpp), each per-rotor value carried to the rotor
/// that plays its part. `symmetry` is the identity for six rotors and for a case's own set.
struct SetDesign {
  PaperCaseDesign design;
  model::CaseSymmetry symmetry;  // symmetry.paper_case: 0 for six rotors, else the case of the class
  bool image = false;            // true when the set is not the case's own set
};
SetDesign set_design(const model::RotorFailure& stopped, double mass, double gravity);

}  // namespace hexmpc::io
