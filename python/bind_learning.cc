// warmstart._core.learning: the network's input encoding (the tensors the `neural` initializer
// feeds its network), the `dataset` command's shards and the model card's TorchScript interface
// (learning/model_interface.h, learning/dataset.h). The torch parts live in
// python/warmstart/learning.py; nothing here needs libtorch.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/json_reader.h"
#include "learning/dataset.h"
#include "learning/model_config.h"
#include "learning/model_interface.h"
#include "learning/torch_library.h"
#include "python/bindings.h"
#include "python/observation.h"

namespace warmstart::python {
namespace {

// The interface a `torchscript` section (a dict) states; None: the shipped model's input
// (DepthInputConfig's defaults, no normalisation by the harness).
learning::TorchScriptInterface InterfaceOf(const py::object& torchscript) {
  if (torchscript.is_none()) return learning::TorchScriptInterface{};
  const nlohmann::json json = PythonToJson(torchscript, "torchscript");
  JsonObjectReader reader(json, "torchscript");
  return learning::TorchScriptInterface::Read(&reader);
}

py::tuple Encode(const ObservationHandle& observation, const py::object& torchscript) {
  const learning::TorchScriptInterface interface = InterfaceOf(torchscript);
  const Observation& obs = observation.get();
  learning::NetworkInputs inputs;
  {
    py::gil_scoped_release release;
    inputs = learning::EncodeNetworkInputs(obs, interface.depth_input, interface.normalization);
  }
  const int h = interface.depth_input.height_px, w = interface.depth_input.width_px;
  py::array_t<float> depth({1, 1, h, w});
  std::copy(inputs.depth.begin(), inputs.depth.end(), depth.mutable_data());
  py::array_t<float> inertial({1, learning::kInertialSize});
  std::copy(inputs.inertial.begin(), inputs.inertial.end(), inertial.mutable_data());
  return py::make_tuple(depth, inertial);
}

// The samples as arrays: depth [n, 1, H, W], inertial [n, 24], waypoints [n, D (M-1)] (body
// frame), durations [n, M], and each sample's flight and replan index.
py::dict SampleArrays(const std::vector<learning::DatasetSample>& samples,
                      const learning::DatasetMeta& meta) {
  const py::ssize_t n = static_cast<py::ssize_t>(samples.size());
  const int h = meta.depth.height_px, w = meta.depth.width_px;
  const int wv = meta.waypoint_values(), m = meta.piece_count;
  py::array_t<float> depth({n, py::ssize_t(1), py::ssize_t(h), py::ssize_t(w)});
  py::array_t<float> inertial({n, py::ssize_t(learning::kInertialSize)});
  py::array_t<float> waypoints({n, py::ssize_t(wv)});
  py::array_t<float> durations({n, py::ssize_t(m)});
  py::array_t<uint32_t> flight(n), replan(n);
  {
    float* d = depth.mutable_data();
    float* in = inertial.mutable_data();
    float* wp = waypoints.mutable_data();
    float* du = durations.mutable_data();
    uint32_t* fl = flight.mutable_data();
    uint32_t* re = replan.mutable_data();
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const learning::DatasetSample& s = samples[i];
      std::copy(s.depth_m.begin(), s.depth_m.end(), d + i * h * w);
      std::copy(s.inertial.begin(), s.inertial.end(), in + i * learning::kInertialSize);
      std::copy(s.waypoints_body_m.begin(), s.waypoints_body_m.end(), wp + i * wv);
      std::copy(s.durations_s.begin(), s.durations_s.end(), du + i * m);
      fl[i] = s.flight_index;
      re[i] = s.replan_index;
    }
  }
  py::dict out;
  out["depth"] = depth;
  out["inertial"] = inertial;
  out["waypoints"] = waypoints;
  out["durations"] = durations;
  out["flight_index"] = flight;
  out["replan_index"] = replan;
  return out;
}

// Every sample of a dataset directory as arrays (with their mirror images appended when asked),
// read and checked by learning::DatasetReader.
py::dict ReadDataset(const std::string& dir, bool mirror) {
  std::unique_ptr<learning::DatasetReader> reader;
  std::vector<learning::DatasetSample> samples;
  {
    py::gil_scoped_release release;
    reader = std::make_unique<learning::DatasetReader>(dir);
    samples = reader->ReadAll();
    if (mirror) {
      const learning::DatasetMeta& meta = reader->meta();
      const size_t n = samples.size();
      samples.reserve(2 * n);
      for (size_t i = 0; i < n; ++i) {
        samples.push_back(learning::MirrorSample(samples[i], meta.depth.width_px,
                                                 meta.depth.height_px, meta.dimension));
      }
    }
  }
  py::dict out = SampleArrays(samples, reader->meta());
  const learning::DatasetMeta& meta = reader->meta();
  nlohmann::json meta_json = {
      {"depth", meta.depth.ToJson()},
      {"piece_count", meta.piece_count},
      {"dimension", meta.dimension},
      {"min_piece_duration_s", meta.min_piece_duration_s},
      {"max_piece_duration_s", meta.max_piece_duration_s},
      {"scene", meta.scene},
      {"seeds", meta.seeds},
      {"expert_config", meta.expert_config},
      {"notes", meta.notes},
      {"sample_count", reader->sample_count()},
      {"dropped", reader->dropped()}};
  out["meta"] = JsonToPython(meta_json);
  out["index_hash"] = reader->index_hash();
  out["dir"] = reader->dir();
  return out;
}

// The built-in model's two inference paths on encoded inputs (learning::TorchLibrary::neo_outputs).
py::dict BuiltinOutputs(const std::string& model_path, const py::array_t<float>& depth,
                        const py::array_t<float>& inertial) {
  learning::DatasetSample sample;
  sample.depth_m.assign(depth.data(), depth.data() + depth.size());
  if (inertial.size() != learning::kInertialSize) {
    throw InputError("inertial: expected " + std::to_string(learning::kInertialSize) +
                     " values, got " + std::to_string(inertial.size()));
  }
  std::copy(inertial.data(), inertial.data() + inertial.size(), sample.inertial.begin());
  std::vector<float> raw;
  std::vector<InitialGuess> predictions;
  {
    py::gil_scoped_release release;
    learning::LoadTorchLibrary().neo_outputs(model_path, sample, &raw,
                                             &predictions);
  }
  py::array_t<float> raw_array(static_cast<py::ssize_t>(raw.size()));
  std::copy(raw.begin(), raw.end(), raw_array.mutable_data());
  py::list guesses;
  for (const InitialGuess& g : predictions) {
    py::dict guess;
    guess["waypoints"] = Eigen::MatrixXd(g.waypoints);
    guess["durations_s"] = Eigen::VectorXd(g.durations_s);
    guesses.append(guess);
  }
  py::dict out;
  out["raw"] = raw_array;
  out["predictions"] = guesses;
  return out;
}

}  // namespace

