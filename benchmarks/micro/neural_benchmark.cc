// Micro-benchmarks of the learned initializer: one forward pass of the NEO network on one thread
// (target <= 0.2 ms for the default small_resnet at 64 x 48; random weights time the same as
// trained ones), the whole `neural` Initialize (640 x 480 downsampling, inertial vector,
// forward pass, world transform) warm and after a cache eviction, one clock reading, and training
// throughput. The *Shipped benchmarks compare the shipped model (models/neo-poles.pt) on the
// built-in Eigen fast path, on libtorch (C++ modules) and exported to TorchScript by Python
// (warmstart.learning.export_torchscript; its path in $WARMSTART_TORCHSCRIPT_MODEL, else skipped):
//   PYTHONPATH=build/python /usr/bin/python3 -c "from warmstart import learning;
//       learning.export_torchscript('models/neo-poles.pt', '/tmp/neo-ts.pt')"
//   WARMSTART_TORCHSCRIPT_MODEL=/tmp/neo-ts.pt taskset -c 1 build/benchmarks/micro/neural_benchmark
//       --benchmark_filter=Shipped --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (median over repetitions)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "learning/dataset.h"
#include "learning/model.h"
#include "learning/model_interface.h"
#include "learning/neural_initializer.h"
#include "learning/torchscript_model.h"
#include "learning/trainer.h"

namespace {

using namespace warmstart;

std::vector<float> RandomDepth(const learning::ModelConfig& c) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.3f, 6.0f);
  std::vector<float> d(static_cast<size_t>(c.depth_input.width_px) * c.depth_input.height_px);
  for (float& x : d) x = u(rng);
  return d;
}

learning::InertialVector24 SomeInertial() {
  learning::InertialVector24 x;
  for (int i = 0; i < learning::kInertialSize; ++i) x(i) = 0.1 * i - 1.0;
  return x;
}

