// libFuzzer target: a dataset directory (learning::DatasetReader: index.json, then every
// shard's header and samples via ReadAll), as `warmstart train --data DIR` reads it.
// Input: index.json's text, a NUL byte, then the bytes of one shard file, written under the
// name of the first shard entry (when it is a plain file name) into a fresh scratch directory.
// A shard entry whose "fnv1a64" is "@" gets the hash of the written shard, so that inputs can
// reach the header checks behind the hash check.

#include <cstring>
#include <filesystem>

#include "fuzz/fuzz_support.h"
#include "learning/dataset.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = warmstart::fuzz::ScratchDir() + "/dataset";
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  std::string index_text(reinterpret_cast<const char*>(data), nul ? nul - data : size);
  const std::string shard_bytes =
      nul ? std::string(reinterpret_cast<const char*>(nul + 1), data + size - (nul + 1)) : "";

  std::error_code ignored;
  fs::remove_all(dir, ignored);
  fs::create_directories(dir);
  std::string shard_name = "shard-00000.bin";
  try {
    nlohmann::json index = nlohmann::json::parse(index_text);
    if (index.is_object() && index.contains("shards") && index["shards"].is_array()) {
      auto& shards = index["shards"];
      if (!shards.empty() && shards[0].is_object() && shards[0].contains("file") &&
          shards[0]["file"].is_string()) {
        const std::string name = shards[0]["file"];
        if (!name.empty() && name.find('/') == std::string::npos && name != "." && name != ".." &&
            name != "index.json") {
          shard_name = name;
        }
      }
      bool patched = false;
      for (auto& shard : shards) {
        if (shard.is_object() && shard.value("fnv1a64", nlohmann::json()) == "@") {
          shard["fnv1a64"] = warmstart::learning::Fnv1a64Hex(shard_bytes);
          patched = true;
        }
      }
      if (patched) index_text = index.dump();
    }
  } catch (const nlohmann::json::exception&) {
  }
  warmstart::fuzz::WriteFile(dir + "/index.json", index_text);
  if (nul) warmstart::fuzz::WriteFile(dir + "/" + shard_name, shard_bytes);

  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const warmstart::learning::DatasetReader reader(dir);
    (void)reader.ReadAll();
  });
  return 0;
}
