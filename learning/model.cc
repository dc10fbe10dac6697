#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <string>

#include "common/error.h"
#include "learning/model_impl.h"
#include "optimizer/time_map.h"

namespace warmstart::learning {
namespace {

constexpr char kModelFormat[] = "warmstart.neo-model/1";

torch::nn::Conv2d Conv(int in, int out, int kernel, int stride) {
  return torch::nn::Conv2d(
      torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(true));
}

torch::nn::LeakyReLU Act(double slope) {
  return torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(slope));
}

}  // namespace

// ModelConfig and InputNormalization (JSON, statistics): model_config.cc, without libtorch.

// ---- modules -----------------------------------------------------------------------------

ResidualBlockImpl::ResidualBlockImpl(int in, int out, int stride, bool batch_norm, double slope)
    : slope_(slope) {
  conv1_ = register_module("conv1", Conv(in, out, 3, stride));
  conv2_ = register_module("conv2", Conv(out, out, 3, 1));
  if (batch_norm) {
    bn1_ = register_module("bn1", torch::nn::BatchNorm2d(out));
    bn2_ = register_module("bn2", torch::nn::BatchNorm2d(out));
  }
  if (in != out || stride != 1) {
    shortcut_ = register_module("shortcut", Conv(in, out, 1, stride));
    if (batch_norm) shortcut_bn_ = register_module("shortcut_bn", torch::nn::BatchNorm2d(out));
  }
}

torch::Tensor ResidualBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = conv1_->forward(x);
  if (bn1_) y = bn1_->forward(y);
  y = torch::leaky_relu(y, slope_);
  y = conv2_->forward(y);
  if (bn2_) y = bn2_->forward(y);
  torch::Tensor s = x;
  if (shortcut_) {
    s = shortcut_->forward(x);
    if (shortcut_bn_) s = shortcut_bn_->forward(s);
  }
  return torch::leaky_relu(y + s, slope_);
}

NeoNetImpl::NeoNetImpl(const ModelConfig& config) : config_(config) {
  const double slope = config.leaky_relu_slope;
  torch::nn::Sequential encoder;
  int encoder_out = 0;
  if (config.encoder == "resnet18") {
    encoder->push_back(
        torch::nn::Conv2d(torch::nn::Conv2dOptions(1, 64, 7).stride(2).padding(3).bias(false)));
    encoder->push_back(torch::nn::BatchNorm2d(64));
    encoder->push_back(Act(slope));
    encoder->push_back(torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(3).stride(2).padding(1)));
    int in = 64;
    for (int stage = 0; stage < 4; ++stage) {
      const int out = 64 << stage;
      encoder->push_back(ResidualBlock(in, out, stage == 0 ? 1 : 2, true, slope));
      encoder->push_back(ResidualBlock(out, out, 1, true, slope));
      in = out;
    }
    encoder->push_back(torch::nn::AdaptiveAvgPool2d(torch::nn::AdaptiveAvgPool2dOptions(1)));
    encoder->push_back(torch::nn::Flatten());
    encoder_ = register_module("encoder", encoder);
    encoder_out = in;
  } else {
    const auto& ch = config.encoder_channels;
    const int k = config.stem_kernel;
    stem_ = register_module("stem", torch::nn::Conv2d(torch::nn::Conv2dOptions(1, ch[0], k)
                                                          .stride(config.stem_stride)
                                                          .padding(k % 2 == 1 ? k / 2 : 0)));
    if (config.batch_norm) stem_bn_ = register_module("stem_bn", torch::nn::BatchNorm2d(ch[0]));
    for (size_t i = 1; i < ch.size(); ++i) {
      blocks_.push_back(
          register_module("block" + std::to_string(i),
                          ResidualBlock(ch[i - 1], ch[i], 2, config.batch_norm, slope)));
    }
    encoder_out = ch.back();
  }
  depth_fc_ = register_module("depth_fc", torch::nn::Linear(encoder_out, config.depth_features));

  torch::nn::Sequential inertial;
  int in = kInertialSize;
  for (int width : config.inertial_layers) {
    inertial->push_back(torch::nn::Linear(in, width));
    inertial->push_back(Act(slope));
    in = width;
  }
  inertial_mlp_ = register_module("inertial_mlp", inertial);

  torch::nn::Sequential head;
  in = config.depth_features + config.inertial_layers.back();
  for (int width : config.head_hidden) {
    head->push_back(torch::nn::Linear(in, width));
    head->push_back(Act(slope));
    in = width;
  }
  head->push_back(torch::nn::Linear(in, config.hypotheses * config.outputs_per_hypothesis()));
  head_ = register_module("head", head);

  inertial_mean_ = register_buffer("inertial_mean", torch::zeros({kInertialSize}));
  inertial_std_ = register_buffer("inertial_std", torch::ones({kInertialSize}));
  depth_scale_ = register_buffer("depth_scale", torch::full({1}, config.depth_input.max_range_m));
}

