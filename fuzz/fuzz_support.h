#pragma once

// Shared helpers of the libFuzzer targets (docs/reliability.md). Each target feeds its input to
// one parser the way the CLI does; warmstart::InputError and nlohmann::json::exception are the
// documented outcomes of bad input and are swallowed here. Anything else (another exception, a
// crash, a sanitizer report, a hang) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.h"

namespace warmstart::fuzz {

// A scratch directory unique to this process (mkdtemp), removed at exit. Inputs are read as if
// they were files in it, so relative paths in them (meshes, world files) resolve into it; the
// working directory is left alone (libFuzzer writes the corpus relative to it; scripts/fuzz.sh
// runs each target from a scratch directory too).
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "warmstart-fuzz-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) std::abort();
    static const std::string removed_at_exit = tmpl;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(removed_at_exit, ignored);
    });
    return tmpl;
  }();
  return dir;
}

// Writes bytes to `path` (truncating) and returns `path`.
inline std::string WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the scratch directory must be writable
  return path;
}

inline std::string WriteFile(const std::string& path, const std::string& bytes) {
  return WriteFile(path, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

// The input split at NUL bytes (empty parts kept).
inline std::vector<std::string> SplitAtNul(const uint8_t* data, size_t size) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back().push_back(static_cast<char>(data[i]));
    }
  }
  return parts;
}

// Runs `body`, treating the documented error types as expected outcomes. With
// WARMSTART_FUZZ_VERBOSE=1 in the environment, prints them (to check what seeds reach).
template <typename Body>
void ExpectOnlyInputErrors(Body&& body) {
  static const bool verbose = std::getenv("WARMSTART_FUZZ_VERBOSE") != nullptr;
  try {
    body();
    if (verbose) std::fprintf(stderr, "accepted\n");
  } catch (const InputError& e) {
    if (verbose) std::fprintf(stderr, "InputError: %s\n", e.what());
  } catch (const nlohmann::json::exception& e) {
    if (verbose) std::fprintf(stderr, "json exception: %s\n", e.what());
  }
}

}  // namespace warmstart::fuzz
