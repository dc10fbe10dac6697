// The entry point of libwarmstart_learning_torch.so (learning/torch_library.h).
#include "learning/torch_library.h"

namespace {

warmstart::Initializer* MakeNeuralInitializer(const warmstart::NeuralConfig& config) {
  return new warmstart::NeuralInitializer(config);
}

}  // namespace

extern "C" const warmstart::learning::TorchLibrary* warmstart_torch_library() {
  static const warmstart::learning::TorchLibrary library = {&MakeNeuralInitializer,
                                                            &warmstart::learning::Train};
  return &library;
}