void NeoNetImpl::SetNormalization(const InputNormalization& n) {
  torch::NoGradGuard no_grad;
  for (int i = 0; i < kInertialSize; ++i) {
    inertial_mean_[i] = n.inertial_mean[i];
    inertial_std_[i] = n.inertial_std[i];
  }
  depth_scale_.fill_(n.depth_scale_m);
}

torch::Tensor NeoNetImpl::forward(const torch::Tensor& depth_m, const torch::Tensor& inertial) {
  const double slope = config_.leaky_relu_slope;
  torch::Tensor encoded;
  if (encoder_) {
    encoded = encoder_->forward(depth_m / depth_scale_);
  } else {
    torch::Tensor x = stem_->forward(depth_m / depth_scale_);
    if (stem_bn_) x = stem_bn_->forward(x);
    x = torch::leaky_relu(x, slope);
    for (auto& block : blocks_) x = block->forward(x);
    encoded = x.mean({2, 3});
  }
  const torch::Tensor visual = torch::leaky_relu(depth_fc_->forward(encoded), slope);
  const torch::Tensor inert = inertial_mlp_->forward((inertial - inertial_mean_) / inertial_std_);
  const torch::Tensor features = torch::cat({visual, inert}, 1);
  torch::Tensor out =
      head_->forward(features).view({-1, config_.hypotheses, config_.outputs_per_hypothesis()});
  if (config_.waypoint_residual) {
    // The straight-line waypoints (FastNet::Forward adds the same), waypoint-major like the
    // outputs; zeros on the taus.
    const int d = config_.dimension, m = config_.piece_count;
    const torch::Tensor start = inertial.narrow(1, kInertialStartPosition, d);
    const torch::Tensor target = inertial.narrow(1, kInertialTargetPosition, d);
    std::vector<torch::Tensor> parts;
    for (int j = 1; j < m; ++j) parts.push_back(start + (target - start) * (double(j) / m));
    parts.push_back(torch::zeros({inertial.size(0), m}, inertial.options()));
    out = out + torch::cat(parts, 1).unsqueeze(1);
  }
  return out;
}

std::pair<torch::Tensor, torch::Tensor> NeoNetImpl::Decode(const torch::Tensor& raw) const {
  const int wv = config_.waypoint_values();
  const torch::Tensor waypoints = raw.narrow(2, 0, wv);
  const torch::Tensor tau = raw.narrow(2, wv, config_.piece_count);
  const double range = config_.max_piece_duration_s - config_.min_piece_duration_s;
  return {waypoints, torch::sigmoid(tau) * range + config_.min_piece_duration_s};
}

namespace {

RowMatrixXf ToRowMatrix(const torch::Tensor& t, int64_t rows) {
  const torch::Tensor c = t.detach().contiguous().to(torch::kFloat32).view({rows, -1});
  return Eigen::Map<const RowMatrixXf>(c.data_ptr<float>(), rows, c.size(1));
}

Eigen::VectorXf ToVector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().contiguous().to(torch::kFloat32).view({-1});
  return Eigen::Map<const Eigen::VectorXf>(c.data_ptr<float>(), c.numel());
}

