#include "batch/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <unordered_set>

#include "batch/results_csv.hpp"
#include "batch/thread_pool.hpp"
#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/resource_limits.hpp"
#include "io/run_scenario.hpp"

namespace hexmpc::batch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// DIR/sweep.json: what wrote here, so merge can count missing runs without the spec.
void write_sweep_record(const SweepSpec& spec, const Expansion& e, const SweepOptions& o,
                        std::size_t selected) {
  nlohmann::json j = {{"sweep", spec.name},
                      {"spec_file", spec.file},
                      {"seed", spec.seed},
                      {"total_runs", e.runs.size()},
                      {"shard", {{"k", o.shard_k}, {"n", o.shard_n}}},
                      {"runs_in_shard", selected},
                      {"parameter_columns", e.parameter_columns}};
  if (spec.sensor_seed == SensorSeed::per_run) j["sensor_seed"] = "per_run";
  io::AtomicFile f(o.out_dir / "sweep.json");
  f.stream() << j.dump(2) << '\n';
  f.commit();
}

// The selected runs that results.csv has no row for yet (a resume skips the others: `skipped`).
std::vector<const RunSpec*> pending_runs(const std::vector<const RunSpec*>& selected,
                                         const ResultsTable& existing, std::size_t& skipped) {
  std::set<std::string> done;
  for (const auto& row : existing.rows) done.insert(row[0]);
  std::vector<const RunSpec*> todo;
  for (const RunSpec* r : selected) {
    if (done.count(r->id))
      ++skipped;
    else
      todo.push_back(r);
  }
  return todo;
}

// The "\rsweep NAME: ... done, ... failed, ... runs/s, ETA ... s" line, at most every 250 ms
// (and once at the end); nothing without a progress stream.
class ProgressLine {
 public:
  ProgressLine(std::ostream* out, const std::string& name, Clock::time_point t0)
      : out_(out), name_(name), t0_(t0), last_(Clock::now() - std::chrono::seconds(1)) {}

  void show(const SweepReport& rep, std::size_t todo, bool final) {
    if (!out_) return;
    const auto now = Clock::now();
    if (!final && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = el > 0 ? static_cast<double>(rep.ran) / el : 0.0;
    const double eta = rate > 0 ? static_cast<double>(todo - rep.ran) / rate : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "\rsweep %s: %zu/%zu done, %zu failed, %.2f runs/s, ETA %.0f s   ",
                  name_.c_str(), rep.skipped + rep.ran, rep.selected, rep.failed, rate, eta);
    *out_ << line << (final ? "\n" : "") << std::flush;
  }

 private:
  std::ostream* out_;
  const std::string& name_;
  Clock::time_point t0_;
  Clock::time_point last_;
};

struct RunResult {
  io::RunVerdict status = io::RunVerdict::error;
  std::string message;
  nlohmann::json summary;
};

// Runs one scenario (its trace, if any, into work_dir); an exception becomes the run's verdict.
RunResult execute_run(const RunSpec& run, const SweepOptions& o, const fs::path& work_dir) {
  RunResult res;
  try {
    io::RunOptions ro;
    if (o.traces != TraceMode::none) ro.out_dir = work_dir;
    ro.interrupt = o.interrupt;
    io::RunReport r = io::run_scenario(run.scenario, ro);
    res.status = r.status;
    res.message = r.record.outcome.message;
    res.summary = std::move(r.summary);
  } catch (const io::InputError& err) {
    res.status = io::RunVerdict::input_error, res.message = err.what();
  } catch (const io::OutputError& err) {
    res.status = io::RunVerdict::output_error, res.message = err.what();
  } catch (const std::exception& err) {
    res.status = io::RunVerdict::error, res.message = err.what();
  }
  return res;
}

// --traces failed: a failed run's trace moves from work_dir to final_dir, another's is removed.
void keep_failed_trace(io::RunVerdict status, const fs::path& work_dir, const fs::path& final_dir) {
  std::error_code ec;
  if (io::is_failure(status)) {
    fs::remove_all(final_dir, ec);
    fs::rename(work_dir, final_dir, ec);
  } else {
    fs::remove_all(work_dir, ec);
  }
}

// The run's row of results.csv: id, seed, its parameters, then the metric cells.
std::vector<std::string> result_cells(const RunSpec& run, const RunResult& res) {
  std::vector<std::string> cells{run.id, std::to_string(run.seed)};
  cells.insert(cells.end(), run.parameters.begin(), run.parameters.end());
  const auto metrics = metric_cells(std::string(io::to_string(res.status)), res.message, res.summary);
  cells.insert(cells.end(), metrics.begin(), metrics.end());
  return cells;
}

// Counts a finished run in the report (the caller holds the lock).
void count_result(SweepReport& rep, const RunResult& res) {
  ++rep.ran;
  if (io::is_failure(res.status)) ++rep.failed;
  if (res.status == io::RunVerdict::input_error || res.status == io::RunVerdict::output_error ||
      res.status == io::RunVerdict::error) {
    ++rep.errors;
  }
  if (res.summary.contains(nlohmann::json::json_pointer("/timing/wall_s")))
    rep.run_wall_s += res.summary["timing"]["wall_s"].get<double>();
}

}  // namespace

