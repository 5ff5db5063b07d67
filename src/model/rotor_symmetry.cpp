#include "model/rotor_symmetry.hpp"

#include <string>

#include "model/errors.hpp"

namespace hexmpc::model {

int map_rotor(int rotor, int rotation, bool reflected) {
  const int r = reflected ? kRotorCount + 1 - rotor : rotor;
  return ((r - 1 - rotation) % kRotorCount + kRotorCount) % kRotorCount + 1;
}

CaseSymmetry case_symmetry(const RotorFailure& stopped) {
  const int n = kRotorCount - stopped.working_count();
  if (n < 1 || n > 3) {
    throw ParameterError("", "a symmetry image of a paper case stops 1 to 3 rotors, got " +
                                 std::to_string(n) + " (" + stopped.describe() + ")");
  }
  for (int c = 1; c <= 7; ++c) {
    const std::vector<int> case_set = paper_case_stopped_rotors(c);
    if (static_cast<int>(case_set.size()) != n) continue;
    for (int reflected = 0; reflected <= 1; ++reflected) {
      for (int k = 0; k < kRotorCount; ++k) {
        bool image = true;
        for (int r : case_set) image = image && stopped.is_stopped(map_rotor(r, k, reflected != 0));
        if (!image) continue;
        CaseSymmetry s;
        s.paper_case = c;
        s.rotation = k;
        s.reflected = reflected != 0;
        for (int i = 1; i <= kRotorCount; ++i)
          s.rotor_of_case[static_cast<std::size_t>(i - 1)] = map_rotor(i, k, s.reflected);
        s.yaw_reversed = rotor_spin(s.rotor_of_case[0]) != rotor_spin(1);
        return s;
      }
    }
  }
  throw ParameterError("", "no paper case maps onto stopped rotors " + stopped.describe());  // unreachable
}

}  // namespace hexmpc::model
