// The model card (learning/trainer.h): plain JSON, so the CLI writes it without the network
// library.
#include <cmath>

#include "learning/trainer.h"

namespace warmstart::learning {

nlohmann::json ModelCard(const TrainConfig& config, const TrainResult& result,
                         const std::string& command_line, const std::string& data_dir,
                         const std::string& data_index_hash, const std::string& validation_dir,
                         const std::string& validation_index_hash) {
  auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json epochs = nlohmann::json::array();
  for (const auto& e : result.epochs) {
    epochs.push_back({{"epoch", e.epoch},
                      {"train_loss", e.train_loss},
                      {"val_loss", number(e.val_loss)},
                      {"learning_rate", e.learning_rate},
                      {"time_s", e.time_s},
                      {"best", e.best}});
  }
  const EpochStats last = result.epochs.empty() ? EpochStats{} : result.epochs.back();
  return {{"schema", "warmstart.model-card/1"},
          {"command_line", command_line},
          {"data", {{"dir", data_dir}, {"index_fnv1a64", data_index_hash}}},
          {"validation",
           validation_dir.empty()
               ? nlohmann::json{{"split", "per_sample"}, {"val_fraction", config.val_fraction}}
               : nlohmann::json{{"split", "per_world"},
                                {"dir", validation_dir},
                                {"index_fnv1a64", validation_index_hash}}},
          {"train_config", config.ToJson()},
          {"epochs_run", static_cast<int>(result.epochs.size())},
          {"best_epoch", result.best_epoch},
          {"best_val_loss", number(result.best_val_loss)},
          {"final_train_loss", last.train_loss},
          {"final_val_loss", number(last.val_loss)},
          {"train_samples", result.train_samples},
          {"val_samples", result.val_samples},
          {"train_samples_per_s", result.train_samples_per_s},
          {"model", result.model},
          {"epochs", epochs}};
}

}  // namespace warmstart::learning
