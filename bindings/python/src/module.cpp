// The extension module hexmpc._hexmpc; hexmpc/__init__.py re-exports it.
#include "common.hpp"

PYBIND11_MODULE(_hexmpc, m) {
  m.doc() = "hexmpc: fault-tolerant hexacopter NMPC by C/GMRES (Aoki et al., 2021), from Python";
  m.attr("__version__") = HEXMPC_VERSION;
  hexmpc::python::bind_errors(m);
  hexmpc::python::bind_run(m);
  hexmpc::python::bind_sweep(m);
  hexmpc::python::bind_controller(m);
  hexmpc::python::bind_detector(m);
}
