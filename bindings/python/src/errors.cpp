// The exception types of hexmpc, one per exit code of the CLI (app/exit_codes.hpp), and the
// translation of the core's C++ exceptions into them.
#include "io/errors.hpp"

#include "common.hpp"

namespace hexmpc::python {

namespace {

ErrorTypes& types() {
  static ErrorTypes* t = new ErrorTypes;  // never released: see ErrorTypes
  return *t;
}

PyObject* new_type(py::module_& m, const char* name, PyObject* base, int exit_code, const char* doc) {
  const std::string qualified = std::string("hexmpc.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  py::handle(type).attr("exit_code") = exit_code;
  m.attr(name) = py::handle(type);
  return type;
}

}  // namespace

const ErrorTypes& errors() { return types(); }

void raise_with_result(PyObject* type, const std::string& message, const py::object& result) {
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  e.attr("result") = result;
  PyErr_SetObject(type, e.ptr());
  throw py::error_already_set();
}

void bind_errors(py::module_& m) {
  ErrorTypes& t = types();
  t.base = new_type(m, "Error", PyExc_RuntimeError, 1,
                    "Base of hexmpc's errors (exit code 1: an internal error).");
  t.input =
      new_type(m, "InputError", t.base, 2,
               "Bad input (exit code 2): .file, .path (a JSON pointer or an option) and .message, as the CLI "
               "prints them. Nothing was written.");
  t.numerical =
      new_type(m, "NumericalError", t.base, 3,
               "The controller diverged or the model turned singular (exit code 3); .result holds the run "
               "(hexmpc.run(check=True)) or is None (Controller.update).");
  t.integrator =
      new_type(m, "IntegratorError", t.base, 4,
               "The plant integrator (CVODE) failed (exit code 4); .result as for NumericalError.");
  t.output = new_type(m, "OutputError", t.base, 5, "An output file could not be written (exit code 5).");
  t.no_solution =
      new_type(m, "NoSolutionError", t.base, 6,
               "No solution exists (exit code 6), e.g. no dynamic equilibrium within the thrust bounds; "
               ".result holds the report.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(types().input)(e.what());
      error.attr("file") = e.file();
      error.attr("path") = e.path();
      error.attr("message") = e.message();
      PyErr_SetObject(types().input, error.ptr());
    } catch (const io::OutputError& e) {
      PyErr_SetString(types().output, e.what());
    } catch (const py::error_already_set&) {
      throw;  // a Python error already: pybind11 restores it
    } catch (const py::builtin_exception&) {
      throw;  // ValueError, TypeError ... as pybind11 raises them
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const std::exception& e) {
      // Anything else the core throws is a bug (the CLI's exit code 1: an internal error).
      PyErr_SetString(types().base, e.what());
    }
  });
}

}  // namespace hexmpc::python
