#include "model/rotors.hpp"

#include <cmath>
#include <sstream>

#include "model/errors.hpp"

namespace hexmpc::model {

double rotor_azimuth_deg(int rotor) {
  static constexpr std::array<double, kRotorCount> kAzimuth{-30.0, -90.0, -150.0, 150.0, 90.0, 30.0};
  if (rotor < 1 || rotor > kRotorCount) throw ParameterError("", "rotor index must be 1..6");
  return kAzimuth[static_cast<std::size_t>(rotor - 1)];
}

Eigen::Vector2d rotor_direction(int rotor) {
  const double c = std::sqrt(3.0) / 2.0;
  switch (rotor) {
    case 1: return {c, -0.5};
    case 2: return {0.0, -1.0};
    case 3: return {-c, -0.5};
    case 4: return {-c, 0.5};
    case 5: return {0.0, 1.0};
    case 6: return {c, 0.5};
    default: throw ParameterError("", "rotor index must be 1..6");
  }
}

int rotor_spin(int rotor) {
  if (rotor < 1 || rotor > kRotorCount) throw ParameterError("", "rotor index must be 1..6");
  return (rotor % 2 == 1) ? +1 : -1;
}

std::vector<int> paper_case_stopped_rotors(int failure_case) {
  switch (failure_case) {
    case 1: return {6};
    case 2: return {3, 6};
    case 3: return {2, 6};
    case 4: return {1, 6};
    case 5: return {2, 4, 6};
    case 6: return {1, 3, 6};
    case 7: return {1, 5, 6};
    default: throw ParameterError("", "failure case must be 1..7, got " + std::to_string(failure_case));
  }
}

RotorFailure RotorFailure::paper_case(int failure_case) {
  if (failure_case == 0) return RotorFailure{};
  return stopped(paper_case_stopped_rotors(failure_case));
}

RotorFailure RotorFailure::stopped(const std::vector<int>& rotors) {
  RotorFailure failure;
  for (std::size_t k = 0; k < rotors.size(); ++k) {
    const int r = rotors[k];
    const std::string at = "/" + std::to_string(k);
    if (r < 1 || r > kRotorCount) {
      throw ParameterError(at, "expected a rotor number 1..6, got " + std::to_string(r));
    }
    if (failure.stopped_.test(static_cast<std::size_t>(r - 1))) {
      throw ParameterError(at, "rotor " + std::to_string(r) + " is listed twice");
    }
    failure.stopped_.set(static_cast<std::size_t>(r - 1));
  }
  if (failure.working_count() == 0) throw ParameterError("", "at least one rotor must keep working");
  return failure;
}

std::vector<int> RotorFailure::stopped_rotors() const {
  std::vector<int> out;
  for (int r = 1; r <= kRotorCount; ++r)
    if (is_stopped(r)) out.push_back(r);
  return out;
}

std::vector<int> RotorFailure::working_rotors() const {
  std::vector<int> out;
  for (int r = 1; r <= kRotorCount; ++r)
    if (is_working(r)) out.push_back(r);
  return out;
}

int RotorFailure::matching_paper_case() const {
  for (int c = 1; c <= 7; ++c)
    if (stopped_rotors() == paper_case_stopped_rotors(c)) return c;
  return 0;
}

std::string RotorFailure::describe() const {
  const auto s = stopped_rotors();
  if (s.empty()) return "none";
  std::ostringstream os;
  for (std::size_t k = 0; k < s.size(); ++k) os << (k ? "," : "") << s[k];
  return os.str();
}

}  // namespace hexmpc::model
