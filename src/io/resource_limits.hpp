#pragma once
// Up-front estimates of what a run will cost the machine: the bytes of trace.csv it writes and
// the memory its controller allocates, from the scenario alone (before anything runs). `run` and
// `sweep` refuse work beyond the limits below unless given --allow-large.
#include <cstdint>
#include <string>

#include "io/scenario.hpp"

namespace hexmpc::io {

/// Bytes per written trace value: the shortest round-trip text of a double ("-0.123456789012345")
/// and its separator. Measured: 17.2 bytes per value (recommended case 1, 0.3 s), 16.0
/// (recommended case 4, 1 s), 17.7 (case 1 open loop from the paper's tumbling start, 1 s); a
/// hover trace of exact zeros is far shorter. 21 errs high by about 20% on real runs; the
/// longest possible value is 25 bytes ("-1.2345678901234567e-100,").
inline constexpr double kTraceBytesPerValue = 21.0;

/// Default limits, stated in README.md ("Limits").
inline constexpr std::uint64_t kDefaultMaxTraceBytes = 2ull << 30;   // 2 GiB of trace.csv per command
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = 4ull << 30;  // 4 GiB of controller memory at once
inline constexpr std::uint64_t kDefaultMaxSweepRuns = 1000000;       // runs in one sweep file

/// Beyond this many control samples a run cannot be represented (the sample index is a long and
/// times are k * dt in doubles), whatever the flags: 2^50, about 36 years at 1 ms.
inline constexpr double kMaxSamples = 1125899906842624.0;

struct ResourceEstimate {
  double samples = 0;          // control samples, duration / dt (+1 for the final one)
  double trace_rows = 0;       // rows of trace.csv (0 when no trace is written)
  double trace_columns = 0;    // columns of trace.csv
  double trace_bytes = 0;      // estimated size of trace.csv [bytes]
  double memory_bytes = 0;     // estimated memory of the controller and its per-update record [bytes]
  std::string memory_figures;  // the settings that size it, for a refusal ("N = 50, kmax = 5")
  std::string memory_advice;   // what lowers it ("lower /controller/N or /controller/kmax")
};

/// Estimates one run of `s`. `write_trace` is false for --no-trace (output.trace = false is read
/// from the scenario). Doubles, so that absurd inputs (duration 1e300) do not overflow.
ResourceEstimate estimate_run(const Scenario& s, bool write_trace);

struct ResourceLimits {
  std::uint64_t max_trace_bytes = kDefaultMaxTraceBytes;
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  std::uint64_t max_sweep_runs = kDefaultMaxSweepRuns;
};

/// "1.5 GiB", "812 MiB", "4.2 kB"-style sizes for messages.
std::string format_bytes(double bytes);

/// Checks a run against the limits. Returns "" when it is within them, else a message saying
/// what was estimated, the limit, and (when the limit may be lifted) "--allow-large". Runs
/// beyond kMaxSamples are refused even with allow_large.
std::string check_run(const Scenario& s, const ResourceEstimate& e, const ResourceLimits& limits,
                      bool allow_large);

/// check_run with the default limits, as `hexmpc run` and `validate` (and the Python module)
/// apply it: throws InputError(s.source, "", "refused: ...") when the run is refused.
void require_within_limits(const Scenario& s, bool write_trace, bool allow_large);

/// Checks a whole sweep: `runs` runs (of the shard) writing `trace_bytes` of traces together,
/// `memory_bytes` at once (the largest run times the jobs in parallel). Same contract as check_run.
std::string check_sweep(double runs, double trace_bytes, double memory_bytes, const ResourceLimits& limits,
                        bool allow_large);

}  // namespace hexmpc::io
