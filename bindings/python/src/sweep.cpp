// hexmpc.sweep: `hexmpc sweep` through the same functions of batch/ (the limits, expand,
// select_runs, run_sweep), returning the results table.
#include <charconv>
#include <filesystem>
#include <limits>
#include <optional>
#include <tuple>

#include "batch/expansion.hpp"
#include "batch/results_csv.hpp"
#include "batch/sweep_runner.hpp"
#include "batch/sweep_spec.hpp"
#include "batch/thread_pool.hpp"
#include "common.hpp"
#include "io/errors.hpp"
#include "io/resource_limits.hpp"

namespace hexmpc::python {

namespace {

struct SweepResult {
  std::string name;
  batch::SweepReport report;
  std::string results_file;
  unsigned jobs = 1;
};

bool parse_number(const std::string& cell, double& v) {
  if (cell.empty()) {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return r.ec == std::errc() && r.ptr == cell.data() + cell.size();
}

/// results.csv as {column: numpy array}: float64 where every cell is a number (an empty cell is
/// NaN), else an object array of str.
py::dict read_table(const std::string& file) {
  const batch::ResultsTable t = batch::read_results(file);
  py::dict out;
  const auto rows = static_cast<py::ssize_t>(t.rows.size());
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    py::array_t<double> numbers(rows);
    bool numeric = true;
    for (py::ssize_t r = 0; r < rows && numeric; ++r)
      numeric = parse_number(t.rows[static_cast<std::size_t>(r)][c], numbers.mutable_at(r));
    if (numeric) {
      out[py::str(t.header[c])] = numbers;
      continue;
    }
    py::list cells;
    for (const auto& row : t.rows) cells.append(row[c]);
    out[py::str(t.header[c])] =
        py::module_::import("numpy").attr("array")(cells, py::arg("dtype") = "object");
  }
  return out;
}

/// `shard`: None (from SLURM_ARRAY_TASK_ID/_COUNT in a Slurm job array, else 1/1, as the CLI),
/// "K/N", or (K, N).
std::pair<int, int> shard_of(const py::object& shard) {
  if (shard.is_none()) return batch::parse_shard("");
  if (py::isinstance<py::str>(shard)) return batch::parse_shard(shard.cast<std::string>());
  const auto kn = shard.cast<std::pair<int, int>>();
  return batch::parse_shard(std::to_string(kn.first) + "/" + std::to_string(kn.second));
}

std::shared_ptr<SweepResult> sweep(const py::object& spec_arg, const py::object& out,
                                   std::optional<unsigned> jobs, const py::object& shard,
                                   std::optional<std::vector<std::string>> ids, const std::string& traces,
                                   bool allow_large) {
  batch::SweepSpec spec = py::isinstance<py::dict>(spec_arg)
                              ? batch::parse_sweep_spec(to_document(spec_arg, "<dict>"), "<dict>",
                                                        std::filesystem::current_path())
                              : batch::load_sweep_spec(std::filesystem::path(fspath(spec_arg)));
  if (const std::string refused = io::check_sweep(batch::count_runs(spec), 0, 0, {}, allow_large);
      !refused.empty()) {
    throw io::InputError(spec.file, "", "refused: " + refused);
  }
  batch::SweepOptions o;
  o.out_dir = fspath(out);
  o.jobs = jobs && *jobs ? *jobs : batch::default_jobs();
  std::tie(o.shard_k, o.shard_n) = shard_of(shard);
  if (ids) o.only_ids = std::move(*ids);
  const auto mode = value_named(batch::kTraceModeNames, traces);
  if (!mode) throw io::InputError("", "traces", "expected none, all or failed, got '" + traces + "'");
  o.traces = *mode;
  const batch::Expansion e = batch::expand(spec);
  if (const std::string refused = batch::check_sweep_limits(
          batch::select_runs(e, o.shard_k, o.shard_n, o.only_ids), o.traces, o.jobs, allow_large);
      !refused.empty()) {
    throw io::InputError(spec.file, "", "refused: " + refused);
  }
  auto result = std::make_shared<SweepResult>();
  result->name = spec.name;
  result->jobs = o.jobs;
  // Ctrl-C stops the sweep after the runs in flight (resumable, as the CLI's on SIGINT).
  result->report = interruptible([&](const std::atomic<bool>* stop) {
    batch::SweepOptions with_stop = o;
    with_stop.interrupt = stop;
    return batch::run_sweep(spec, e, with_stop);
  });
  result->results_file = result->report.results_file.string();
  if (result->report.torn_line_dropped) {
    warn(result->results_file + ": a torn last line was dropped (its run was re-run)");
  }
  return result;
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<SweepResult, std::shared_ptr<SweepResult>>(m, "SweepResult",
                                                        "What `hexmpc sweep` did, and its results.csv")
      .def_readonly("name", &SweepResult::name)
      .def_readonly("results_file", &SweepResult::results_file, "DIR/results.csv")
      .def_readonly("jobs", &SweepResult::jobs)
      .def_property_readonly(
          "total", [](const SweepResult& r) { return r.report.total; }, "Runs in the sweep")
      .def_property_readonly(
          "selected", [](const SweepResult& r) { return r.report.selected; }, "Runs in this shard (and ids)")
      .def_property_readonly(
          "skipped", [](const SweepResult& r) { return r.report.skipped; },
          "Already in results.csv (resumed)")
      .def_property_readonly(
          "ran", [](const SweepResult& r) { return r.report.ran; }, "Runs run by this call")
      .def_property_readonly(
          "failed", [](const SweepResult& r) { return r.report.failed; },
          "Of those: not completed or recovered")
      .def_property_readonly(
          "errors", [](const SweepResult& r) { return r.report.errors; }, "Of those: the run threw")
      .def_property_readonly("wall_s", [](const SweepResult& r) { return r.report.wall_s; })
      .def_property_readonly(
          "table", [](const SweepResult& r) { return read_table(r.results_file); },
          "results.csv (every row, also those of earlier calls) as {column: numpy array}: float64 "
          "where every cell is a number, else str objects")
      .def(
          "frame",
          [](const SweepResult& r) {
            return py::module_::import("pandas").attr("DataFrame")(read_table(r.results_file));
          },
          "results.csv as a pandas DataFrame (needs pandas)")
      .def("__repr__", [](const SweepResult& r) {
        return "<hexmpc.SweepResult " + r.name + ": ran " + std::to_string(r.report.ran) + ", skipped " +
               std::to_string(r.report.skipped) + ", failed " + std::to_string(r.report.failed) + ">";
      });

  m.def("sweep", &sweep, py::arg("spec"), py::arg("out"), py::arg("jobs") = py::none(),
        py::arg("shard") = py::none(), py::arg("ids") = py::none(), py::arg("traces") = "none",
        py::arg("allow_large") = false,
        R"(Runs a sweep as `hexmpc sweep SPEC --out OUT` does (resumable: runs already in OUT/results.csv
are skipped) and returns a SweepResult; its .table (or .frame() with pandas) is results.csv.

spec: a sweep file or a dict of the same schema (docs/sweeps.md). jobs: runs in parallel (None or 0,
the default: the hardware threads). shard: "K/N" or (K, N) runs every N-th run from the K-th (default:
the Slurm job array's task, else all). ids: only these run ids.
traces: "none", "all" or "failed" (OUT/runs/<id>/). Raises InputError or OutputError; a run that
fails is a row with its status, not an exception. The GIL is released while the runs fly.)");
}

}  // namespace hexmpc::python
