#include "io/schedule_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/errors.hpp"

namespace hexmpc::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

sim::ThrustSchedule read_thrust_schedule(const std::filesystem::path& file) {
  const std::string f = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(f, "", "thrust schedule cannot be opened for reading");
  std::string line;
  if (!std::getline(in, line)) throw InputError(f, "line 1", "empty file, expected the header t,u1,u2,u3,u4,u5,u6");
  const std::vector<std::string> expected{"t", "u1", "u2", "u3", "u4", "u5", "u6"};
  if (split(line) != expected) throw InputError(f, "line 1", "expected the header t,u1,u2,u3,u4,u5,u6, got \"" + line + "\"");
  sim::ThrustSchedule s;
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split(line);
    const std::string where = "line " + std::to_string(n);
    if (cells.size() != 7) throw InputError(f, where, "expected 7 values, got " + std::to_string(cells.size()));
    double v[7];
    for (int i = 0; i < 7; ++i) {
      const std::string& c = cells[static_cast<std::size_t>(i)];
      const auto r = std::from_chars(c.data(), c.data() + c.size(), v[i]);
      if (r.ec != std::errc() || r.ptr != c.data() + c.size() || !std::isfinite(v[i])) {
        throw InputError(f, where, "column " + expected[static_cast<std::size_t>(i)] + ": expected a finite number, got \"" + c + "\"");
      }
    }
    if (!s.t.empty() && !(v[0] > s.t.back())) throw InputError(f, where, "times must increase strictly");
    if (s.t.empty() && v[0] > 0.0) throw InputError(f, where, "the first row must start at t <= 0");
    s.t.push_back(v[0]);
    s.u.emplace_back(Thrusts(Eigen::Map<const Thrusts>(v + 1)));
  }
  if (s.t.empty()) throw InputError(f, "", "no rows after the header");
  return s;
}

}  // namespace hexmpc::io
