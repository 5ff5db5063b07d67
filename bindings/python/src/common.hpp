#pragma once
// What the binding's files share: the exception types, the scenario argument (a path or a dict),
// and numpy views of C++ buffers.
#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11_json/pybind11_json.hpp>

#include "io/scenario.hpp"

namespace hexmpc::python {

namespace py = pybind11;

/// The exception types, one per exit code of the CLI (errors.cpp). Their objects live as long as
/// the interpreter (they are never released: no destructor runs after Python has finalised).
struct ErrorTypes {
  PyObject* base = nullptr;         // hexmpc.Error, exit code 1
  PyObject* input = nullptr;        // InputError, 2: .file, .path, .message
  PyObject* numerical = nullptr;    // NumericalError, 3: .result
  PyObject* integrator = nullptr;   // IntegratorError, 4: .result
  PyObject* output = nullptr;       // OutputError, 5
  PyObject* no_solution = nullptr;  // NoSolutionError, 6: .result
};
const ErrorTypes& errors();
void bind_errors(py::module_& m);
/// Raises `type(message)` with `.result` set.
[[noreturn]] void raise_with_result(PyObject* type, const std::string& message, const py::object& result);

/// `set`: None, one "/pointer=VALUE" string, a list of them, or a dict {"/pointer": value}.
std::vector<std::string> overrides(const py::object& set);
/// A scenario argument: a path (str or os.PathLike) or a dict with the files' schema (named
/// "<dict>" in messages; its relative paths resolve against the working directory). Throws
/// io::InputError, raised as hexmpc.InputError.
io::Scenario load_scenario(const py::object& scenario, const py::object& set);
/// The CLI's limits on the trace and the controller's memory (README: Limits): a refused run
/// raises InputError ("refused: ...") as `hexmpc run` exits 2.
void check_limits(const io::Scenario& s, bool trace, bool allow_large);
/// warnings.warn(message) (UserWarning), as the CLI prints "warning: ..." on stderr.
void warn(const std::string& message);

/// A path argument (str or os.PathLike) as a filesystem path.
std::string fspath(const py::object& path);

/// A read-only numpy view of `count` doubles from `data`, `stride` doubles apart, alive as long as
/// `owner`.
py::array strided_view(const double* data, py::ssize_t count, py::ssize_t stride, const py::handle& owner);
/// A numpy copy of a fixed-size vector.
template <class V>
py::array_t<double> to_numpy(const V& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) a.mutable_at(i) = v[static_cast<Eigen::Index>(i)];
  return a;
}
/// A vector of `V::RowsAtCompileTime` numbers from a sequence or an array; raises ValueError naming
/// `what` when the length differs.
template <class V>
V from_numpy(const py::object& o, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1 || a.size() != V::RowsAtCompileTime) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(V::RowsAtCompileTime) + " numbers");
  }
  V v;
  for (py::ssize_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a.at(i);
  return v;
}

/// Runs f(const std::atomic<bool>* interrupt) with the GIL released, on a thread of its own, while
/// this thread checks for Python's signals every 50 ms: Ctrl-C sets the flag (the core stops after
/// the sample or run in flight, as on SIGINT in the CLI) and, once f has returned, raises
/// KeyboardInterrupt. Called with the GIL held.
template <class F>
auto interruptible(F f) {
  std::atomic<bool> interrupt{false};
  auto result = std::async(std::launch::async, [&] { return f(&interrupt); });
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupted && PyErr_CheckSignals() != 0) {  // the KeyboardInterrupt is now set
        interrupted = true;
        interrupt = true;
      }
    }
  }
  if (interrupted) {
    result.wait();
    throw py::error_already_set();
  }
  return result.get();  // rethrows what f threw
}

void bind_run(py::module_& m);         // run, validate, equilibrium (run.cpp)
void bind_sweep(py::module_& m);       // sweep (sweep.cpp)
void bind_controller(py::module_& m);  // Controller, Plant (controller.cpp)

}  // namespace hexmpc::python
