#pragma once

// The Python package's C++ module `warmstart._core`: the function by which each part adds its
// classes and functions to the module, and what they share (the package's registry, the
// conversions between JSON and Python objects).

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "mapping/esdf.h"
#include "planning/registry.h"
#include "worlds/world.h"

namespace warmstart::python {

namespace py = pybind11;

// Worlds (World), depth images (render_depth) and maps (Map).
void BindWorlds(py::module_& m);
// Observation: what an initializer sees, owned (python/observation.h).
void BindObservation(py::module_& m);
// Problems (Problem) and solves (solve).
void BindSolve(py::module_& m);
// Flights (fly).
void BindFly(py::module_& m);
// The registry (initializers, register_initializer, load_plugin).
void BindRegistry(py::module_& m);
// The command line's sweep and report (run_cli).
void BindCli(py::module_& m);
// The network's input encoding, datasets and models (submodule `learning`).
void BindLearning(py::module_& m);

// warmstart.World: a world, where it came from and the warnings of its import (SDFormat).
struct PyWorld {
  worlds::World world;
  std::string source;
  std::vector<std::string> warnings;
};

// warmstart.Map: a map from depth frames or from the world, and its unknown-cell policy.
struct PyMap {
  std::shared_ptr<const mapping::EsdfMap> map;
  std::string unknown_policy = "occupied";
};

// The package's one registry: the built-in initializers, then the plugins and Python
// initializers registered in this process. Touch only with the GIL held.
InitializerRegistry& PackageRegistry();

// JSON <-> Python (dict, list, str, float, int, bool, None).
py::object JsonToPython(const nlohmann::json& json);
// `source` names the argument in the error for a value JSON cannot hold.
nlohmann::json PythonToJson(const py::handle& object, const std::string& source);

}  // namespace warmstart::python
