#pragma once

// A network written by Python's `torch.jit.save` and described by its model card's
// `torchscript` section (learning/model_interface.h): what the `neural` initializers run when
// the card beside their model_path has one. In warmstart_learning_torch; no torch types here.

#include <memory>
#include <string>
#include <vector>

#include "common/initial_guess.h"
#include "learning/model_interface.h"

namespace warmstart::learning {

class TorchScriptModel {
 public:
  // Loads `module_path` (torch::jit::load) and checks it against `card_path`'s interface with
  // one forward pass on a blank input: a module that does not load, has no forward(depth,
  // inertial) or returns another number of values than the card's output layout is an
  // InputError naming the file (and, for the layout, the card and its key).
  static TorchScriptModel Load(const std::string& module_path, const std::string& card_path,
                               const TorchScriptInterface& interface);

  // The module's raw outputs for one encoded input (interface().output_size() values).
  // Thread-safe (the module is only read).
  std::vector<float> RawOutputs(const NetworkInputs& inputs) const;
  // Decoded: the k hypotheses in the planning body frame.
  std::vector<InitialGuess> Predict(const NetworkInputs& inputs) const;

  const TorchScriptInterface& interface() const;

 private:
  struct Impl;
  explicit TorchScriptModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace warmstart::learning