// A conv with its (optional, eval-mode) batch norm folded in, input scaled by 1 / input_scale.
FastConv FoldConv(const torch::nn::Conv2d& conv, const torch::nn::BatchNorm2d& bn,
                  double input_scale = 1.0) {
  FastConv f;
  const auto& w = conv->weight;
  f.out_channels = static_cast<int>(w.size(0));
  f.in_channels = static_cast<int>(w.size(1));
  f.kernel = static_cast<int>(w.size(2));
  f.stride = static_cast<int>((*conv->options.stride())[0]);
  f.padding = f.kernel % 2 == 1 ? f.kernel / 2 : 0;
  f.weight = ToRowMatrix(w, f.out_channels) / static_cast<float>(input_scale);
  f.bias =
      conv->bias.defined() ? ToVector(conv->bias) : Eigen::VectorXf::Zero(f.out_channels).eval();
  if (bn) {
    const Eigen::VectorXf gamma = ToVector(bn->weight), beta = ToVector(bn->bias);
    const Eigen::VectorXf mean = ToVector(bn->running_mean), var = ToVector(bn->running_var);
    const float eps = static_cast<float>(bn->options.eps());
    const Eigen::VectorXf scale = gamma.array() / (var.array() + eps).sqrt();
    f.weight = scale.asDiagonal() * f.weight;
    f.bias = (f.bias - mean).cwiseProduct(scale) + beta;
  }
  f.Prepare();
  return f;
}

