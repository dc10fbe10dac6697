// The entry point of libwarmstart_learning_torch.so (learning/torch_library.h).
#include "learning/torch_library.h"

#include "learning/model.h"

namespace {

warmstart::Initializer* MakeNeuralInitializer(const warmstart::NeuralConfig& config) {
  return new warmstart::NeuralInitializer(config);
}

void NeoOutputs(const std::string& model_path, const warmstart::learning::DatasetSample& sample,
                std::vector<float>* raw_outputs,
                std::vector<warmstart::InitialGuess>* predictions) {
  using namespace warmstart::learning;
  const NeoModel model = NeoModel::Load(warmstart::ResolveModelPath(model_path));
  DatasetSample input = sample;  // targets unused, sized as the model's
  input.waypoints_body_m.assign(model.config().waypoint_values(), 0.0f);
  input.durations_s.assign(model.config().piece_count, 0.0f);
  *raw_outputs = model.RawOutputs({input});
  InertialVector24 inertial;
  for (int i = 0; i < kInertialSize; ++i) inertial(i) = sample.inertial[i];
  *predictions = model.Predict(sample.depth_m, inertial);
}

}  // namespace

extern "C" const warmstart::learning::TorchLibrary* warmstart_torch_library() {
  static const warmstart::learning::TorchLibrary library = {
      &MakeNeuralInitializer, &warmstart::learning::Train, &NeoOutputs};
  return &library;
}
