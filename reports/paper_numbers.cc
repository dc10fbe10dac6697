#include "reports/paper_numbers.h"

namespace warmstart::reports {

const std::vector<PaperPlanningScene>& PaperPlanningScenes() {
  // Table "planning_results": success, cost, replanning time (s), iterations; Baseline, NEO.
  static const std::vector<PaperPlanningScene> scenes = {
      {"poles", 0.9, 0.9, 39.1, 36.8, 0.179, 0.119, 10.6, 8.46},
      {"forest", 0.75, 0.8, 35.9, 37.2, 0.169, 0.132, 10.1, 8.25},
      {"bricks", 0.6, 0.65, 35.6, 37.1, 0.201, 0.143, 9.81, 8.12},
      {"random-4", 0.95, 0.95, 38.2, 39.0, 0.137, 0.0923, 11.3, 9.01},
      {"random-5", 1.0, 0.9, 38.7, 39.1, 0.119, 0.0893, 11.5, 8.86},
      {"random-6", 0.9, 0.85, 37.9, 38.2, 0.157, 0.117, 11.5, 9.29},
      {"random-7", 0.65, 0.85, 37.8, 37.4, 0.191, 0.144, 10.2, 8.04},
      {"random-8", 0.95, 0.8, 38.1, 39.0, 0.202, 0.171, 10.2, 8.4},
      {"random-9", 0.95, 0.95, 38.2, 39.0, 0.163, 0.12, 9.81, 7.55},
  };
  return scenes;
}

const std::vector<PaperTrackingScene>& PaperTrackingScenes() {
  // Table "tracking_err": position (m) and velocity (m/s) RMSE, dTf = 0 s, then dTf = 1 s.
  static const std::vector<PaperTrackingScene> scenes = {
      {"poles", 0.23, 0.21, 0.13, 0.08},
      {"forest", 0.28, 0.26, 0.16, 0.12},
      {"bricks", 0.21, 0.19, 0.10, 0.07},
  };
  return scenes;
}

const PaperPlanningScene* FindPaperPlanningScene(const std::string& scene) {
  for (const auto& s : PaperPlanningScenes()) {
    if (s.scene == scene) return &s;
  }
  return nullptr;
}

const PaperTrackingScene* FindPaperTrackingScene(const std::string& scene) {
  for (const auto& s : PaperTrackingScenes()) {
    if (s.scene == scene) return &s;
  }
  return nullptr;
}

}  // namespace warmstart::reports
