#include "worlds/world_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "worlds/triangle_mesh.h"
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
  if (!IsSdfWorldFile(path)) {
    World world = LoadWorld(path);
    for (size_t i = 0; i < world.obstacles.size() && warnings; ++i) {
      const auto* mesh = std::get_if<MeshObstacle>(&world.obstacles[i]);
      const std::string warning = mesh ? MeshTopologyWarning(*mesh) : "";
      if (!warning.empty()) warnings->push_back("obstacles[" + std::to_string(i) + "]: " + warning);
    }
    return world;
  }
  SdfImportResult result = ImportSdfWorld(path, options);
  if (warnings) warnings->insert(warnings->end(), result.warnings.begin(), result.warnings.end());
  return std::move(result.world);
}

}  // namespace warmstart::worlds