std::vector<FastLinear> Linears(const torch::nn::Sequential& seq) {
  std::vector<FastLinear> out;
  for (const auto& child : seq->children()) {
    if (auto* linear = child->as<torch::nn::Linear>()) {
      FastLinear f;
      f.weight = ToRowMatrix(linear->weight, linear->weight.size(0));
      f.bias = ToVector(linear->bias);
      out.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<FastNet> NeoNetImpl::BuildFastNet() const {
  if (encoder_) return nullptr;
  torch::NoGradGuard no_grad;
  auto fast = std::make_unique<FastNet>();
  fast->height = config_.depth_input.height_px;
  fast->width = config_.depth_input.width_px;
  fast->slope = static_cast<float>(config_.leaky_relu_slope);
  if (config_.waypoint_residual) {
    fast->residual_dimension = config_.dimension;
    fast->residual_pieces = config_.piece_count;
    fast->hypotheses = config_.hypotheses;
  }
  fast->stem = FoldConv(stem_, stem_bn_, depth_scale_.item<double>());
  for (const auto& block : blocks_) {
    FastResidualBlock b;
    b.conv1 = FoldConv(block->conv1_, block->bn1_);
    b.conv2 = FoldConv(block->conv2_, block->bn2_);
    b.has_shortcut = static_cast<bool>(block->shortcut_);
    if (b.has_shortcut) b.shortcut = FoldConv(block->shortcut_, block->shortcut_bn_);
    fast->blocks.push_back(std::move(b));
  }
  fast->depth_fc.weight = ToRowMatrix(depth_fc_->weight, depth_fc_->weight.size(0));
  fast->depth_fc.bias = ToVector(depth_fc_->bias);
  fast->inertial = Linears(inertial_mlp_);
  // Fold (x - mean) / std into the first inertial layer.
  const Eigen::VectorXf mean = ToVector(inertial_mean_),
                        inv_std = ToVector(inertial_std_).cwiseInverse();
  FastLinear& first = fast->inertial.front();
  first.bias -= first.weight * mean.cwiseProduct(inv_std);
  first.weight = first.weight * inv_std.asDiagonal();
  fast->head = Linears(head_);
  return fast;
}

SampleTensors StackSamples(const std::vector<DatasetSample>& samples,
                           const std::vector<size_t>& indices, const ModelConfig& config) {
  const int64_t n = static_cast<int64_t>(indices.size());
  const int h = config.depth_input.height_px, w = config.depth_input.width_px;
  const int wv = config.waypoint_values(), m = config.piece_count;
  SampleTensors t;
  t.depth = torch::empty({n, 1, h, w});
  t.inertial = torch::empty({n, kInertialSize});
  t.waypoints = torch::empty({n, wv});
  t.durations = torch::empty({n, m});
  float* depth = t.depth.data_ptr<float>();
  float* inertial = t.inertial.data_ptr<float>();
  float* waypoints = t.waypoints.data_ptr<float>();
  float* durations = t.durations.data_ptr<float>();
  for (int64_t k = 0; k < n; ++k) {
    const DatasetSample& s = samples[indices[k]];
    if (s.depth_m.size() != static_cast<size_t>(h) * w ||
        s.waypoints_body_m.size() != static_cast<size_t>(wv) ||
        s.durations_s.size() != static_cast<size_t>(m)) {
      throw InputError("sample " + std::to_string(indices[k]) +
                       ": shape does not match the model (depth " + std::to_string(w) + "x" +
                       std::to_string(h) + ", " + std::to_string(wv) + " waypoint values, " +
                       std::to_string(m) + " durations)");
    }
    std::copy(s.depth_m.begin(), s.depth_m.end(), depth + k * h * w);
    std::copy(s.inertial.begin(), s.inertial.end(), inertial + k * kInertialSize);
    std::copy(s.waypoints_body_m.begin(), s.waypoints_body_m.end(), waypoints + k * wv);
    std::copy(s.durations_s.begin(), s.durations_s.end(), durations + k * m);
  }
  return t;
}

// ---- NeoModel ----------------------------------------------------------------------------

namespace {

// Reads the archive's "net" weights into `net`, which `path`'s metadata built: an InputError
// when a tensor's shape is not the one the architecture expects.
void LoadWeights(const std::string& path, torch::serialize::InputArchive* archive,
                 NeoNetImpl& net) {
  // Module::load replaces tensors whatever their shape: check them against the config's.
  std::vector<std::pair<std::string, std::vector<int64_t>>> expected;
  for (const auto& p : net.named_parameters()) {
    expected.emplace_back(p.key(), p.value().sizes().vec());
  }
  for (const auto& b : net.named_buffers()) {
    expected.emplace_back(b.key(), b.value().sizes().vec());
  }
  torch::serialize::InputArchive weights;
  archive->read("net", weights);
  net.load(weights);
  auto shape_text = [](const std::vector<int64_t>& shape) {
    std::string text = "[";
    for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
    return text + "]";
  };
  auto check = [&](const std::string& name, const torch::Tensor& tensor) {
    for (const auto& [key, shape] : expected) {
      if (key != name || tensor.sizes().vec() == shape) continue;
      throw InputError(path + ": the weights do not fit the architecture in its metadata: net." +
                       name + " has shape " + shape_text(tensor.sizes().vec()) +
                       ", the config expects " + shape_text(shape) +
                       " (weights of another model config?)");
    }
  };
  for (const auto& p : net.named_parameters()) check(p.key(), p.value());
  for (const auto& b : net.named_buffers()) check(b.key(), b.value());
}

}  // namespace

NeoModel::NeoModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

NeoModel::NeoModel(const ModelConfig& config, uint64_t seed) : impl_(std::make_unique<Impl>()) {
  torch::manual_seed(seed);
  impl_->config = config;
  impl_->normalization = InputNormalization::Identity(config.depth_input.max_range_m);
  impl_->net = NeoNet(config);
  impl_->net->SetNormalization(impl_->normalization);
  impl_->RebuildFast();
}

NeoModel::~NeoModel() = default;
NeoModel::NeoModel(NeoModel&&) noexcept = default;
NeoModel& NeoModel::operator=(NeoModel&&) noexcept = default;

void NeoModel::Save(const std::string& path) const {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  nlohmann::json meta = {{"format", kModelFormat},
                         {"config", impl_->config.ToJson()},
                         {"normalization", impl_->normalization.ToJson()}};
  torch::serialize::OutputArchive archive;
  archive.write("neo_meta_json", c10::IValue(meta.dump()));
  torch::serialize::OutputArchive weights;
  impl_->net->save(weights);
  archive.write("net", weights);
  try {
    archive.save_to(path);
  } catch (const c10::Error& e) {
    throw InputError(path + ": cannot write the model: " + e.what_without_backtrace());
  }
}

NeoModel NeoModel::Load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path + ": model file not found");
  }
  auto impl = std::make_unique<Impl>();
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    c10::IValue meta_value;
    if (!archive.try_read("neo_meta_json", meta_value) || !meta_value.isString()) {
      throw InputError(path + ": not a warmstart NEO model (no neo_meta_json record)");
    }
    const nlohmann::json meta = nlohmann::json::parse(meta_value.toStringRef());
    JsonObjectReader r(meta, path);
    if (r.String("format") != kModelFormat) {
      r.Fail("format", std::string("\"") + kModelFormat + "\"", meta.at("format"));
    }
    JsonObjectReader config = r.Object("config");
    impl->config.Read(&config);
    config.ExpectNoUnknownKeys();
    JsonObjectReader norm = r.Object("normalization");
    impl->normalization.Read(&norm);
    norm.ExpectNoUnknownKeys();
    r.ExpectNoUnknownKeys();
    impl->net = NeoNet(impl->config);
    LoadWeights(path, &archive, *impl->net);
  } catch (const c10::Error& e) {
    throw InputError(path + ": cannot load the model (corrupt or not a warmstart NEO model): " +
                     e.what_without_backtrace());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": cannot load the model: bad metadata: " + e.what());
  }
  impl->RebuildFast();
  return NeoModel(std::move(impl));
}