void PredictBenchmark(benchmark::State& state, const learning::ModelConfig& config) {
  learning::ConfigureTorchThreads(1);
  const learning::NeoModel model(config, 1);
  const auto depth = RandomDepth(config);
  const auto inertial = SomeInertial();
  for (auto _ : state) {
    auto out = model.Predict(depth, inertial);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["parameters"] = static_cast<double>(model.parameter_count());
}

void BM_NeoPredictDefault(benchmark::State& state) {
  PredictBenchmark(state, learning::ModelConfig{});
}
BENCHMARK(BM_NeoPredictDefault)->Unit(benchmark::kMicrosecond);

void BM_NeoPredictDefaultWithBatchNorm(benchmark::State& state) {
  learning::ModelConfig c;
  c.batch_norm = true;
  PredictBenchmark(state, c);
}
BENCHMARK(BM_NeoPredictDefaultWithBatchNorm)->Unit(benchmark::kMicrosecond);

void BM_NeoPredictResNet18(benchmark::State& state) {
  learning::ModelConfig c;
  c.encoder = "resnet18";
  PredictBenchmark(state, c);
}
BENCHMARK(BM_NeoPredictResNet18)->Unit(benchmark::kMicrosecond);

std::string ShippedModelPath() { return ResolveModelPath("models/neo-poles.pt"); }

// The shipped model's inputs: a random image, a fixed inertial vector.
learning::NetworkInputs ShippedInputs(const learning::DepthInputConfig& depth_input) {
  learning::ModelConfig c;
  c.depth_input = depth_input;
  learning::NetworkInputs in;
  in.depth = RandomDepth(c);
  const learning::InertialVector24 inertial = SomeInertial();
  for (int i = 0; i < learning::kInertialSize; ++i) {
    in.inertial[i] = in.raw_inertial[i] = static_cast<float>(inertial(i));
  }
  return in;
}

// The built-in inference path (`neural` on models/neo-poles.pt): the Eigen fast path.
void BM_ShippedFastPath(benchmark::State& state) {
  learning::ConfigureTorchThreads(1);
  const learning::NeoModel model = learning::NeoModel::Load(ShippedModelPath());
  const auto depth = RandomDepth(model.config());
  const auto inertial = SomeInertial();
  for (auto _ : state) {
    auto out = model.Predict(depth, inertial);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ShippedFastPath)->Unit(benchmark::kMicrosecond);

// The same model's libtorch forward (C++ modules, batch of one, as RawOutputs).
void BM_ShippedLibtorchForward(benchmark::State& state) {
  learning::ConfigureTorchThreads(1);
  const learning::NeoModel model = learning::NeoModel::Load(ShippedModelPath());
  learning::DatasetSample sample;
  sample.depth_m = RandomDepth(model.config());
  const auto inertial = SomeInertial();
  for (int i = 0; i < learning::kInertialSize; ++i) sample.inertial[i] = inertial(i);
  sample.waypoints_body_m.assign(model.config().waypoint_values(), 0.0f);
  sample.durations_s.assign(model.config().piece_count, 0.0f);
  const std::vector<learning::DatasetSample> batch = {sample};
  for (auto _ : state) {
    auto out = model.RawOutputs(batch);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ShippedLibtorchForward)->Unit(benchmark::kMicrosecond);

// The shipped model exported to TorchScript, as `neural` runs it (forward and decoding).
void BM_ShippedTorchScript(benchmark::State& state) {
  const char* path = std::getenv("WARMSTART_TORCHSCRIPT_MODEL");
  if (path == nullptr) {
    state.SkipWithError("set WARMSTART_TORCHSCRIPT_MODEL to an export of models/neo-poles.pt");
    return;
  }
  learning::ConfigureTorchThreads(1);
  const std::string card = learning::ModelCardPath(path);
  const auto interface = learning::ReadTorchScriptCard(card);
  if (!interface) {
    state.SkipWithError("no model card with a torchscript section beside the module");
    return;
  }
  const auto model = learning::TorchScriptModel::Load(path, card, *interface);
  const learning::NetworkInputs inputs = ShippedInputs(interface->depth_input);
  for (auto _ : state) {
    auto out = model.Predict(inputs);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ShippedTorchScript)->Unit(benchmark::kMicrosecond);

// Reads and writes `kib` KiB, so that the caches hold that instead of the network's weights and
// buffers (as solves.timing.evict_cache_kib does before a cold solve).
void EvictCaches(std::vector<uint64_t>* buffer) {
  for (uint64_t& word : *buffer) word = word * 6364136223846793005ull + 1;
  benchmark::DoNotOptimize(buffer->data());
}

// The whole `neural` Initialize; with a non-zero argument, after evicting that many KiB from the
// caches before each call (the eviction itself untimed): the warm and the cold cost of the same
// call, to measure what the weights falling out of cache cost.
void BM_NeuralInitialize(benchmark::State& state) {
  const int evict_kib = static_cast<int>(state.range(0));
  std::vector<uint64_t> buffer(static_cast<size_t>(evict_kib) * 1024 / sizeof(uint64_t), 1);
  const auto path = std::filesystem::temp_directory_path() /
                    ("warmstart-neural-benchmark-" + std::to_string(::getpid()) + ".pt");
  learning::NeoModel(learning::ModelConfig{}, 1).Save(path.string());
  NeuralConfig config;
  config.model_path = path.string();
  const NeuralInitializer init(config);
  std::filesystem::remove(path);
  DepthImage depth;
  depth.depth_m.assign(640 * 480, 4.0f);
  Observation obs;
  obs.depth = &depth;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.target.position = Eigen::Vector3d(5, 0.5, 2);
  double inference_ms = 0;
  for (auto _ : state) {
    if (evict_kib > 0) {
      state.PauseTiming();
      EvictCaches(&buffer);
      state.ResumeTiming();
    }
    const InitResult result = init.Initialize(obs, Deadline::Never());
    inference_ms += result.metrics.at("inference_ms");
    benchmark::DoNotOptimize(result.candidates.data());
  }
  state.counters["inference_us"] =
      benchmark::Counter(inference_ms * 1e3, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_NeuralInitialize)->Arg(0)->Arg(16384)->Unit(benchmark::kMicrosecond);

// What one reading of the clock the planner's timings use costs (two per timed interval).
void BM_SteadyClockNow(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(std::chrono::steady_clock::now());
}
BENCHMARK(BM_SteadyClockNow)->Unit(benchmark::kNanosecond);

void BM_DownsampleDepth640x480(benchmark::State& state) {
  DepthImage depth;
  depth.depth_m.assign(640 * 480, 4.0f);
  const learning::DepthInputConfig config;
  for (auto _ : state) {
    auto out = learning::DownsampleDepth(&depth, config);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DownsampleDepth640x480)->Unit(benchmark::kMicrosecond);

// Training throughput (forward, backward, Adam step) of the default architecture at 64 x 48,
// batch 64, on `threads` libtorch threads: items_per_second = training samples a second.
void BM_TrainEpoch(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  learning::DatasetMeta meta;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.3f, 6.0f);
  std::vector<learning::DatasetSample> samples(1024);
  for (auto& s : samples) {
    s.depth_m.resize(meta.depth_values());
    for (float& d : s.depth_m) d = u(rng);
    for (float& x : s.inertial) x = u(rng);
    s.waypoints_body_m = {u(rng), u(rng), u(rng), u(rng)};
    s.durations_s = {1.0f, 1.5f, 2.0f};
  }
  learning::TrainConfig config;
  config.epochs = 1;
  config.val_fraction = 0.0;
  config.threads = threads;
  const auto out = std::filesystem::temp_directory_path() /
                   ("warmstart-train-benchmark-" + std::to_string(::getpid()) + ".pt");
  double samples_per_s = 0;
  for (auto _ : state) {
    const auto result = learning::Train(samples, meta, config, out.string());
    samples_per_s = result.train_samples_per_s;
  }
  std::filesystem::remove(out);
  state.counters["train_samples_per_s"] = samples_per_s;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(samples.size()));
  learning::ConfigureTorchThreads(1);
}
BENCHMARK(BM_TrainEpoch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