void BindLearning(py::module_& m) {
  py::module_ l = m.def_submodule("learning", "the NEO network's inputs and models");
  l.attr("INERTIAL_SIZE") = learning::kInertialSize;
  l.attr("INERTIAL_LAYOUT") = learning::kInertialLayout;
  l.attr("TORCHSCRIPT_FORMAT") = learning::kTorchScriptFormat;
  l.def("encode", &Encode, py::arg("observation"), py::arg("torchscript") = py::none(),
        "(depth [1, 1, H, W], inertial [1, 24]) float32: what the `neural` initializer feeds a "
        "network with this interface (a card's \"torchscript\" dict; None: the shipped model's)");
  l.def("read_dataset", &ReadDataset, py::arg("path"), py::arg("mirror") = false,
        "every sample of a `warmstart dataset` directory as arrays (shard hashes checked); "
        "mirror: the left-right mirror images appended");
  l.def("builtin_outputs", &BuiltinOutputs, py::arg("model_path"), py::arg("depth"),
        py::arg("inertial"),
        "a `warmstart train` model on encoded inputs: \"raw\", its libtorch forward (k x (D (M-1) "
        "+ M) values), and \"predictions\", what the `neural` initializer's inference path "
        "(the Eigen fast path for small_resnet) predicts in the body frame (waypoints, durations_s)");
  l.def(
      "check_torchscript_interface",
      [](const py::object& torchscript) {
        return JsonToPython(InterfaceOf(torchscript).ToJson());
      },
      py::arg("torchscript"),
      "the \"torchscript\" section as the C++ reader reads it (raises ValueError naming the key)");
  l.def(
      "interface_of_model_config",
      [](const py::object& config) {
        const nlohmann::json json = PythonToJson(config, "config");
        JsonObjectReader reader(json, "config");
        learning::ModelConfig model_config;
        model_config.Read(&reader);
        reader.ExpectNoUnknownKeys();
        return JsonToPython(learning::TorchScriptInterface::OfModelConfig(model_config).ToJson());
      },
      py::arg("config"),
      "the \"torchscript\" section of a built-in model (its ModelConfig as a dict) exported as "
      "it is by warmstart.learning.export_torchscript");
  l.def(
      "model_card_path",
      [](const std::string& model_path) { return learning::ModelCardPath(model_path); },
      py::arg("model_path"), "the card beside a model file (NAME.json for NAME.pt)");
  l.def(
      "fnv1a64",
      [](const py::bytes& data) { return learning::Fnv1a64Hex(std::string(data)); },
      py::arg("data"), "FNV-1a 64 of bytes as 16 hex digits (the dataset index hash)");
}

}  // namespace warmstart::python
