#pragma once
// Runs one validated scenario: builds its controller and actuators (controller_factory.hpp),
// flies the closed loop, judges the outcome (recovery_judge.hpp), and writes DIR/trace.csv and
// DIR/summary.json (summary_writer.hpp) whole, or not at all.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/controller_factory.hpp"
#include "io/recovery_judge.hpp"
#include "io/scenario.hpp"
#include "io/summary_writer.hpp"
#include "io/trace_rows.hpp"
#include "sim/closed_loop.hpp"

namespace hexmpc::io {

struct RunOptions {
  std::optional<std::filesystem::path> out_dir;  // none: run without writing files
  bool write_trace = true;                       // overridden off by output.trace = false
  TraceBuffer* memory_trace = nullptr;           // also keeps the trace in memory (the Python module)
  const std::atomic<bool>* interrupt = nullptr;
};

struct RunReport {
  sim::RunRecord record;
  RunVerdict status = RunVerdict::completed;  // the summary's "status"
  nlohmann::json summary;
  std::filesystem::path trace_file, summary_file;
  std::vector<double> update_us;          // per-update solve times of a C/GMRES controller [us]
  std::vector<std::int32_t> update_work;  // their evaluations of F (13), beside update_us
  std::vector<std::string> warnings;      // feasibility_warnings(), also in the summary's "warnings"
};

/// Runs it. The summary's "trace" block describes the trace file, or the memory trace when no
/// file is written ("file": null). Throws OutputError if the files cannot be written; numerical failures are
/// statuses.
RunReport run_scenario(const Scenario& s, const RunOptions& options);

}  // namespace hexmpc::io
