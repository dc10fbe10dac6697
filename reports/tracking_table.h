#pragma once

// The tracking study of flight sweeps (warmstart.flight/1 records): per scene and planner, the
// position and velocity RMSE between the desired and the flown state and the late splices, as
// means over all flights with cluster bootstrap intervals and medians; nothing is paired.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace warmstart::reports {

std::string TrackingMarkdown(const std::vector<nlohmann::json>& runs);
nlohmann::json TrackingJson(const std::vector<nlohmann::json>& runs);

}  // namespace warmstart::reports
