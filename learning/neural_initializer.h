#pragma once

// NEO: the learned initializer. A network trained on the expert (`multistart`) predicts the
// waypoints (body frame of the planning start) and durations from the depth image and the
// inertial vector; the prediction is moved to the world frame and returned as the candidate(s).
// `neural` optimizes them (NEO-Planner); `neural-raw` flies them as they are (NN-only planner).
// The network lives in learning/ (warmstart_learning_torch); no torch types here.

#include <memory>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

namespace learning {
class NeoModel;
class TorchScriptModel;
}

struct NeuralConfig {
  // The model file (NeoModel::Save, `warmstart train --out`), or a TorchScript module
  // (`torch.jit.save`) when the model card beside it (NAME.json for NAME.pt,
  // learning::ModelCardPath) has a "torchscript" section naming its input encoding and output
  // layout (learning/model_interface.h, docs/formats.md). A relative path is looked up in
  // order: the current directory, $WARMSTART_SOURCE_DIR, the source tree this binary was built
  // from. A missing or corrupt file, or a card that does not fit its module, is an InputError
  // when the initializer is made.
  std::string model_path = "models/neo-poles.pt";
  // libtorch intra-op threads for models with a pretrained encoder (the Eigen path is
  // single-threaded); process-wide, so every neural initializer of a process must agree
  // (learning::ConfigureTorchThreads). 1 for timing.
  int threads = 1;
  int max_candidates = 0;  // with k hypotheses: return at most this many (0: all k)
  // Which part of the prediction the guess takes, the rest from the uniform (Baseline) guess:
  // "both" (NEO), "waypoints" (space-only: the network's waypoints, uniform durations) or
  // "durations" (time-only: uniform waypoints, the network's durations). The ablations run the
  // same network, so their initializer time is NEO's.
  std::string use = "both";

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("model_path", &model_path);
    a->Check(!model_path.empty(), "model_path", "a file path", model_path);
    a->Visit("threads", &threads, AtLeast{1});
    a->Visit("max_candidates", &max_candidates, AtLeast{0});
    // Written only when set: configs recorded before the ablations keep their hashes.
    if (Archive::kReading || use != "both") {
      a->Visit("use", &use, OneOf{{"both", "waypoints", "durations"}});
    }
  }
};

// The path `model_path` resolves to; throws InputError naming it (and where it looked).
std::string ResolveModelPath(const std::string& model_path);

class NeuralInitializer : public Initializer {
 public:
  explicit NeuralInitializer(NeuralConfig config);  // loads the model; throws InputError
  ~NeuralInitializer() override;
  // Fails (kFailed, with a message) when the observation's M or D differ from the model's.
  // Metrics: inference_ms (network forward pass), preprocess_ms (downsampling), depth_missing.
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  // The model: exactly one of these is set.
  const learning::NeoModel* model() const { return model_.get(); }
  const learning::TorchScriptModel* torchscript_model() const { return torchscript_.get(); }

 private:
  NeuralConfig config_;
  std::shared_ptr<const learning::NeoModel> model_;
  std::shared_ptr<const learning::TorchScriptModel> torchscript_;
};

InitializerInfo NeuralInitializerInfo();
InitializerInfo NeuralRawInitializerInfo();  // optimize_candidates = false

}  // namespace warmstart
