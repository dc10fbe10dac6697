#pragma once

// The network's code that needs libtorch (learning/model.cc, trainer.cc, neural_initializer.cc)
// is the shared library libwarmstart_learning_torch.so. The CLI does not link it: it opens it
// on first use (a `neural` initializer made, `train` run), so that every other command starts
// without loading libtorch (about 0.5 s a process). Tests and benchmarks link it directly.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learning/dataset.h"
#include "learning/neural_initializer.h"
#include "learning/trainer.h"

namespace warmstart::learning {

// What the library offers, as plain function pointers (warmstart_torch_library() fills them).
struct TorchLibrary {
  Initializer* (*make_neural_initializer)(const NeuralConfig& config);  // caller owns; throws
  TrainResult (*train)(const std::vector<DatasetSample>& samples, const DatasetMeta& meta,
                       const TrainConfig& config, const std::string& out_path,
                       const std::function<void(const EpochStats&)>& progress,
                       const std::vector<DatasetSample>* validation);
  // NeoModel::Load(ResolveModelPath(model_path)): its libtorch forward (RawOutputs, the reference the Eigen fast
  // path is built from) and its Predict (the fast path for small_resnet), for one sample's inputs.
  void (*neo_outputs)(const std::string& model_path, const DatasetSample& sample,
                      std::vector<float>* raw_outputs, std::vector<InitialGuess>* predictions);
};

// Opens the library once per process, from the first of: $WARMSTART_TORCH_LIBRARY, ../lib
// beside the running executable (an installed warmstart), the build tree it was built in.
// Throws InputError naming the paths it tried and the loader's message.
const TorchLibrary& LoadTorchLibrary();

}  // namespace warmstart::learning

// The entry point the library defines.
extern "C" const warmstart::learning::TorchLibrary* warmstart_torch_library();
