#include "learning/torch_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "common/error.h"

namespace warmstart::learning {
namespace {

constexpr const char* kLibraryName = "libwarmstart_learning_torch.so";

std::vector<std::string> CandidatePaths() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("WARMSTART_TORCH_LIBRARY"); env != nullptr && *env) {
    paths.push_back(env);
  }
  // Beside the module this code is in (the Python package's _core, which installs the library
  // next to itself), then ../lib beside the running executable (an installed CLI).
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&CandidatePaths), &self) != 0 && self.dli_fname != nullptr) {
    const std::filesystem::path module(self.dli_fname);
    if (module.has_parent_path()) paths.push_back((module.parent_path() / kLibraryName).string());
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((exe.parent_path().parent_path() / "lib" / kLibraryName).string());
#ifdef WARMSTART_TORCH_LIBRARY_BUILD_PATH
  paths.push_back(WARMSTART_TORCH_LIBRARY_BUILD_PATH);
#endif
  return paths;
}

const TorchLibrary* Open() {
  std::string tried;
  for (const std::string& path : CandidatePaths()) {
    if (!std::filesystem::exists(path)) {
      tried += (tried.empty() ? "" : "; ") + path + " (absent)";
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      tried += (tried.empty() ? "" : "; ") + path + " (" + dlerror() + ")";
      continue;
    }
    using Entry = const TorchLibrary* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "warmstart_torch_library"));
    if (entry == nullptr) {
      tried += (tried.empty() ? "" : "; ") + path + " (no warmstart_torch_library)";
      dlclose(handle);
      continue;
    }
    return entry();  // the library stays loaded for the process
  }
  throw InputError(std::string("cannot load the network library ") + kLibraryName +
                   " (needed by the neural initializers and `train`): tried " + tried +
                   "; set WARMSTART_TORCH_LIBRARY to its path");
}

}  // namespace

const TorchLibrary& LoadTorchLibrary() {
  static std::once_flag once;
  static const TorchLibrary* library = nullptr;
  static std::string error;
  std::call_once(once, [] {
    try {
      library = Open();
    } catch (const InputError& e) {
      error = e.what();
    }
  });
  if (library == nullptr) throw InputError(error);
  return *library;
}

}  // namespace warmstart::learning
