// The C++ module of the Python package: every part's bindings, the version, and the translation
// of the libraries' errors (bad input: ValueError; anything else: RuntimeError).
#include <pybind11/pybind11.h>

#include "apps/commands.h"
#include "common/error.h"
#include "python/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "warmstart's C++ core (use the `warmstart` package)";
  // `warmstart --version` prints "warmstart " and the same string.
  m.attr("__version__") = warmstart::apps::WarmstartVersion();
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const warmstart::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  warmstart::python::BindWorlds(m);
  warmstart::python::BindObservation(m);
  warmstart::python::BindSolve(m);
  warmstart::python::BindFly(m);
  warmstart::python::BindRegistry(m);
  warmstart::python::BindCli(m);
  warmstart::python::BindLearning(m);
}
