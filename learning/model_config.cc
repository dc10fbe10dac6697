// The parts of model.h that need no libtorch: ModelConfig and InputNormalization (their JSON
// form, read from a model's metadata, `warmstart train --model` and the model card, and the
// normalisation statistics). In warmstart_learning, so readers and tools need not link torch.

#include <climits>
#include <cmath>

#include "common/error.h"
#include "learning/model.h"

namespace warmstart::learning {
namespace {

std::vector<int> IntList(JsonObjectReader* r, const std::string& key,
                         const std::vector<int>& default_value) {
  if (!r->Has(key)) return default_value;
  const auto& v = r->Raw(key);
  if (!v.is_array() || v.empty()) r->Fail(key, "a non-empty array of integers >= 1", v);
  std::vector<int> out;
  for (const auto& x : v) {
    if (!x.is_number_integer() || x.get<int64_t>() < 1 || x.get<int64_t>() > INT_MAX) {
      r->Fail(key, "a non-empty array of integers >= 1", v);
    }
    out.push_back(x.get<int>());
  }
  return out;
}

}  // namespace

// ---- config ------------------------------------------------------------------------------

void ModelConfig::Read(JsonObjectReader* r) {
  encoder = r->Choice("encoder", {"small_resnet", "resnet18"}, encoder);
  encoder_channels = IntList(r, "encoder_channels", encoder_channels);
  stem_kernel = r->Integer("stem_kernel", stem_kernel);
  if (stem_kernel < 1 || stem_kernel > 9)
    r->Fail("stem_kernel", "an integer in [1, 9]", stem_kernel);
  stem_stride = r->Integer("stem_stride", stem_stride);
  if (stem_stride < 1 || stem_stride > 8)
    r->Fail("stem_stride", "an integer in [1, 8]", stem_stride);
  batch_norm = r->Bool("batch_norm", batch_norm);
  depth_features = r->Integer("depth_features", depth_features);
  if (depth_features < 1) r->Fail("depth_features", "an integer >= 1", depth_features);
  inertial_layers = IntList(r, "inertial_layers", inertial_layers);
  head_hidden = IntList(r, "head_hidden", head_hidden);
  leaky_relu_slope = r->NonNegativeNumber("leaky_relu_slope", leaky_relu_slope);
  hypotheses = r->Integer("hypotheses", hypotheses);
  if (hypotheses < 1 || hypotheses > 64) r->Fail("hypotheses", "an integer in [1, 64]", hypotheses);
  waypoint_residual = r->Bool("waypoint_residual", waypoint_residual);
  if (r->Has("depth_input")) {
    JsonObjectReader depth = r->Object("depth_input");
    depth_input.Read(&depth);
    depth.ExpectNoUnknownKeys();
  }
  piece_count = r->Integer("piece_count", piece_count);
  if (piece_count < 1 || piece_count > kMaxPieceCount) {
    r->Fail("piece_count", "an integer in [1, " + std::to_string(kMaxPieceCount) + "]",
            piece_count);
  }
  dimension = r->Integer("dimension", dimension);
  if (dimension != 2 && dimension != 3) r->Fail("dimension", "2 or 3", dimension);
  min_piece_duration_s = r->PositiveNumber("min_piece_duration_s", min_piece_duration_s);
  max_piece_duration_s = r->PositiveNumber("max_piece_duration_s", max_piece_duration_s);
  if (!(max_piece_duration_s > min_piece_duration_s)) {
    r->Fail("max_piece_duration_s", "a number > min_piece_duration_s", max_piece_duration_s);
  }
}

nlohmann::json ModelConfig::ToJson() const {
  return {{"encoder", encoder},
          {"encoder_channels", encoder_channels},
          {"stem_kernel", stem_kernel},
          {"stem_stride", stem_stride},
          {"batch_norm", batch_norm},
          {"depth_features", depth_features},
          {"inertial_layers", inertial_layers},
          {"head_hidden", head_hidden},
          {"leaky_relu_slope", leaky_relu_slope},
          {"hypotheses", hypotheses},
          {"waypoint_residual", waypoint_residual},
          {"depth_input", depth_input.ToJson()},
          {"piece_count", piece_count},
          {"dimension", dimension},
          {"min_piece_duration_s", min_piece_duration_s},
          {"max_piece_duration_s", max_piece_duration_s}};
}

InputNormalization InputNormalization::Identity(double depth_scale_m) {
  InputNormalization n;
  n.inertial_mean.fill(0.0);
  n.inertial_std.fill(1.0);
  n.depth_scale_m = depth_scale_m;
  return n;
}

InputNormalization InputNormalization::FromSamples(const std::vector<DatasetSample>& samples,
                                                   const std::vector<size_t>& indices,
                                                   double depth_scale_m) {
  InputNormalization n = Identity(depth_scale_m);
  if (indices.empty()) return n;
  for (int f = 0; f < kInertialSize; ++f) {
    double sum = 0, sum_sq = 0;
    for (size_t i : indices) sum += samples[i].inertial[f];
    const double mean = sum / indices.size();
    for (size_t i : indices) sum_sq += std::pow(samples[i].inertial[f] - mean, 2);
    const double std = std::sqrt(sum_sq / indices.size());
    n.inertial_mean[f] = mean;
    n.inertial_std[f] = std < 1e-6 ? 1.0 : std;
  }
  return n;
}

nlohmann::json InputNormalization::ToJson() const {
  return {{"inertial_mean", inertial_mean},
          {"inertial_std", inertial_std},
          {"depth_scale_m", depth_scale_m}};
}

void InputNormalization::Read(JsonObjectReader* r) {
  const Eigen::VectorXd mean = r->Vector("inertial_mean", kInertialSize);
  const Eigen::VectorXd std = r->Vector("inertial_std", kInertialSize);
  for (int i = 0; i < kInertialSize; ++i) {
    inertial_mean[i] = mean(i);
    if (!(std(i) > 0)) r->Fail("inertial_std", "numbers > 0", r->json().at("inertial_std"));
    inertial_std[i] = std(i);
  }
  depth_scale_m = r->PositiveNumber("depth_scale_m");
}

}  // namespace warmstart::learning
