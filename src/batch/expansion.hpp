#pragma once
// Expansion of a sweep into runs: scenarios x cases x grid points x random samples, each a
// complete scenario document, validated, with its id and seed. Random sample k draws the same
// values in every scenario, case and grid point (paired comparisons), and depends only on the
// sweep seed, the axis and k: adding samples or axes after it does not change it.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch/sweep_spec.hpp"
#include "io/scenario.hpp"

namespace hexmpc::batch {

struct RunSpec {
  std::size_t index = 0;  // position in the expansion (shards take every N-th)
  std::string id;         // hex16(fnv1a64(doc.dump()))
  std::uint64_t seed = 0; // run_seed(sweep seed, id)
  std::vector<std::string> parameters;  // CSV cells, one per Expansion::parameter_columns
  nlohmann::json doc;     // the run's scenario document
  io::Scenario scenario;  // doc, validated
};

struct Expansion {
  std::vector<std::string> parameter_columns;
  std::vector<RunSpec> runs;
};

/// How many runs expand(spec) builds (scenarios x cases x grid points x random samples), counted
/// without building them; a double, so that an absurd grid does not overflow.
double count_runs(const SweepSpec& spec);

/// Builds and validates every run. Throws InputError: a run whose scenario is invalid is named
/// by the scenario path and its swept values.
Expansion expand(const SweepSpec& spec);

/// The values random axis `axis` takes in sample `k` (width() numbers).
std::vector<double> random_sample(const RandomAxis& axis, std::uint64_t sweep_seed, std::size_t axis_index, std::size_t k);

/// Indices of the runs in shard k of n (1-based k): every n-th run starting at k - 1.
std::vector<std::size_t> shard_indices(std::size_t runs, int k, int n);

/// Formats a number for CSV: the shortest text that reads back to the same double.
std::string format_number(double v);

}  // namespace hexmpc::batch
