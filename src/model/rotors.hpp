#pragma once
// Rotor layout (Eq. 3) and rotor failures (Sec. 2.2).
#include <array>
#include <bitset>
#include <string>
#include <vector>

#include "model/types.hpp"

namespace hexmpc::model {

/// Azimuth of rotor i (1-based) in degrees, counter-clockwise from body +x seen from +z.
/// The layout follows from the columns of T in Eq. (3): -30, -90, -150, 150, 90, 30 degrees.
double rotor_azimuth_deg(int rotor);

/// Unit vector (cos a, sin a) from the centre to rotor i in the body x-y plane, exact for the
/// azimuths above (sqrt(3)/2 and 1/2).
Eigen::Vector2d rotor_direction(int rotor);

/// Spin direction of rotor i: +1 for rotors 1, 3, 5 (yaw torque +k f), -1 for 2, 4, 6 (Eq. 3).
int rotor_spin(int rotor);

/// Which rotors are stopped. Rotor numbers are 1-based, as in the paper.
class RotorFailure {
 public:
  RotorFailure() = default;
  /// One of the paper's named cases 1..7 (Sec. 2.2); 0 means no failure.
  static RotorFailure paper_case(int failure_case);
  /// An explicit set of stopped rotors (each 1..6, no repeats).
  static RotorFailure stopped(const std::vector<int>& rotors);

  bool is_stopped(int rotor) const { return stopped_.test(static_cast<std::size_t>(rotor - 1)); }
  bool is_working(int rotor) const { return !is_stopped(rotor); }
  int working_count() const { return kRotorCount - static_cast<int>(stopped_.count()); }
  std::vector<int> stopped_rotors() const;
  std::vector<int> working_rotors() const;
  /// The paper's case number this set equals, or 0 when it is none of them (or no failure).
  int matching_paper_case() const;
  /// "1,6" style list, "none" when every rotor works.
  std::string describe() const;

 private:
  std::bitset<kRotorCount> stopped_;
};

/// The rotors the paper stops in case 1..7 (Sec. 2.2).
std::vector<int> paper_case_stopped_rotors(int failure_case);

}  // namespace hexmpc::model
