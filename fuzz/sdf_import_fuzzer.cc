// libFuzzer target: SDFormat world import (worlds::ImportSdfWorld), as `warmstart world
// import-sdf FILE` runs it. The input is written to a file in a per-process scratch directory
// (relative mesh URIs resolve there and fail to load); no model path is searched.

#include <cstdlib>

#include "fuzz/fuzz_support.h"
#include "worlds/sdf_import.h"
#include "worlds/world_json.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  warmstart::fuzz::ScratchDir();
  unsetenv("GAZEBO_MODEL_PATH");
  unsetenv("SDF_PATH");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = warmstart::fuzz::ScratchDir() + "/input.world";
  warmstart::fuzz::WriteFile(path, data, size);
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const warmstart::worlds::SdfImportResult result = warmstart::worlds::ImportSdfWorld(path);
    (void)warmstart::worlds::WorldToJson(result.world).dump();
  });
  return 0;
}
