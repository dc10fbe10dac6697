// libFuzzer target: a model card (warmstart.model-card/1, models/NAME.json). warmstart has no
// reader of the whole card (scripts/paper_summary.py reads it); its "model" section holds the
// architecture and normalisation JSON that the C++ readers take from a model's metadata
// (learning::NeoModel::Load) and from `warmstart train --model JSON`: ModelConfig::Read and
// InputNormalization::Read, strictly (unknown keys are errors), as those callers use them.

#include "fuzz/fuzz_support.h"
#include "learning/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = nlohmann::json::parse(data, data + size);
    warmstart::JsonObjectReader card(json, "model-card.json");
    card.ExpectSchema("warmstart.model-card/1");
    warmstart::JsonObjectReader model = card.Object("model");
    warmstart::JsonObjectReader architecture = model.Object("architecture");
    warmstart::learning::ModelConfig config;
    config.Read(&architecture);
    architecture.ExpectNoUnknownKeys();
    warmstart::JsonObjectReader normalization = model.Object("normalization");
    warmstart::learning::InputNormalization norm;
    norm.Read(&normalization);
    normalization.ExpectNoUnknownKeys();
    (void)config.ToJson().dump();
    (void)norm.ToJson().dump();
    (void)config.outputs_per_hypothesis();
  });
  return 0;
}
