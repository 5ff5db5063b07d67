#pragma once
// A sweep file: a base scenario (or a list of whole scenarios, or failure cases) and axes, each a
// JSON pointer into the scenario with a list of values (grid: the axes are crossed) or a random
// distribution sampled `count` times from the sweep seed. Validated as strictly as a scenario:
// every error names the file, the JSON path and what was expected. See docs/sweeps.md.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "model/named_enum.hpp"

namespace hexmpc::batch {

/// One scenario document a sweep starts from: a file, or an object inside the sweep file.
struct ScenarioSource {
  std::string label;               // the "scenario" column: the file's stem or the object's name
  nlohmann::json doc;              // the scenario as written
  std::string file;                // for messages
  std::filesystem::path base_dir;  // relative paths inside the scenario resolve against it
};

struct GridAxis {
  std::string name;                   // column name (default: the pointer)
  std::vector<std::string> pointers;  // every pointer gets the same value
  std::vector<nlohmann::json> values;
};

enum class Distribution { uniform, normal, log_uniform, unit_quaternion, uniform_ball, integer_uniform };
/// Their names in a sweep file (/random/axes/K/distribution).
inline constexpr NameTable<Distribution, 6> kDistributionNames{
    {{Distribution::uniform, "uniform"},
     {Distribution::normal, "normal"},
     {Distribution::log_uniform, "log_uniform"},
     {Distribution::unit_quaternion, "unit_quaternion"},
     {Distribution::uniform_ball, "uniform_ball"},
     {Distribution::integer_uniform, "integer_uniform"}}};

struct RandomAxis {
  std::string name;
  std::vector<std::string> pointers;
  Distribution distribution = Distribution::uniform;
  double min = 0, max = 0;      // uniform, log_uniform; normal: optional truncation bounds
  bool bounded = false;         // normal only: min/max given
  double mean = 0, stddev = 1;  // normal
  double radius = 1;            // uniform_ball: a vector uniform in the ball |v| <= radius
  int dimension = 3;            // uniform_ball
  int width() const {           // numbers per sample
    return distribution == Distribution::unit_quaternion ? 4
           : distribution == Distribution::uniform_ball  ? dimension
                                                         : 1;
  }
};

/// Where a run's sensor noise seed (/sensors/seed) comes from.
///  - scenario: the scenario's own value (default 1), so every run draws the same noise;
///  - per_run: the run's seed column (its top 53 bits, the range a scenario's seed takes). The
///    seed derives from the id of the run as written; the id is then that of the seeded scenario.
enum class SensorSeed { scenario, per_run };

struct SweepSpec {
  std::string file;  // the sweep file, for messages
  std::string name, description;
  std::uint64_t seed = 0;
  bool scenario_axis = false;             // "scenarios" was given: a "scenario" column
  std::vector<ScenarioSource> scenarios;  // "base" gives exactly one
  std::vector<int> cases;                 // "cases": /failure = {"case": k} for each, crossed
  std::vector<std::pair<std::string, nlohmann::json>> set;  // applied to every run, before the axes
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  long count = 0;  // random samples (0 when there are no random axes)
  SensorSeed sensor_seed = SensorSeed::scenario;
};

SweepSpec load_sweep_spec(const std::filesystem::path& file);
SweepSpec parse_sweep_spec(const nlohmann::json& doc, const std::string& file,
                           const std::filesystem::path& base_dir);

std::string to_string(Distribution d);

}  // namespace hexmpc::batch
