#pragma once

// Loading a world from a file of either kind the tools accept: warmstart.world/1 JSON or a
// Gazebo / SDFormat world.

#include <string>
#include <vector>

#include "worlds/sdf_import.h"
#include "worlds/world.h"

namespace warmstart::worlds {

// True for the files ImportSdfWorld reads: names ending in ".world" or ".sdf" (any case).
bool IsSdfWorldFile(const std::string& path);

// The world in `path`: an SDFormat file (IsSdfWorldFile) is imported with ImportSdfWorld and
// `options`, and its warnings are appended to `warnings` when that is not null; any other file is
// read as warmstart.world/1 JSON (LoadWorld; `options` unused), with a warning for each mesh that
// is not closed. Errors are InputErrors naming the file.
World LoadWorldFile(const std::string& path, const SdfImportOptions& options = {},
                    std::vector<std::string>* warnings = nullptr);

}  // namespace warmstart::worlds
