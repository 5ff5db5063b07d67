#pragma once
// Small, fast sweep files for the batch tests and helpers to compare results files.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "batch/results_csv.hpp"
#include "support/cli.hpp"

namespace hexmpc::test {

/// Open loop from hover.json, 0.2 s: 2 grid values x 3 random body rates = 6 runs.
inline std::string open_loop_spec(const std::string& extra = "") {
  return R"({
  "name": "fast",
  "seed": 7,
  "base": ")" + source_path("configs/hover.json").string() + R"(",
  "set": {"/simulation/duration": 0.2, "/output/trace_every": 50},
  "grid": [{"name": "u1", "pointer": "/controller/thrusts/0", "values": [2.6, 2.7]}],
  "random": {"count": 3, "axes": [
    {"name": "w", "pointer": "/initial_state/angular_velocity", "distribution": "uniform_ball", "radius": 1}]})" +
         extra + "\n}\n";
}

/// C/GMRES case 1, 0.05 s: attitude weight x 2, input weight x 2 = 4 runs.
inline std::string cgmres_spec() {
  return R"({
  "name": "cgmres_fast",
  "base": ")" + source_path("configs/paper/case1.json").string() + R"(",
  "set": {"/simulation/duration": 0.05, "/output/trace": false},
  "grid": [
    {"name": "attitude_weight", "pointer": ["/cost/state_weights/10", "/cost/state_weights/11"], "values": [10, 25]},
    {"name": "input_weight", "pointer": ["/cost/input_weights/0", "/cost/input_weights/1"], "values": [1, 3]}]
}
)";
}

/// The rows of a results file without its timing columns, sorted by id: what must not depend on
/// jobs, shards or resumes.
inline std::vector<std::vector<std::string>> comparable_rows(const std::filesystem::path& file) {
  const auto t = batch::read_results(file);
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : t.rows) {
    std::vector<std::string> keep;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (!batch::timing_columns().count(t.header[i])) keep.push_back(t.header[i] + "=" + r[i]);
    rows.push_back(keep);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace hexmpc::test
