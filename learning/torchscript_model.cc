#include "learning/torchscript_model.h"

#include <torch/script.h>

#include <filesystem>

#include "common/error.h"

namespace warmstart::learning {

struct TorchScriptModel::Impl {
  TorchScriptInterface interface;
  mutable torch::jit::Module module;  // forward is not const in the API; it only reads weights

  torch::Tensor Forward(const float* depth, const float* inertial) const {
    const int h = interface.depth_input.height_px, w = interface.depth_input.width_px;
    // from_blob does not copy: the inputs outlive the call.
    std::vector<torch::jit::IValue> args{
        torch::from_blob(const_cast<float*>(depth), {1, 1, h, w}, torch::kFloat32),
        torch::from_blob(const_cast<float*>(inertial), {1, kInertialSize}, torch::kFloat32)};
    return module.forward(args).toTensor();
  }

  // Runs the module once on its card's input size and returns how many values it gives for one
  // input (its shape in *shape_out); an InputError naming the module and card when it cannot run
  // or returns something that is not float32 [1, ...].
  int64_t ProbeOutputValues(const std::string& module_path, const std::string& card_path,
                            std::string* shape_out) const;
};

int64_t TorchScriptModel::Impl::ProbeOutputValues(const std::string& module_path,
                                                  const std::string& card_path,
                                                  std::string* shape_out) const {
  // The probe: "nothing seen" and a zero inertial vector, as encoded. Two passes, since the
  // profiling executor optimises the graph after the first.
  NetworkInputs probe;
  probe.depth.assign(static_cast<size_t>(interface.depth_input.width_px) *
                         interface.depth_input.height_px,
                     static_cast<float>(interface.depth_input.max_range_m));
  probe.inertial.fill(0.0f);
  probe.raw_inertial.fill(0.0f);
  int64_t values = 0;
  std::string& shape = *shape_out;
  try {
    torch::NoGradGuard no_grad;
    for (int pass = 0; pass < 2; ++pass) {
      const torch::Tensor out = Forward(probe.depth.data(), probe.inertial.data());
      values = out.numel();
      shape = "[";
      for (int64_t i = 0; i < out.dim(); ++i) shape += (i ? ", " : "") + std::to_string(out.size(i));
      shape += "]";
      if (out.dim() < 1 || out.size(0) != 1 || out.scalar_type() != torch::kFloat32) {
        throw InputError(module_path + ": forward(depth [1, 1, H, W], inertial [1, 24]) returned " +
                         "a tensor of shape " + shape + " and type " +
                         std::string(c10::toString(out.scalar_type())) +
                         ", expected float32 [1, k * (D (M-1) + M)] (see docs/python.md)");
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // c10::Error, or the interpreter's JITException (a std::runtime_error).
    const auto* c10 = dynamic_cast<const c10::Error*>(&e);
    throw InputError(module_path + ": forward(depth [1, 1, " +
                     std::to_string(interface.depth_input.height_px) + ", " +
                     std::to_string(interface.depth_input.width_px) +
                     "] float32, inertial [1, 24] float32) failed on the input size of its card " +
                     card_path + " (torchscript.input.depth): " +
                     (c10 ? c10->what_without_backtrace() : e.what()));
  }
  return values;
}

TorchScriptModel::TorchScriptModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

TorchScriptModel TorchScriptModel::Load(const std::string& module_path,
                                        const std::string& card_path,
                                        const TorchScriptInterface& interface) {
  if (!std::filesystem::is_regular_file(module_path)) {
    throw InputError(module_path + ": model file not found");
  }
  auto impl = std::make_shared<Impl>();
  impl->interface = interface;
  try {
    impl->module = torch::jit::load(module_path, torch::kCPU);
  } catch (const c10::Error& e) {
    throw InputError(module_path + ": cannot load the TorchScript module (its card " + card_path +
                     " says it is one; write it with torch.jit.save): " +
                     e.what_without_backtrace());
  }
  if (!impl->module.find_method("forward")) {
    throw InputError(module_path + ": the TorchScript module has no forward method (its card " +
                     card_path + " says it is a network)");
  }
  impl->module.eval();
  std::string shape;
  const int64_t values = impl->ProbeOutputValues(module_path, card_path, &shape);
  if (values != interface.output_size()) {
    throw InputError(
        card_path + ": torchscript.output: the module " + module_path + " returns " +
        std::to_string(values) + " values (shape " + shape + ") for one input, the card's layout " +
        "expects hypotheses x (dimension x (piece_count - 1) + piece_count) = " +
        std::to_string(interface.hypotheses) + " x (" + std::to_string(interface.dimension) +
        " x " + std::to_string(interface.piece_count - 1) + " + " +
        std::to_string(interface.piece_count) + ") = " + std::to_string(interface.output_size()));
  }
  return TorchScriptModel(std::move(impl));
}

std::vector<float> TorchScriptModel::RawOutputs(const NetworkInputs& inputs) const {
  const TorchScriptInterface& c = impl_->interface;
  if (inputs.depth.size() !=
      static_cast<size_t>(c.depth_input.width_px) * c.depth_input.height_px) {
    throw InputError("TorchScriptModel: depth input of the wrong size");
  }
  torch::NoGradGuard no_grad;
  torch::Tensor out;
  try {
    out = impl_->Forward(inputs.depth.data(), inputs.inertial.data()).contiguous();
  } catch (const std::exception& e) {
    const auto* c10 = dynamic_cast<const c10::Error*>(&e);
    throw std::runtime_error(std::string("the TorchScript module's forward failed: ") +
                             (c10 ? c10->what_without_backtrace() : e.what()));
  }
  if (out.numel() != c.output_size() || out.scalar_type() != torch::kFloat32) {
    throw std::runtime_error("the TorchScript module returned " + std::to_string(out.numel()) +
                             " values, its card says " + std::to_string(c.output_size()));
  }
  return std::vector<float>(out.data_ptr<float>(), out.data_ptr<float>() + out.numel());
}

std::vector<InitialGuess> TorchScriptModel::Predict(const NetworkInputs& inputs) const {
  return DecodeNetworkOutputs(RawOutputs(inputs), impl_->interface, inputs.raw_inertial);
}

const TorchScriptInterface& TorchScriptModel::interface() const { return impl_->interface; }

}  // namespace warmstart::learning
