#pragma once
// The hexagon's symmetries (issue 27): every set of one to three stopped rotors is the image of
// one of the paper's seven cases (Sec. 2.2) under one of the 12 symmetries of the hexagon, the
// rotations by k x 60 degrees and the reflections. An element that maps odd rotors (spin +1,
// Eq. 3) onto even ones flips every rotor's spin relative to its new place: the image then flies
// as a mirror image, its yaw direction reversed (of the case, or, for the chiral shape of case 6,
// of the case's mirror twin, which no exact symmetry maps onto it). One that keeps the spins' pattern
// maps the case onto itself as a rigid motion (a rotation by 120 or 240 degrees), or as a mirror
// whose own reflection cancels the flip.
//
// The layout is symmetric; the airframe need not be: Table 4's inertia has Ixx != Iyy and products
// of inertia, so an image is the case only up to the inertia. Weights and references indexed by
// rotor map exactly (io/paper_tables.hpp's set_design). The image's own Appendix B solve is no
// image of the case's: its multi-start lands on other branches (with u_max 12 N, rotors 1 and 6
// stopped spin at -11.8 rad/s, their image 3 and 4 at +42.4, 1 and 2 at -64.0), so an image takes
// the case's yaw rate, reversed for a mirror image.
#include <array>

#include "model/rotors.hpp"

namespace hexmpc::model {

struct CaseSymmetry {
  int paper_case = 0;  // 1..7
  /// rotor_of_case[i - 1]: the rotor of the set that plays rotor i of the case.
  std::array<int, kRotorCount> rotor_of_case{1, 2, 3, 4, 5, 6};
  int rotation = 0;           // k of the rotation by k x 60 degrees (applied after the reflection)
  bool reflected = false;     // the element includes the reflection across body x (rotor r -> 7 - r)
  bool yaw_reversed = false;  // the element maps odd rotors onto even ones (see above)
};

/// The image of rotor r under the element (reflection first, then the rotation by k x 60 degrees,
/// counter-clockwise seen from +z: rotor r moves to the azimuth of rotor r - k).
int map_rotor(int rotor, int rotation, bool reflected);

/// The paper case a set of 1 to 3 stopped rotors is an image of, and the element that maps the
/// case's set onto it (the first found, rotations before reflections). Throws ParameterError for
/// an empty set or one of more than three rotors.
CaseSymmetry case_symmetry(const RotorFailure& stopped);

}  // namespace hexmpc::model
