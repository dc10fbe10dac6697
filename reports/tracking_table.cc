#include "reports/tracking_table.h"

#include <map>
#include <sstream>

#include "reports/number_format.h"
#include "reports/planning_table.h"
#include "reports/run_records.h"
#include "reports/statistics.h"

namespace warmstart::reports {
namespace {

// The flights' cluster labels.
ClusterLabels ClustersOf(const std::vector<const nlohmann::json*>& flights) {
  ClusterLabels out;
  for (const auto* r : flights) out.push_back(FlightCluster(*r));
  return out;
}

}  // namespace

nlohmann::json TrackingJson(const std::vector<nlohmann::json>& runs) {
  std::vector<std::string> scenes, planners;
  std::map<std::pair<std::string, std::string>, std::vector<const nlohmann::json*>> groups;
  for (const auto& r : runs) {
    AddOnce(&scenes, r.value("scene", "?"));
    AddOnce(&planners, r.value("planner", "?"));
    groups[{r.value("scene", "?"), r.value("planner", "?")}].push_back(&r);
  }
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& s : scenes) {
    for (const auto& p : planners) {
      auto it = groups.find({s, p});
      if (it == groups.end()) continue;
      const auto position = SummariseFlights(it->second, "tracking_rmse_position_m");
      const auto velocity = SummariseFlights(it->second, "tracking_rmse_velocity_mps");
      const auto late = SummariseFlights(it->second, "late_splices");
      int successes = 0;
      for (const auto* r : it->second) successes += r->value("success", false) ? 1 : 0;
      cells.push_back(
          {{"scene", s},
           {"planner", p},
           {"flights", it->second.size()},
           {"clusters", CountClusters(ClustersOf(it->second))},
           {"successes", successes},
           {"tracking_rmse_position_m", JsonNumber(position.mean_all)},
           {"tracking_rmse_velocity_mps", JsonNumber(velocity.mean_all)},
           {"late_splices", JsonNumber(late.mean_all)},
           {"tracking_rmse_position_m_median", JsonNumber(position.median_all)},
           {"tracking_rmse_velocity_mps_median", JsonNumber(velocity.median_all)},
           {"late_splices_median", JsonNumber(late.median_all)},
           {"tracking_rmse_position_m_bootstrap95",
            {JsonNumber(position.bootstrap_all.low), JsonNumber(position.bootstrap_all.high)}},
           {"tracking_rmse_velocity_mps_bootstrap95",
            {JsonNumber(velocity.bootstrap_all.low), JsonNumber(velocity.bootstrap_all.high)}},
           {"late_splices_bootstrap95",
            {JsonNumber(late.bootstrap_all.low), JsonNumber(late.bootstrap_all.high)}}});
    }
  }
  return {{"schema", "warmstart.report/1"}, {"table", "tracking"}, {"cells", cells}};
}

std::string TrackingMarkdown(const std::vector<nlohmann::json>& runs) {
  const nlohmann::json j = TrackingJson(runs);
  std::ostringstream out;
  out << "| Scene | Planner | Flights (clusters) | Success | Position RMSE (m) | Velocity RMSE "
         "(m/s) | Late splices |\n|---|---|---:|---:|---:|---:|---:|\n";
  auto num = [](const nlohmann::json& v, int digits) {
    return v.is_number() ? Fixed(v.get<double>(), digits) : std::string("-");
  };
  auto cell = [&](const nlohmann::json& c, const std::string& key, int digits) {
    return num(c[key], digits) + " [" + num(c[key + "_bootstrap95"][0], digits) + ", " +
           num(c[key + "_bootstrap95"][1], digits) + "] (med " + num(c[key + "_median"], digits) +
           ")";
  };
  for (const auto& c : j["cells"]) {
    out << "| " << c["scene"].get<std::string>() << " | " << c["planner"].get<std::string>()
        << " | " << c["flights"] << " (" << c["clusters"] << ") | " << c["successes"] << " | "
        << cell(c, "tracking_rmse_position_m", 3) << " | "
        << cell(c, "tracking_rmse_velocity_mps", 3) << " | " << cell(c, "late_splices", 1)
        << " |\n";
  }
  out << "\nMeans over all flights of each flight's RMSE (desired vs actual, every 0.1 s), with "
         "cluster bootstrap 95% intervals (a cluster: the flights of one world seed, all its run "
         "seeds) and medians; nothing is paired.\n";
  return out.str();
}

}  // namespace warmstart::reports
