#pragma once
// What the binding's files share: the exception types, the scenario argument (a path or a dict),
// and numpy views of C++ buffers.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <pybind11_json/pybind11_json.hpp>
#include <string>
#include <vector>

#include "io/scenario.hpp"
#include "sim/failure_detector.hpp"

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

/// A dict (or list, number ...) as a JSON document; what JSON cannot hold (a numpy integer, a set,
/// bytes) raises InputError naming `file`.
nlohmann::json to_document(const py::handle& object, const std::string& file);
/// A scenario argument: a path (str or os.PathLike) or a dict with the files' schema (named
/// "<dict>" in messages; its relative paths resolve against the working directory). `set`: None,
/// one "/pointer=VALUE" string as for --set, a list of them, or a dict {"/pointer": value} (values
/// as JSON, so NaN stays NaN). Throws io::InputError, raised as hexmpc.InputError.
io::Scenario load_scenario(const py::object& scenario, const py::object& set);
/// warnings.warn(message) (UserWarning), as the CLI prints "warning: ..." on stderr.
void warn(const std::string& message);

/// A path argument (str or os.PathLike) as a filesystem path.
std::string fspath(const py::object& path);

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
    result.wait();  // what f threw after the interrupt is dropped: the KeyboardInterrupt is the news
    throw py::error_already_set();
  }
  return result.get();  // rethrows what f threw
}

void bind_run(py::module_& m);         // run, validate, equilibrium (run.cpp)
void bind_sweep(py::module_& m);       // sweep (sweep.cpp)
void bind_controller(py::module_& m);  // Controller, Plant (controller.cpp)
void bind_detector(py::module_& m);    // Detector (detector.cpp)
/// An isolation as a dict, the summary's detection/isolations entry (detector.cpp).
py::dict isolation_dict(const sim::Isolation& iso);

}  // namespace hexmpc::python
