#pragma once

// Reading optimizer overrides from JSON and writing configs, cost terms and solve stats as JSON.

#include <nlohmann/json.hpp>

#include "common/json_reader.h"
#include "optimizer/optimizer.h"

namespace warmstart::optimizer {

// Reads optimizer overrides (a flat object; every key optional, unknown keys are errors) on top
// of `base`. Keys are the field names of CostConfig, SolverConfig and TimeMap
// (min_piece_duration_s, max_piece_duration_s) and optimize_durations.
OptimizerConfig OptimizerConfigFromJson(JsonObjectReader reader, const OptimizerConfig& base);
// The resolved configuration, every key present, in the same form.
nlohmann::json ToJson(const OptimizerConfig& config);
nlohmann::json ToJson(const CostTerms& terms);
nlohmann::json ToJson(const SolveStats& stats);

}  // namespace warmstart::optimizer
