#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include "apps/commands.h"
#include "benchmarks/expert_data/expert_dataset.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "learning/dataset.h"
#include "sim/flight_config.h"
#include "learning/torch_library.h"
#include "learning/trainer.h"

namespace warmstart::apps {
namespace {

void PrintDatasetInfo(const learning::DatasetReader& data, bool json) {
  const auto& m = data.meta();
  nlohmann::json out = {{"dir", data.dir()},
                        {"index_fnv1a64", data.index_hash()},
                        {"sample_count", data.sample_count()},
                        {"shards", data.shards().size()},
                        {"depth", m.depth.ToJson()},
                        {"piece_count", m.piece_count},
                        {"dimension", m.dimension},
                        {"scene", m.scene},
                        {"seeds", m.seeds.size()},
                        {"dropped", data.dropped()}};
  if (json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "dataset " << data.dir() << " (index " << data.index_hash()
            << "): " << data.sample_count() << " samples in " << data.shards().size()
            << " shards, scene " << (m.scene.empty() ? "?" : m.scene) << ", " << m.seeds.size()
            << " flights\n"
            << "  depth " << m.depth.width_px << "x" << m.depth.height_px << " ("
            << m.depth.reduction << ", max " << m.depth.max_range_m << " m), M=" << m.piece_count
            << " D=" << m.dimension << "\n  dropped:";
  for (const auto& [reason, n] : data.dropped()) std::cout << " " << reason << " " << n;
  std::cout << "\n";
}

// The world seeds a dataset's flights flew, from its recorder's notes (empty when not recorded).
std::set<uint64_t> WorldSeedsOf(const learning::DatasetMeta& m) {
  std::set<uint64_t> seeds;
  if (m.notes.contains("world_seed") && m.notes["world_seed"].is_number_unsigned()) {
    const uint64_t first = m.notes["world_seed"].get<uint64_t>();
    const int count = m.notes.value("world_seed_count", 1);
    for (int i = 0; i < count; ++i) seeds.insert(first + static_cast<uint64_t>(i));
  }
  return seeds;
}

// A validation set must hold the same kind of samples, from other worlds.
void CheckValidationData(const learning::DatasetMeta& train, const learning::DatasetMeta& val,
                         const std::string& train_dir, const std::string& val_dir) {
  if (train.depth.ToJson() != val.depth.ToJson() || train.piece_count != val.piece_count ||
      train.dimension != val.dimension || train.min_piece_duration_s != val.min_piece_duration_s ||
      train.max_piece_duration_s != val.max_piece_duration_s) {
    throw InputError("--val-data " + val_dir +
                     ": expected the depth input, M, D and time bounds "
                     "of --data " +
                     train_dir);
  }
  const std::set<uint64_t> a = WorldSeedsOf(train), b = WorldSeedsOf(val);
  for (uint64_t seed : b) {
    if (a.count(seed) && train.scene == val.scene) {
      throw InputError("--val-data " + val_dir + ": world seed " + std::to_string(seed) +
                       " of scene " + val.scene + " is also in --data " + train_dir +
                       "; a per-world split needs disjoint worlds");
    }
  }
}

// The train flags bind to `config` directly; --model and --hypotheses are applied over it.
struct TrainOptions {
  std::string data, val_data, out, model_json = "{}";
  int hypotheses = 1;
  learning::TrainConfig config;
};

#ifdef WARMSTART_HAVE_TORCH
// The flags as a TrainConfig; --model applies architecture keys over the defaults.
learning::TrainConfig TrainConfigOf(const TrainOptions& opt) {
  learning::TrainConfig config = opt.config;
  nlohmann::json model_json;
  try {
    model_json = nlohmann::json::parse(opt.model_json);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("--model: expected a JSON object: ") + e.what());
  }
  JsonObjectReader reader(model_json, "--model");
  config.model.Read(&reader);
  reader.ExpectNoUnknownKeys();
  if (!model_json.contains("hypotheses")) config.model.hypotheses = opt.hypotheses;
  return config;
}

// Trains, writes the model and its card beside it, and prints the progress.
void RunTrain(const TrainOptions& opt, const std::string& command_line) {
  const learning::TrainConfig config = TrainConfigOf(opt);
  if (opt.out.size() < 4 || opt.out.substr(opt.out.size() - 3) != ".pt") {
    throw InputError("--out: expected a path ending in .pt, got \"" + opt.out + "\"");
  }
  const learning::DatasetReader data(opt.data);
  PrintDatasetInfo(data, false);
  const auto samples = data.ReadAll();
  std::unique_ptr<learning::DatasetReader> val_data;
  std::vector<learning::DatasetSample> val_samples;
  if (!opt.val_data.empty()) {
    val_data = std::make_unique<learning::DatasetReader>(opt.val_data);
    PrintDatasetInfo(*val_data, false);
    CheckValidationData(data.meta(), val_data->meta(), opt.data, opt.val_data);
    val_samples = val_data->ReadAll();
  }
  std::printf("training %s encoder, %d epochs, batch %d, lr %g (%s), seed %llu\n",
              config.model.encoder.c_str(), config.epochs, config.batch_size,
              config.learning_rate, config.lr_schedule.c_str(),
              static_cast<unsigned long long>(config.seed));
  const learning::TrainResult result = learning::LoadTorchLibrary().train(
      samples, data.meta(), config, opt.out,
      [](const learning::EpochStats& e) {
        std::printf("epoch %3d  train %.5f  val %.5f  lr %.2e  %.2f s%s\n", e.epoch, e.train_loss,
                    e.val_loss, e.learning_rate, e.time_s, e.best ? "  (saved)" : "");
        std::fflush(stdout);
      },
      val_data ? &val_samples : nullptr);
  const std::string card_path = std::filesystem::path(opt.out).replace_extension(".json").string();
  WriteJsonFile(card_path,
                learning::ModelCard(config, result, command_line, opt.data, data.index_hash(),
                                    opt.val_data, val_data ? val_data->index_hash() : std::string()));
  std::printf(
      "best epoch %d (val %.5f); %lld train / %lld val samples, %.0f samples/s; "
      "the model and its card\n",
      result.best_epoch, result.best_val_loss, static_cast<long long>(result.train_samples),
      static_cast<long long>(result.val_samples), result.train_samples_per_s);
  std::fflush(stdout);
  std::fprintf(stderr, "wrote %s\nwrote %s\n", opt.out.c_str(), card_path.c_str());
}
#endif

void AddDatasetCommand(CLI::App* app, AppContext* context, int* exit_code) {
  struct Options {
    std::string out, config_file;
    std::vector<std::string> overrides;
    learning::ExpertDatasetConfig config;
  };
  auto opt = std::make_shared<Options>();
  learning::ExpertDatasetConfig& c = opt->config;
  auto* cmd = app->add_subcommand(
      "dataset", "Record a training dataset by flying the multistart expert through a scene");
  cmd->add_option("--scene", c.scene, "scene generator")->capture_default_str();
  cmd->add_option("--seed", c.world_seed, "the scene's world seed")->capture_default_str();
  cmd->add_option("--world-seeds", c.world_seed_count,
                  "fly worlds --seed .. --seed + N - 1 in turn (flight k: --seed + k % N)")
      ->capture_default_str();
  cmd->add_option("--flights", c.flights, "expert flights")->capture_default_str();
  cmd->add_option("--first-run-seed", c.first_run_seed, "run seed of flight 0 (then +1)")
      ->capture_default_str();
  cmd->add_option("--jobs", c.jobs, "flights in parallel (the data does not depend on it)");
  cmd->add_option("--config", opt->config_file, "flight config file (sections)");
  cmd->add_option("--set", opt->overrides, "section.key=value flight config override");
  cmd->add_option("--out", opt->out, "dataset directory (must not hold a dataset)")->required();
  cmd->callback([opt, context, exit_code] {
    learning::ExpertDatasetConfig config = opt->config;
    if (!opt->config_file.empty()) {
      config.flight = sim::FlightConfigFromJson(ReadJsonFile(opt->config_file), opt->config_file);
    }
    sim::ApplyOverrides(opt->overrides, &config.flight);
    const auto summary =
        learning::RecordExpertDataset(config, context->registry, opt->out, std::cerr);
    std::cout << "dataset " << opt->out << ": " << summary.samples << " samples from "
              << summary.flights << " expert flights (" << summary.successful_flights
              << " reached the goal), " << summary.dropped << " dropped, " << summary.wall_s
              << " s\n";
    std::cerr << "wrote " << opt->out << "/ (the shards and their index)\n";
    *exit_code = 0;
  });
}

void AddDatasetInfoCommand(CLI::App* app, int* exit_code) {
  struct Options {
    std::string dir;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app->add_subcommand("dataset-info", "Summarise a warmstart.dataset/1 directory");
  cmd->add_option("dir", opt->dir, "dataset directory")->required();
  cmd->add_flag("--json", opt->json, "print JSON");
  cmd->callback([opt, exit_code] {
    const learning::DatasetReader data(opt->dir);
    PrintDatasetInfo(data, opt->json);
    *exit_code = 0;
  });
}

void AddTrainCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<TrainOptions>();
  learning::TrainConfig& c = opt->config;
  auto* cmd = app->add_subcommand(
      "train", "Train the NEO network on a dataset; writes NAME.pt and the model card NAME.json");
  cmd->add_option("--data", opt->data, "dataset directory (warmstart.dataset/1)")->required();
  cmd->add_option("--val-data", opt->val_data,
                  "validation dataset of other worlds (a per-world split: early stopping and "
                  "model selection on it; --val-fraction is then unused)");
  cmd->add_option("--out", opt->out, "model file, e.g. models/neo-poles.pt")->required();
  cmd->add_option("--epochs", c.epochs, "epochs")->capture_default_str();
  cmd->add_option("--batch", c.batch_size, "batch size")->capture_default_str();
  cmd->add_option("--lr", c.learning_rate, "Adam learning rate")->capture_default_str();
  cmd->add_option("--lr-schedule", c.lr_schedule, "none | step | cosine")->capture_default_str();
  cmd->add_option("--seed", c.seed, "seed of the weights, split and shuffling")
      ->capture_default_str();
  cmd->add_option("--val-fraction", c.val_fraction, "held-out validation fraction")
      ->capture_default_str();
  cmd->add_option("--weight-decay", c.weight_decay, "Adam's L2 weight decay")
      ->capture_default_str();
  cmd->add_flag("--mirror", c.mirror,
                "also train on every training sample's mirror image (left and right swapped)");
  cmd->add_option("--threads", c.threads, "libtorch threads (1: deterministic)")
      ->capture_default_str();
  cmd->add_option("--hypotheses", opt->hypotheses, "k predictions (winner-takes-all when > 1)")
      ->capture_default_str();
  cmd->add_option("--model", opt->model_json,
                  "architecture overrides as a JSON object (learning::ModelConfig keys)");
  cmd->callback([opt, context, exit_code] {
#ifdef WARMSTART_HAVE_TORCH
    RunTrain(*opt, context->command_line);
    *exit_code = 0;
#else
    (void)context;
    throw InputError("train: this warmstart was built without libtorch");
#endif
  });
}

}  // namespace

void AddLearningCommands(CLI::App* app, AppContext* context, int* exit_code) {
  AddDatasetCommand(app, context, exit_code);
  AddDatasetInfoCommand(app, exit_code);
  AddTrainCommand(app, context, exit_code);
}

}  // namespace warmstart::apps
