#include "learning/neural_initializer.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "common/error.h"
#include "learning/network_input.h"
#include "learning/model.h"
#include "learning/model_interface.h"
#include "learning/torchscript_model.h"
#include "planning/guess_shapes.h"

namespace warmstart {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string ResolveModelPath(const std::string& model_path) {
  namespace fs = std::filesystem;
  const fs::path path(model_path);
  std::vector<fs::path> tried;
  if (path.is_absolute()) {
    tried.push_back(path);
  } else {
    tried.push_back(fs::current_path() / path);
    if (const char* env = std::getenv("WARMSTART_SOURCE_DIR"))
      tried.push_back(fs::path(env) / path);
#ifdef WARMSTART_SOURCE_DIR
    tried.push_back(fs::path(WARMSTART_SOURCE_DIR) / path);
#endif
  }
  for (const auto& p : tried) {
    if (fs::is_regular_file(p)) return p.string();
  }
  std::string where;
  for (const auto& p : tried) where += (where.empty() ? "" : ", ") + p.string();
  throw InputError(model_path + ": model file not found (looked at " + where +
                   "); train one with `warmstart train --data DIR --out " + model_path + "`");
}

NeuralInitializer::NeuralInitializer(NeuralConfig config) : config_(std::move(config)) {
  learning::ConfigureTorchThreads(config_.threads);
  const std::string path = ResolveModelPath(config_.model_path);
  const std::string card_path = learning::ModelCardPath(path);
  if (const auto interface = learning::ReadTorchScriptCard(card_path)) {
    torchscript_ = std::make_shared<const learning::TorchScriptModel>(
        learning::TorchScriptModel::Load(path, card_path, *interface));
    return;
  }
  try {
    model_ = std::make_shared<const learning::NeoModel>(learning::NeoModel::Load(path));
  } catch (const InputError& e) {
    if (std::string(e.what()).find("not a warmstart NEO model") == std::string::npos) throw;
    throw InputError(std::string(e.what()) + " (a TorchScript module needs its model card " +
                     card_path + " with a \"torchscript\" section beside it, docs/formats.md)");
  }
}

NeuralInitializer::~NeuralInitializer() = default;

InitResult NeuralInitializer::Initialize(const Observation& obs, const Deadline&) const {
  // Constant time (well under a millisecond): the deadline cannot expire inside; always answer.
  InitResult result;
  const int model_pieces =
      torchscript_ ? torchscript_->interface().piece_count : model_->config().piece_count;
  const int model_dimension =
      torchscript_ ? torchscript_->interface().dimension : model_->config().dimension;
  if (obs.piece_count != model_pieces || obs.dimension != model_dimension) {
    result.status = InitStatus::kFailed;
    result.message = "the model predicts M=" + std::to_string(model_pieces) +
                     " D=" + std::to_string(model_dimension) +
                     ", the problem has M=" + std::to_string(obs.piece_count) +
                     " D=" + std::to_string(obs.dimension);
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<learning::BodyPrediction> predictions;
  std::chrono::steady_clock::time_point t1;
  if (torchscript_) {
    const learning::TorchScriptInterface& interface = torchscript_->interface();
    const learning::NetworkInputs inputs =
        learning::EncodeNetworkInputs(obs, interface.depth_input, interface.normalization);
    t1 = std::chrono::steady_clock::now();
    predictions = torchscript_->Predict(inputs);
  } else {
    const std::vector<float> depth =
        learning::DownsampleDepth(obs.depth, model_->config().depth_input);
    const learning::InertialVector24 inertial = learning::InertialVector(obs);
    t1 = std::chrono::steady_clock::now();
    predictions = model_->Predict(depth, inertial);
  }
  result.metrics["inference_ms"] = MsSince(t1);
  result.metrics["preprocess_ms"] = std::chrono::duration<double, std::milli>(t1 - t0).count();
  result.metrics["depth_missing"] = obs.depth == nullptr ? 1.0 : 0.0;
  const size_t count = config_.max_candidates > 0
                           ? std::min<size_t>(config_.max_candidates, predictions.size())
                           : predictions.size();
  const InitialGuess uniform = UniformGuess(obs);
  for (size_t k = 0; k < count; ++k) {
    InitialGuess guess;
    guess.waypoints = config_.use == "durations"
                          ? uniform.waypoints
                          : learning::WaypointsToWorld(obs, predictions[k].waypoints);
    guess.durations_s = config_.use == "waypoints"
                            ? uniform.durations_s
                            : ClampDurations(obs, predictions[k].durations_s);
    if (!guess.waypoints.allFinite() || !guess.durations_s.allFinite()) continue;
    result.candidates.push_back(std::move(guess));
  }
  if (result.candidates.empty()) {
    result.status = InitStatus::kFailed;
    result.message = "the network produced no finite prediction";
    return result;
  }
  result.status = InitStatus::kOk;
  return result;
}

}  // namespace warmstart
