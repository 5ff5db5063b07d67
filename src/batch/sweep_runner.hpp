#pragma once
// Runs a sweep's shard in a thread pool, appending each finished run to DIR/results.csv and
// skipping runs already there (resume). Each run builds its own controller, plant and SUNDIALS
// context, so runs share nothing but the results file.
#include <atomic>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "batch/expansion.hpp"
#include "batch/sweep_spec.hpp"
#include "model/named_enum.hpp"

namespace hexmpc::batch {

enum class TraceMode { none, all, failed };
/// Their names (hexmpc sweep --traces, hexmpc.sweep(traces=)).
inline constexpr NameTable<TraceMode, 3> kTraceModeNames{
    {{TraceMode::none, "none"}, {TraceMode::all, "all"}, {TraceMode::failed, "failed"}}};

struct SweepOptions {
  std::filesystem::path out_dir;
  unsigned jobs = 1;
  int shard_k = 1, shard_n = 1;         // run shard k of n (1-based)
  std::vector<std::string> only_ids;    // when non-empty: only these runs (still within the shard)
  TraceMode traces = TraceMode::none;   // DIR/runs/<id>/{trace.csv,summary.json}
  const std::atomic<bool>* interrupt = nullptr;
  std::ostream* progress = nullptr;     // a terminal: one updating line
};

struct SweepReport {
  std::size_t total = 0;      // runs in the sweep
  std::size_t selected = 0;   // in this shard (and --id list)
  std::size_t skipped = 0;    // already in results.csv
  std::size_t ran = 0;        // rows written now
  std::size_t failed = 0;     // of those: status other than completed / recovered
  std::size_t errors = 0;     // of those: the run threw (input_error, output_error, error)
  bool interrupted = false;
  bool torn_line_dropped = false;
  double wall_s = 0;          // of this call
  double run_wall_s = 0;      // sum of the runs' own closed-loop wall times
  std::filesystem::path results_file;
};


/// The runs of shard k of n, in expansion order, restricted to `only_ids` when given.
/// Throws io::InputError for an id that is not in the sweep.
std::vector<const RunSpec*> select_runs(const Expansion& e, int k, int n, const std::vector<std::string>& only_ids);

/// The shard "K/N" (1 <= K <= N) of `text`; when empty, from SLURM_ARRAY_TASK_ID / _COUNT (/ _MIN)
/// when set (a Slurm job array), else 1/1. Throws io::InputError.
std::pair<int, int> parse_shard(const std::string& text);

/// "" or why the runs are refused (README: Limits): too many runs, too many trace bytes for
/// `traces` (failed counted as if every run failed), or too much memory for `jobs` runs at once.
std::string check_sweep_limits(const std::vector<const RunSpec*>& runs, TraceMode traces, unsigned jobs, bool allow_large);

/// Throws io::OutputError (results file, directories) or io::InputError (a foreign results file).
SweepReport run_sweep(const SweepSpec& spec, const Expansion& e, const SweepOptions& options);

}  // namespace hexmpc::batch
