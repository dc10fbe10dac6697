#include "learning/model_interface.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "optimizer/time_map.h"

namespace warmstart::learning {
namespace {

// Every key of `names` must be present (a card states its interface in full).
void RequireKeys(JsonObjectReader* r, std::initializer_list<const char*> names) {
  for (const char* name : names) r->Raw(name);
}

}  // namespace

TorchScriptInterface TorchScriptInterface::Read(JsonObjectReader* ts) {
  TorchScriptInterface out;
  if (ts->String("format") != kTorchScriptFormat) {
    ts->Fail("format", std::string("\"") + kTorchScriptFormat + "\"", ts->json().at("format"));
  }
  JsonObjectReader input = ts->Object("input");
  JsonObjectReader depth = input.Object("depth");
  RequireKeys(&depth, {"width_px", "height_px", "max_range_m", "reduction"});
  out.depth_input.Read(&depth);
  depth.ExpectNoUnknownKeys();
  if (input.String("inertial") != kInertialLayout) {
    input.Fail("inertial", std::string("\"") + kInertialLayout + "\"", input.json().at("inertial"));
  }
  if (input.Has("normalization") && !input.json().at("normalization").is_null()) {
    JsonObjectReader norm = input.Object("normalization");
    InputNormalization n;
    n.Read(&norm);
    norm.ExpectNoUnknownKeys();
    out.normalization = n;
  }
  input.ExpectNoUnknownKeys();

  JsonObjectReader output = ts->Object("output");
  RequireKeys(&output, {"piece_count", "dimension", "hypotheses", "waypoint_residual", "durations",
                        "min_piece_duration_s", "max_piece_duration_s"});
  out.piece_count = output.Integer("piece_count");
  if (out.piece_count < 1 || out.piece_count > kMaxPieceCount) {
    output.Fail("piece_count", "an integer in [1, " + std::to_string(kMaxPieceCount) + "]",
                output.json().at("piece_count"));
  }
  out.dimension = output.Integer("dimension");
  if (out.dimension != 2 && out.dimension != 3) {
    output.Fail("dimension", "2 or 3", output.json().at("dimension"));
  }
  out.hypotheses = output.Integer("hypotheses");
  if (out.hypotheses < 1 || out.hypotheses > 64) {
    output.Fail("hypotheses", "an integer in [1, 64]", output.json().at("hypotheses"));
  }
  out.waypoint_residual = output.Bool("waypoint_residual", false);
  out.durations = output.Choice("durations", {"time_map", "seconds"}, "time_map");
  out.min_piece_duration_s = output.PositiveNumber("min_piece_duration_s");
  out.max_piece_duration_s = output.PositiveNumber("max_piece_duration_s");
  if (out.max_piece_duration_s <= out.min_piece_duration_s) {
    output.Fail("max_piece_duration_s", "a number > min_piece_duration_s",
                out.max_piece_duration_s);
  }
  output.ExpectNoUnknownKeys();
  ts->ExpectNoUnknownKeys();
  return out;
}

nlohmann::json TorchScriptInterface::ToJson() const {
  return {{"format", kTorchScriptFormat},
          {"input",
           {{"depth", depth_input.ToJson()},
            {"inertial", kInertialLayout},
            {"normalization", normalization ? normalization->ToJson() : nlohmann::json()}}},
          {"output",
           {{"piece_count", piece_count},
            {"dimension", dimension},
            {"hypotheses", hypotheses},
            {"waypoint_residual", waypoint_residual},
            {"durations", durations},
            {"min_piece_duration_s", min_piece_duration_s},
            {"max_piece_duration_s", max_piece_duration_s}}}};
}

TorchScriptInterface TorchScriptInterface::OfModelConfig(const ModelConfig& config) {
  TorchScriptInterface out;
  out.depth_input = config.depth_input;
  out.piece_count = config.piece_count;
  out.dimension = config.dimension;
  out.hypotheses = config.hypotheses;
  out.waypoint_residual = false;  // NeoNet's forward adds the straight line itself
  out.durations = "time_map";
  out.min_piece_duration_s = config.min_piece_duration_s;
  out.max_piece_duration_s = config.max_piece_duration_s;
  return out;
}

std::string ModelCardPath(const std::string& model_path) {
  return std::filesystem::path(model_path).replace_extension(".json").string();
}

std::optional<TorchScriptInterface> ReadTorchScriptCard(const std::string& card_path) {
  if (!std::filesystem::is_regular_file(card_path)) return std::nullopt;
  const nlohmann::json card = ReadJsonFile(card_path);
  if (!card.is_object() || !card.contains("torchscript")) return std::nullopt;
  JsonObjectReader r(card, card_path);
  r.ExpectSchema("warmstart.model-card/1");
  JsonObjectReader ts = r.Object("torchscript");
  return TorchScriptInterface::Read(&ts);
}

NetworkInputs EncodeNetworkInputs(const Observation& obs, const DepthInputConfig& depth_input,
                                  const std::optional<InputNormalization>& normalization) {
  NetworkInputs in;
  in.depth = DownsampleDepth(obs.depth, depth_input);
  const InertialVector24 inertial = InertialVector(obs);
  for (int i = 0; i < kInertialSize; ++i) {
    in.raw_inertial[i] = static_cast<float>(inertial(i));
    in.inertial[i] = in.raw_inertial[i];
  }
  if (normalization) {
    // In double, then rounded once (as InertialVector's values are).
    for (int i = 0; i < kInertialSize; ++i) {
      in.inertial[i] = static_cast<float>((inertial(i) - normalization->inertial_mean[i]) /
                                          normalization->inertial_std[i]);
    }
    const float scale = static_cast<float>(normalization->depth_scale_m);
    for (float& d : in.depth) d /= scale;
  }
  return in;
}

std::vector<InitialGuess> DecodeNetworkOutputs(const std::vector<float>& raw,
                                               const TorchScriptInterface& interface,
                                               const std::array<float, kInertialSize>& raw_inertial) {
  if (raw.size() != static_cast<size_t>(interface.output_size())) {
    throw InputError("DecodeNetworkOutputs: " + std::to_string(raw.size()) + " outputs, the card "
                     "expects " + std::to_string(interface.output_size()));
  }
  const int d = interface.dimension, m = interface.piece_count;
  const int wv = interface.waypoint_values(), p = interface.outputs_per_hypothesis();
  const optimizer::TimeMap time_map{interface.min_piece_duration_s,
                                    interface.max_piece_duration_s};
  std::vector<InitialGuess> out(interface.hypotheses);
  for (int k = 0; k < interface.hypotheses; ++k) {
    out[k].waypoints.resize(d, m - 1);
    for (int j = 0; j < m - 1; ++j) {
      for (int c = 0; c < d; ++c) {
        double value = raw[k * p + j * d + c];
        if (interface.waypoint_residual) {
          const double start = raw_inertial[kInertialStartPosition + c];
          const double target = raw_inertial[kInertialTargetPosition + c];
          value += start + (target - start) * (double(j + 1) / m);
        }
        out[k].waypoints(c, j) = value;
      }
    }
    out[k].durations_s.resize(m);
    for (int i = 0; i < m; ++i) {
      const double value = raw[k * p + wv + i];
      out[k].durations_s(i) = interface.durations == "time_map" ? time_map.Duration(value) : value;
    }
  }
  return out;
}

}  // namespace warmstart::learning
