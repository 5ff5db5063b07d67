// hexmpc.run, hexmpc.validate and hexmpc.equilibrium: the CLI's run, validate and equilibrium
// through the same functions of io/ (run_scenario, load_scenario, solve_equilibrium).
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "common.hpp"
#include "io/equilibrium_request.hpp"
#include "io/errors.hpp"
#include "io/resource_limits.hpp"
#include "io/run_scenario.hpp"

namespace hexmpc::python {

namespace {

/// One finished run: what `hexmpc run` writes, in memory.
struct RunResult {
  std::string name;
  std::string status;  // the summary's "status"
  std::string message;
  py::object summary;  // dict
  std::vector<std::string> warnings;
  std::shared_ptr<io::TraceBuffer> trace;  // null: run with trace=False
  std::optional<std::string> out_dir;
};

py::list column_names(const RunResult& r) {
  py::list names;
  if (r.trace) {
    for (const auto& c : r.trace->columns()) names.append(c);
  }
  return names;
}

/// {column: unit} and {column: source} of the trace schema (sim/trace_schema.hpp).
py::dict column_table(const RunResult& r, std::string sim::TraceColumn::*field) {
  py::dict out;
  if (r.trace) {
    for (const auto& c : r.trace->schema()) out[py::str(c.name)] = c.*field;
  }
  return out;
}

void require_trace(const RunResult& r) {
  if (!r.trace)
    throw py::value_error("this run kept no trace (hexmpc.run(..., trace=False), or /output/trace is false)");
}

/// The rows x columns trace, a read-only view of the run's own buffer (no copy).
py::array trace_array(const py::object& self) {
  const RunResult& r = self.cast<const RunResult&>();
  require_trace(r);
  const auto rows = static_cast<py::ssize_t>(r.trace->rows()),
             cols = static_cast<py::ssize_t>(r.trace->columns().size());
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  py::array a(py::dtype::of<double>(), {rows, cols}, {cols * d, d}, r.trace->values().data(), self);
  a.attr("flags").attr("writeable") = false;
  return a;
}

py::dict trace_columns(const py::object& self) {
  const RunResult& r = self.cast<const RunResult&>();
  require_trace(r);
  py::dict out;
  const auto& names = r.trace->columns();
  const auto rows = static_cast<py::ssize_t>(r.trace->rows()), cols = static_cast<py::ssize_t>(names.size());
  const py::array whole = trace_array(self);
  for (py::ssize_t c = 0; c < cols; ++c) {  // numpy's own column views of the one buffer
    out[py::str(names[static_cast<std::size_t>(c)])] = whole[py::make_tuple(py::slice(0, rows, 1), c)];
  }
  return out;
}

std::shared_ptr<RunResult> run(const py::object& scenario, const py::object& set, bool trace,
                               const py::object& out, bool check, bool allow_large) {
  const io::Scenario s = load_scenario(scenario, set);
  io::require_within_limits(s, trace, allow_large);
  io::RunOptions opt;
  auto result = std::make_shared<RunResult>();
  result->name = s.name;
  if (!out.is_none()) {
    opt.out_dir = std::filesystem::path(fspath(out));
    result->out_dir = opt.out_dir->string();
  }
  opt.write_trace = trace;
  if (trace && s.output.trace) {
    const long rows = sim::sample_count(s.simulation) + 1;
    result->trace = std::make_shared<io::TraceBuffer>(
        s.output.trace_every, static_cast<std::size_t>(rows / s.output.trace_every + 2));
    opt.memory_trace = result->trace.get();
  }
  // The run touches no Python object; Ctrl-C stops it after the sample in flight.
  const io::RunReport rep = interruptible([&](const std::atomic<bool>* stop) {
    io::RunOptions o = opt;
    o.interrupt = stop;
    return io::run_scenario(s, o);
  });
  result->status = io::to_string(rep.status);
  result->message = rep.record.outcome.message;
  result->summary = pyjson::from_json(rep.summary);
  result->warnings = rep.warnings;
  for (const auto& w : rep.warnings) warn(s.source + ": " + w);
  if (check) {
    std::ostringstream what;  // as the CLI's line
    what << s.name << ": " << result->status << " at t = " << rep.record.outcome.t << " s";
    if (!result->message.empty()) what << " (" << result->message << ")";
    if (rep.status == io::RunVerdict::diverged || rep.status == io::RunVerdict::singular) {
      raise_with_result(errors().numerical, what.str(), py::cast(result));
    }
    if (rep.status == io::RunVerdict::integrator_failed)
      raise_with_result(errors().integrator, what.str(), py::cast(result));
  }
  return result;
}

py::object validate(const py::object& scenario, const py::object& set, bool trace, bool allow_large) {
  const io::Scenario s = load_scenario(scenario, set);
  io::require_within_limits(s, trace, allow_large);
  for (const auto& w : io::feasibility_warnings(s)) warn(s.source + ": " + w);
  return pyjson::from_json(s.resolved);
}

py::object equilibrium(std::optional<int> failure_case, std::optional<std::vector<int>> stopped,
                       const py::object& airframe, std::optional<double> u_max, const std::string& drag,
                       int starts) {
  io::EquilibriumRequest q;
  q.failure_case = failure_case;
  q.stopped = std::move(stopped);
  if (py::isinstance<py::dict>(airframe))
    q.airframe = to_document(airframe, "<airframe>");
  else if (!airframe.is_none())
    q.airframe_file = fspath(airframe);
  q.u_max = u_max;
  q.drag = drag;
  q.starts = starts;
  q.names = {"case", "stopped", "u_max", "drag", "starts", "case= or stopped="};
  io::EquilibriumReport rep;
  {
    py::gil_scoped_release release;
    rep = io::solve_equilibrium(q);
  }
  py::object report = pyjson::from_json(io::to_json(rep));
  if (rep.result.status == equilibrium::Status::no_equilibrium_within_bounds) {
    raise_with_result(errors().no_solution, rep.result.message, report);
  }
  return report;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<RunResult, std::shared_ptr<RunResult>>(m, "RunResult",
                                                    "One finished run: what `hexmpc run` writes, in memory.")
      .def_readonly("name", &RunResult::name, "The scenario's name")
      .def_readonly(
          "status", &RunResult::status,
          "The summary's status: recovered, not_recovered, completed, lost_control, diverged, singular, "
          "integrator_failed ...")
      .def_readonly("message", &RunResult::message, "Why the run ended early ('' when it did not)")
      .def_readonly("summary", &RunResult::summary, "summary.json as a dict")
      .def_readonly("warnings", &RunResult::warnings, "The scenario's feasibility warnings")
      .def_readonly("out_dir", &RunResult::out_dir,
                    "Where trace.csv and summary.json were written (None: nowhere)")
      .def_property_readonly("columns", &column_names,
                             "The trace's column names (summary['trace']['columns'])")
      .def_property_readonly(
          "units", [](const RunResult& r) { return column_table(r, &sim::TraceColumn::unit); },
          "Each trace column's unit, as {column: unit} ('' for a pure number; the producers' schema)")
      .def_property_readonly(
          "sources", [](const RunResult& r) { return column_table(r, &sim::TraceColumn::source); },
          "Which producer writes each trace column: clock, plant, actuators, controller, sensors, "
          "disturbances")
      .def_property_readonly(
          "trace", &trace_columns,
          "The trace as {column name: 1-D numpy array}: read-only views of one buffer, no copy")
      .def_property_readonly("trace_array", &trace_array,
                             "The trace as one read-only rows x columns numpy array (no copy)")
      .def("__repr__", [](const RunResult& r) {
        return "<hexmpc.RunResult " + r.name + ": " + r.status +
               (r.trace ? ", " + std::to_string(r.trace->rows()) + " trace rows" : "") + ">";
      });

  m.def("run", &run, py::arg("scenario"), py::arg("set") = py::none(), py::arg("trace") = true,
        py::arg("out") = py::none(), py::arg("check") = false, py::arg("allow_large") = false,
        R"(Runs one scenario, as `hexmpc run` does, and returns a RunResult.

scenario: a scenario file (str or path) or a dict with the same schema.
set: overrides as for --set: "/controller/kmax=30", a list of them, or {"/controller/kmax": 30}.
trace: keep the trace in memory (RunResult.trace); with `out`, also write trace.csv.
out: a directory to write summary.json (and trace.csv) into, as `hexmpc run --out`; None: write nothing.
check: raise NumericalError (diverged, singular) or IntegratorError when the run failed, as the CLI's
exit codes 3 and 4; the exception's .result holds the RunResult. Without it, see RunResult.status.
allow_large: as --allow-large (README: Limits).

Raises InputError for bad input (nothing written) and OutputError when `out` cannot be written.
The GIL is released during the run, so runs in threads fly in parallel.)");
  m.def("validate", &validate, py::arg("scenario"), py::arg("set") = py::none(), py::arg("trace") = true,
        py::arg("allow_large") = false,
        "Checks a scenario as `hexmpc validate` does and returns the resolved scenario (every default filled "
        "in) as a dict, as `validate --print` prints it. Raises InputError.");
  m.def(
      "equilibrium", &equilibrium, py::kw_only(), py::arg("case") = py::none(),
      py::arg("stopped") = py::none(), py::arg("airframe") = py::none(), py::arg("u_max") = py::none(),
      py::arg("drag") = "omega3", py::arg("starts") = equilibrium::Settings{}.starts,
      R"(The dynamic equilibrium of Appendix B, as `hexmpc equilibrium --json`: returns its report as a dict.

case: paper case 0..7, or stopped: the stopped rotors, e.g. [1, 6] (exactly one of the two).
airframe: an airframe file or dict (/airframe's keys); u_max: the upper thrust bound [N]
(default 6 N, 12 N for cases 4-7, or the airframe's). drag: "omega3" (Eq. 8) or "psidot" (B.16 as
printed). starts: starting points of the multi-start search.
Raises InputError, or NoSolutionError (its .result holds the report) when no equilibrium lies
within the thrust bounds.)");
}

}  // namespace hexmpc::python
