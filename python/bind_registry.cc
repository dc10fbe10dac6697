// The package's registry (python/bindings.h): initializers(), register_initializer (what the
// @warmstart.initializer decorator calls) and load_plugin.
#include <chrono>

#include <pybind11/stl.h>

#include "apps/builtin_initializers.h"
#include "python/bindings.h"
#include "python/observation.h"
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

// Wall microseconds of each of `repetitions` Initialize calls of a fresh `name` on `observation`,
// timed in C++ with the GIL released around the loop, as a flight's replans call it.
std::vector<double> TimeInitializer(const std::string& name, const ObservationHandle& observation,
                                    int repetitions, const py::object& params) {
  const std::unique_ptr<Initializer> initializer = PackageRegistry().Make(
      name, params.is_none() ? nlohmann::json::object() : PythonToJson(params, "params"), "params");
  const Observation& obs = observation.get();
  std::vector<double> us(static_cast<size_t>(std::max(repetitions, 0)));
  py::gil_scoped_release release;
  for (double& call_us : us) {
    const auto t0 = std::chrono::steady_clock::now();
    const InitResult result = initializer->Initialize(obs, Deadline::Never());
    call_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (result.status != InitStatus::kOk) throw std::runtime_error(name + ": " + result.message);
  }
  return us;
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
  m.def("time_initializer", &TimeInitializer, py::arg("name"), py::arg("observation"),
        py::arg("repetitions") = 1000, py::arg("params") = py::none(),
        "wall microseconds of each Initialize call of `name` on `observation` (a benchmark "
        "hook: benchmarks/python/initializer_overhead.py)");
  // For libwarmstart_python_plugin.so (python/python_plugin.cc), which copies the Python
  // initializers into a C++ program's registry.
  m.def("_registry_capsule", [] { return py::capsule(&PackageRegistry(), "warmstart.registry"); });
  m.def(
      "load_plugin",
      [](const std::string& path) { LoadInitializerPlugin(path, &PackageRegistry()); },
      py::arg("path"), "loads a C++ plugin library's initializers (as the CLI's --plugin)");
}

}  // namespace warmstart::python
