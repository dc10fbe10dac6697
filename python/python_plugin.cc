// libwarmstart_python_plugin.so: how a C++ program (the CLI's `--plugin FILE.py`, the contract
// suite) gets initializers written in Python. It starts an interpreter in the process (once),
// imports the package, runs the file (whose @warmstart.initializer classes register themselves
// in the package's registry) and adds those entries to the program's registry. The interpreter's
// GIL is released afterwards: each Python initializer takes it for its calls only.
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include <pybind11/embed.h>

#include "common/error.h"
#include "planning/registry.h"

namespace py = pybind11;

namespace {

// The directory holding the `warmstart` package this library was installed or built into.
std::string PackageParentDirectory() {
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&PackageParentDirectory), &self) == 0 ||
      self.dli_fname == nullptr) {
    return "";
  }
  return std::filesystem::path(self.dli_fname).parent_path().parent_path().string();
}

void StartInterpreterOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized()) return;  // a Python process: its interpreter is already there
    // Extension modules (numpy, the package's _core) find the interpreter's symbols only in
    // the global namespace, and this library was opened RTLD_LOCAL.
    if (dlopen(WARMSTART_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      throw warmstart::InputError(std::string("cannot load ") + WARMSTART_LIBPYTHON + ": " +
                                  dlerror());
    }
    py::initialize_interpreter(/*init_signal_handlers=*/false);
    PyEval_SaveThread();  // the GIL is taken by each call into Python from now on
  });
}

}  // namespace

extern "C" void warmstart_register_python_initializers(warmstart::InitializerRegistry* registry,
                                                       const char* script_path) {
  StartInterpreterOnce();
  py::gil_scoped_acquire gil;
  try {
    py::module_ sys = py::module_::import("sys");
    sys.attr("path").attr("insert")(0, PackageParentDirectory());
    py::module_ core = py::module_::import("warmstart._core");
    // Each file runs once per process (its classes would register twice); a program that
    // builds several registries gets the same entries in each.
    static std::set<std::string> files_run;  // guarded by the GIL
    const std::string file = std::filesystem::canonical(script_path).string();
    if (files_run.insert(file).second) {
      const std::string stem = std::filesystem::path(file).stem().string();
      py::module_::import("runpy").attr("run_path")(file,
                                                    py::arg("run_name") = "warmstart_plugin_" + stem);
    }
    auto* package_registry = static_cast<warmstart::InitializerRegistry*>(
        py::capsule(core.attr("_registry_capsule")()).get_pointer());
    for (const std::string& name : package_registry->Names()) {
      if (!registry->Contains(name)) registry->Add(package_registry->Info(name));
    }
  } catch (const py::error_already_set& e) {
    throw warmstart::InputError(std::string(script_path) + ": " + e.what());
  }
}
