#pragma once

// Initializers written in Python (`@warmstart.initializer`): the registry entry whose factory
// makes an instance of the Python class, and the Initializer that calls its
// initialize(observation) under the GIL and checks what it returns.

#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "planning/registry.h"

namespace warmstart::python {

namespace py = pybind11;

// A Python object that C++ may copy and destroy without the GIL: the last owner takes the GIL
// to drop the reference.
using SharedPyObject = std::shared_ptr<py::object>;
SharedPyObject ShareWithoutGil(py::object object);

// The registry entry of the Python class `cls`: `defaults` (a dict) are its params, each
// overridable by the caller's params (unknown keys are errors naming their source); the factory
// calls cls(**params). What the time of its replans includes is said in its summary and in
// InitResult::metrics ("python_call_ms").
InitializerInfo PythonInitializerInfo(const std::string& name, py::object cls, bool reads_depth,
                                      const std::string& summary, py::dict defaults);

}  // namespace warmstart::python
