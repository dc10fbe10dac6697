#include "worlds/world_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "worlds/world_json.h"

namespace warmstart::worlds {

bool IsSdfWorldFile(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".world" || extension == ".sdf";
}

World LoadWorldFile(const std::string& path, const SdfImportOptions& options,
                    std::vector<std::string>* warnings) {
  if (!IsSdfWorldFile(path)) return LoadWorld(path);
  SdfImportResult result = ImportSdfWorld(path, options);
  if (warnings) warnings->insert(warnings->end(), result.warnings.begin(), result.warnings.end());
  return std::move(result.world);
}

}  // namespace warmstart::worlds