std::vector<BodyPrediction> NeoModel::Predict(const std::vector<float>& depth_m,
                                              const InertialVector24& inertial) const {
  const ModelConfig& c = impl_->config;
  const int h = c.depth_input.height_px, w = c.depth_input.width_px;
  if (depth_m.size() != static_cast<size_t>(h) * w) {
    throw InputError("NeoModel::Predict: depth image of the wrong size");
  }
  float inertial_f[kInertialSize];
  for (int i = 0; i < kInertialSize; ++i) inertial_f[i] = static_cast<float>(inertial(i));
  Eigen::VectorXf raw;
  if (impl_->fast) {
    raw = impl_->fast->Forward(depth_m.data(), inertial_f);
  } else {
    torch::InferenceMode guard;
    const torch::Tensor depth =
        torch::from_blob(const_cast<float*>(depth_m.data()), {1, 1, h, w}, torch::kFloat32);
    const torch::Tensor inert = torch::from_blob(inertial_f, {1, kInertialSize}, torch::kFloat32);
    const torch::Tensor out = impl_->net->forward(depth, inert).contiguous();
    raw = Eigen::Map<const Eigen::VectorXf>(out.data_ptr<float>(), out.numel());
  }
  const int wv = c.waypoint_values(), m = c.piece_count, p = c.outputs_per_hypothesis();
  const optimizer::TimeMap time_map{c.min_piece_duration_s, c.max_piece_duration_s};
  std::vector<BodyPrediction> out(c.hypotheses);
  for (int k = 0; k < c.hypotheses; ++k) {
    out[k].waypoints.resize(c.dimension, c.piece_count - 1);
    for (int i = 0; i < wv; ++i) out[k].waypoints.data()[i] = raw(k * p + i);  // column-major
    out[k].durations_s.resize(m);
    for (int i = 0; i < m; ++i) {
      out[k].durations_s(i) = time_map.Duration(raw(k * p + wv + i));
    }
  }
  return out;
}

std::vector<float> NeoModel::RawOutputs(const std::vector<DatasetSample>& samples) const {
  std::vector<size_t> indices(samples.size());
  for (size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  const SampleTensors t = StackSamples(samples, indices, impl_->config);
  torch::InferenceMode guard;
  const torch::Tensor raw = impl_->net->forward(t.depth, t.inertial).contiguous();
  return std::vector<float>(raw.data_ptr<float>(), raw.data_ptr<float>() + raw.numel());
}

const ModelConfig& NeoModel::config() const { return impl_->config; }
const InputNormalization& NeoModel::normalization() const { return impl_->normalization; }

void NeoModel::set_normalization(const InputNormalization& normalization) {
  impl_->normalization = normalization;
  impl_->net->SetNormalization(normalization);
  impl_->RebuildFast();
}

int64_t NeoModel::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

nlohmann::json NeoModel::Describe() const {
  return {{"architecture", impl_->config.ToJson()},
          {"normalization", impl_->normalization.ToJson()},
          {"parameter_count", parameter_count()}};
}

void ConfigureTorchThreads(int threads) {
  static std::mutex mutex;
  static int configured = 0;  // 0: not yet set by this process
  if (threads < 1)
    throw InputError("libtorch threads: expected >= 1, got " + std::to_string(threads));
  std::lock_guard<std::mutex> lock(mutex);
  if (configured == 0) {
    torch::set_num_threads(threads);
    configured = threads;
  } else if (configured != threads) {
    throw InputError("libtorch threads: this process already uses " + std::to_string(configured) +
                     " intra-op thread(s), and the count is process-wide; " +
                     std::to_string(threads) + " was asked for (use one value per process)");
  }
}

}  // namespace warmstart::learning