std::vector<const RunSpec*> select_runs(const Expansion& e, int k, int n,
                                        const std::vector<std::string>& only_ids) {
  std::unordered_set<std::string> wanted(only_ids.begin(), only_ids.end());
  if (!wanted.empty()) {
    std::unordered_set<std::string> all;
    for (const auto& r : e.runs) all.insert(r.id);
    for (const auto& id : only_ids)
      if (!all.count(id)) throw io::InputError("--id", "", "no run of this sweep has id " + id);
  }
  std::vector<const RunSpec*> out;
  for (std::size_t i : shard_indices(e.runs.size(), k, n))
    if (wanted.empty() || wanted.count(e.runs[i].id)) out.push_back(&e.runs[i]);
  return out;
}

SweepReport run_sweep(const SweepSpec& spec, const Expansion& e, const SweepOptions& o) {
  const auto t0 = Clock::now();
  SweepReport rep;
  rep.total = e.runs.size();
  const auto selected = select_runs(e, o.shard_k, o.shard_n, o.only_ids);
  rep.selected = selected.size();
  io::ensure_directory(o.out_dir);
  write_sweep_record(spec, e, o, selected.size());
  rep.results_file = o.out_dir / "results.csv";
  ResultsWriter writer(rep.results_file, results_header(e.parameter_columns));
  rep.torn_line_dropped = writer.existing().torn_tail;

  const std::vector<const RunSpec*> todo = pending_runs(selected, writer.existing(), rep.skipped);
  if (o.traces != TraceMode::none) io::ensure_directory(o.out_dir / "runs");

  std::mutex m;  // guards the counters and the progress line
  ProgressLine progress(o.progress, spec.name, t0);

  parallel_for(todo.size(), o.jobs, [&](std::size_t i) {
    if (o.interrupt && o.interrupt->load()) return;
    const RunSpec& run = *todo[i];
    const fs::path final_dir = o.out_dir / "runs" / run.id;
    const fs::path work_dir =
        o.traces == TraceMode::failed ? o.out_dir / "runs" / ("." + run.id + ".partial") : final_dir;
    const RunResult res = execute_run(run, o, work_dir);
    std::error_code ec;
    if (res.status == io::RunVerdict::interrupted) {  // not finished: no row, so a resume runs it again
      if (o.traces == TraceMode::failed) fs::remove_all(work_dir, ec);
      return;
    }
    if (o.traces == TraceMode::failed) keep_failed_trace(res.status, work_dir, final_dir);
    writer.append(result_cells(run, res));
    std::lock_guard<std::mutex> lock(m);
    count_result(rep, res);
    progress.show(rep, todo.size(), false);
  });
  rep.interrupted = o.interrupt && o.interrupt->load();
  progress.show(rep, todo.size(), true);
  rep.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return rep;
}

std::pair<int, int> parse_shard(const std::string& text) {
  std::string s = text;
  int k = 1, n = 1;
  if (s.empty()) {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    if (!id || !count) return {1, 1};
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    try {
      k = std::stoi(id) - (min ? std::stoi(min) : 0) + 1;
      n = std::stoi(count);
    } catch (const std::exception&) {
      throw io::InputError("", "", "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT are not integers");
    }
    s = std::to_string(k) + "/" + std::to_string(n);
  }
  const auto slash = s.find('/');
  try {
    std::size_t p1 = 0, p2 = 0;
    if (slash == std::string::npos) throw std::invalid_argument(s);
    k = std::stoi(s.substr(0, slash), &p1);
    n = std::stoi(s.substr(slash + 1), &p2);
    if (p1 != slash || p2 != s.size() - slash - 1) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    throw io::InputError("", "", "--shard expects K/N (1 <= K <= N), got \"" + s + "\"");
  }
  if (n < 1 || k < 1 || k > n)
    throw io::InputError("", "", "--shard expects K/N with 1 <= K <= N, got \"" + s + "\"");
  return {k, n};
}

std::string check_sweep_limits(const std::vector<const RunSpec*>& runs, TraceMode traces, unsigned jobs,
                               bool allow_large) {
  double trace_bytes = 0, largest_memory = 0;
  for (const auto* r : runs) {
    const io::ResourceEstimate e = io::estimate_run(r->scenario, traces != TraceMode::none);
    const std::string refused = io::check_run(r->scenario, e, {}, allow_large);
    if (!refused.empty()) return "run " + r->id + ": " + refused;
    trace_bytes += e.trace_bytes;
    largest_memory = std::max(largest_memory, e.memory_bytes);
  }
  const double parallel =
      static_cast<double>(std::min<std::size_t>(std::max(1u, jobs), std::max<std::size_t>(1, runs.size())));
  return io::check_sweep(static_cast<double>(runs.size()), trace_bytes, largest_memory * parallel, {},
                         allow_large);
}

}  // namespace hexmpc::batch
