// libFuzzer target: warmstart.world/1 JSON (worlds::WorldFromJson), as `warmstart world show`
// reads a world file. Mesh paths resolve against a scratch directory that holds one valid mesh
// (cube.obj); any other mesh file fails to load (an InputError).

#include <fstream>

#include "fuzz/fuzz_support.h"
#include "worlds/world_json.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string& dir = warmstart::fuzz::ScratchDir();
  std::ofstream cube(dir + "/cube.obj");
  for (int k = 0; k < 8; ++k) {
    cube << "v " << ((k & 1) ? 0.5 : -0.5) << " " << ((k & 2) ? 0.5 : -0.5) << " "
         << ((k & 4) ? 0.5 : -0.5) << "\n";
  }
  cube << "f 1 3 4\nf 1 4 2\nf 1 2 6\nf 1 6 5\nf 1 5 7\nf 1 7 3\n"
       << "f 2 4 8\nf 2 8 6\nf 3 7 8\nf 3 8 4\nf 5 6 8\nf 5 8 7\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string source = warmstart::fuzz::ScratchDir() + "/world.json";
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = nlohmann::json::parse(data, data + size);
    const warmstart::worlds::World world = warmstart::worlds::WorldFromJson(json, source);
    (void)warmstart::worlds::WorldToJson(world).dump();
  });
  return 0;
}
