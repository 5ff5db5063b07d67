#pragma once
// Combines the results.csv of several sweep outputs (shards, machines) into one file. A run id
// seen twice with the same cells (timing columns aside) is kept once; with different cells it is
// a conflict and nothing is written. Given the sweep's expansion, missing and unknown ids are
// listed and rows come out in expansion order; otherwise in id order, and the expected run count
// comes from the inputs' sweep.json when they agree.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "batch/expansion.hpp"

namespace hexmpc::batch {

struct MergeReport {
  std::size_t inputs = 0, rows_read = 0, rows_written = 0, identical_duplicates = 0;
  std::vector<std::string> conflicts;  // ids with differing rows
  std::vector<std::string> missing;    // ids of the expansion with no row (spec given)
  std::vector<std::string> unknown;    // ids not in the expansion (spec given)
  std::vector<std::string> torn_inputs;  // inputs whose torn last line was ignored
  std::optional<std::size_t> expected_total;  // from the spec or the inputs' sweep.json
};

/// Each input is a sweep output directory (its results.csv) or a results file. Writes `out`
/// atomically unless there are conflicts. Throws io::InputError (unreadable inputs, differing
/// columns) and io::OutputError.
MergeReport merge_results(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out,
                          const Expansion* expected);

}  // namespace hexmpc::batch
