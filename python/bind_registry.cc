// The package's registry (python/bindings.h): initializers(), register_initializer (what the
// @warmstart.initializer decorator calls) and load_plugin.
#include <pybind11/stl.h>

#include "apps/builtin_initializers.h"
#include "python/bindings.h"
#include "python/python_initializer.h"

namespace warmstart::python {

InitializerRegistry& PackageRegistry() {
  // Never destroyed: the Python initializers in it may outlive the interpreter's finalisation.
  static InitializerRegistry* registry = [] {
    auto* r = new InitializerRegistry;
    RegisterBuiltinInitializers(r);
    return r;
  }();
  return *registry;
}

namespace {

py::dict InfoToDict(const InitializerInfo& info) {
  py::dict out;
  out["name"] = info.name;
  out["summary"] = info.summary;
  out["defaults"] = JsonToPython(info.default_config);
  out["available"] = info.available;
  out["unavailable_reason"] = info.unavailable_reason;
  out["optimize_candidates"] = info.optimize_candidates;
  return out;
}

}  // namespace

void BindRegistry(py::module_& m) {
  m.def(
      "initializers",
      [] {
        py::list out;
        for (const auto& name : PackageRegistry().Names()) {
          out.append(InfoToDict(PackageRegistry().Info(name)));
        }
        return out;
      },
      "every registered initializer (built-in, plugin, Python), sorted by name, with its "
      "summary and config defaults");
  m.def(
      "register_initializer",
      [](const std::string& name, py::object cls, bool reads_depth, const std::string& summary,
         py::dict defaults) {
        PackageRegistry().Add(PythonInitializerInfo(name, std::move(cls), reads_depth, summary,
                                                    std::move(defaults)));
      },
      py::arg("name"), py::arg("cls"), py::arg("reads_depth") = true, py::arg("summary") = "",
      py::arg("defaults") = py::dict(),
      "adds a Python initializer class to the registry (use the @warmstart.initializer "
      "decorator)");
  m.def(
      "load_plugin",
      [](const std::string& path) { LoadInitializerPlugin(path, &PackageRegistry()); },
      py::arg("path"), "loads a C++ plugin library's initializers (as the CLI's --plugin)");
}

}  // namespace warmstart::python
