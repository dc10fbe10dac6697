// The warmstart.flight/1 record and the trace of a flight (the SVG top view: flight_svg.cc).
#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/json_reader.h"
#include "optimizer/config_json.h"
#include "sim/flight_record.h"
#include "worlds/world_json.h"

namespace warmstart::sim {
namespace {

nlohmann::json StateToJson(const State& s) {
  return {{"position", warmstart::ToJson(s.position)},
          {"velocity", warmstart::ToJson(s.velocity)},
          {"acceleration", warmstart::ToJson(s.acceleration)}};
}

nlohmann::json PointsToJson(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : points) out.push_back(warmstart::ToJson(p));
  return out;
}

// JSON has no infinity: non-finite numbers are written as null.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json ReplanToJson(const ReplanRecord& r) {
  return {
      {"index", r.index},
      {"sim_time_s", r.sim_time_s},
      {"start", StateToJson(r.start)},
      {"target", StateToJson(r.target.state)},
      {"target_clearance_m", Number(r.target.clearance_m)},
      {"target_shift_m", r.target.shift_m},
      {"target_clear", r.target.clear},
      {"target_is_goal", r.target.is_goal},
      {"initializer", r.initializer},
      {"init_status", r.init_status},
      {"init_message", r.init_message},
      {"candidates", r.candidates},
      {"attempts", r.attempts},
      {"iterations", r.iterations},
      {"total_iterations", r.total_iterations},
      {"evaluations", r.evaluations},
      {"init_wall_ms", r.init_wall_ms},
      {"init_cpu_ms", r.init_cpu_ms},
      {"opt_wall_ms", r.opt_wall_ms},
      {"opt_cpu_ms", r.opt_cpu_ms},
      {"total_wall_ms", r.total_wall_ms},
      {"total_cpu_ms", r.total_cpu_ms},
      {"cost", optimizer::ToJson(r.cost)},
      {"status", r.status},
      {"stop_reason", r.stop_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.stop_reason)},
      {"fell_back", r.fell_back},
      {"accepted", r.accepted},
      {"reject_reason", r.reject_reason},
      {"min_map_clearance_m", Number(r.min_map_clearance_m)},
      {"latency_s", r.latency_s},
      {"activation_s", r.activation_s},
      {"late_splice", r.late_splice},
      {"jump_position_m", r.jump_position_m},
      {"jump_velocity_mps", r.jump_velocity_mps},
      {"jump_acceleration_mps2", r.jump_acceleration_mps2},
  };
}

nlohmann::json LateSplicesToJson(const std::vector<LateSplice>& late_splices) {
  nlohmann::json late = nlohmann::json::array();
  for (const auto& l : late_splices) {
    late.push_back({{"replan_index", l.replan_index},
                    {"sim_time_s", l.sim_time_s},
                    {"latency_s", l.latency_s},
                    {"activation_s", l.activation_s},
                    {"jump_position_m", l.jump_position_m},
                    {"jump_velocity_mps", l.jump_velocity_mps}});
  }
  return late;
}

nlohmann::json TimingToJson(const TimingBreakdown& timing) {
  return {{"setup", timing.setup_ms},
          {"dynamics", timing.dynamics_ms},
          {"rendering", timing.rendering_ms},
          {"mapping", timing.mapping_ms},
          {"mapping_raycast", timing.mapping_raycast_ms},
          {"mapping_esdf", timing.mapping_esdf_ms},
          {"mapping_publish", timing.mapping_publish_ms},
          {"planning", timing.planning_ms},
          {"checks", timing.checks_ms},
          {"total", timing.total_ms}};
}

// The record's summary of the replans (SummarizeReplans).
void WriteReplanSummary(const FlightResult& r, nlohmann::json* out) {
  nlohmann::json& o = *out;
  o["replans"] = r.replans;
  o["failed_replans"] = r.failed_replans;
  o["mean_replan_time_ms"] = r.mean_replan_time_ms;
  o["median_replan_time_ms"] = r.median_replan_time_ms;
  o["mean_replan_cpu_ms"] = r.mean_replan_cpu_ms;
  o["median_replan_cpu_ms"] = r.median_replan_cpu_ms;
  o["mean_iterations"] = r.mean_iterations;
  o["median_iterations"] = r.median_iterations;
  o["mean_total_iterations"] = r.mean_total_iterations;
  o["mean_evaluations"] = r.mean_evaluations;
  o["mean_attempts"] = r.mean_attempts;
  o["retried_replans"] = r.retried_replans;
  o["stop_reasons"] = r.stop_reasons;
  o["mean_init_time_ms"] = r.mean_init_time_ms;
  o["mean_opt_time_ms"] = r.mean_opt_time_ms;
  o["opt_time_per_iteration_ms"] = Number(r.opt_time_per_iteration_ms);
  o["opt_time_per_evaluation_ms"] = Number(r.opt_time_per_evaluation_ms);
}

const char* const kWallClockKeys[] = {
    "mean_replan_time_ms",       "median_replan_time_ms",      "mean_replan_cpu_ms",
    "median_replan_cpu_ms",      "mean_init_time_ms",          "mean_opt_time_ms",
    "opt_time_per_iteration_ms", "opt_time_per_evaluation_ms", "timing_breakdown_ms"};
const char* const kReplanWallClockKeys[] = {"init_wall_ms", "init_cpu_ms",   "opt_wall_ms",
                                            "opt_cpu_ms",   "total_wall_ms", "total_cpu_ms"};

}  // namespace

nlohmann::json FlightRecordToJson(const FlightResult& r, const FlightInfo& info,
                                  const FlightConfig& config) {
  nlohmann::json log = nlohmann::json::array();
  for (const auto& replan : r.replan_log) log.push_back(ReplanToJson(replan));
  nlohmann::json out;
  out["schema"] = kFlightSchema;
  out["success"] = r.success;
  out["failure_reason"] = ToString(r.failure);
  out["message"] = r.message;
  out["flight_time_s"] = r.flight_time_s;
  out["path_length_m"] = r.path_length_m;
  out["trajectory_cost"] = r.trajectory_cost;
  out["trajectory_cost_paper_text"] = r.trajectory_cost_paper_text;
  out["cost_speed_penalty"] = r.cost_speed_penalty;
  out["cost_clearance_penalty"] = r.cost_clearance_penalty;
  out["min_clearance_m"] = Number(r.min_clearance_m);
  WriteReplanSummary(r, &out);
  out["tracking_rmse_position_m"] = r.tracking_rmse_position_m;
  out["tracking_rmse_velocity_mps"] = r.tracking_rmse_velocity_mps;
  out["late_splices"] = static_cast<int>(r.late_splices.size());
  out["late_splice_log"] = LateSplicesToJson(r.late_splices);
  out["final_position"] = warmstart::ToJson(r.final_position_m);
  out["scene"] = info.scene;
  out["world_seed"] = info.world_seed;
  out["run_seed"] = info.run_seed;
  out["planner"] = info.planner;
  out["planner_params"] = info.planner_params;
  if (!r.init_time_includes.empty()) out["init_time_includes"] = r.init_time_includes;
  out["config"] = ToJson(config);
  out["timing_breakdown_ms"] = TimingToJson(r.timing);
  out["replan_log"] = log;
  return out;
}

nlohmann::json WithoutWallClockFields(const nlohmann::json& record) {
  nlohmann::json out = record;
  for (const char* key : kWallClockKeys) out.erase(key);
  const bool fixed = out.contains("config") && out["config"].contains("flight") &&
                     out["config"]["flight"].value("latency_model", "") == "fixed";
  if (out.contains("replan_log")) {
    for (auto& replan : out["replan_log"]) {
      for (const char* key : kReplanWallClockKeys) replan.erase(key);
      if (!fixed) replan.erase("latency_s");
    }
  }
  if (!fixed && out.contains("late_splice_log")) {
    for (auto& late : out["late_splice_log"]) late.erase("latency_s");
  }
  return out;
}

std::string FlightSummary(const FlightResult& r, const FlightInfo& info) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  s << "fly " << info.scene << " with " << info.planner << ": "
    << (r.success ? "success" : std::string("FAILED (") + ToString(r.failure) + ")") << ", time "
    << r.flight_time_s << " s, length " << r.path_length_m << " m, cost " << r.trajectory_cost
    << ", replans " << r.replans << " (" << r.failed_replans << " failed, " << r.late_splices.size()
    << " late), replan " << r.mean_replan_time_ms << " ms mean, iterations " << r.mean_iterations
    << " mean, tracking rmse " << std::setprecision(3) << r.tracking_rmse_position_m << " m, wall "
    << std::setprecision(0) << r.timing.total_ms << " ms";
  if (!r.success && !r.message.empty()) s << ": " << r.message;
  return s.str();
}

nlohmann::json TraceToJson(const FlightTrace& trace, const worlds::World& world,
                           const FlightInfo& info) {
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& s : trace.samples) {
    samples.push_back({{"t_s", s.t_s},
                       {"position", warmstart::ToJson(s.position_m)},
                       {"velocity", warmstart::ToJson(s.velocity_mps)},
                       {"desired_position", warmstart::ToJson(s.desired_position_m)},
                       {"desired_velocity", warmstart::ToJson(s.desired_velocity_mps)},
                       {"yaw_rad", s.yaw_rad}});
  }
  nlohmann::json plans = nlohmann::json::array();
  for (const auto& p : trace.plans) {
    nlohmann::json guesses = nlohmann::json::array();
    for (const auto& g : p.guesses) guesses.push_back(PointsToJson(g));
    plans.push_back({{"replan_index", p.replan_index},
                     {"sim_time_s", p.sim_time_s},
                     {"origin_s", p.origin_s},
                     {"accepted", p.accepted},
                     {"trajectory", PointsToJson(p.trajectory)},
                     {"guesses", guesses}});
  }
  return {{"schema", "warmstart.flight_trace/1"},
          {"flight",
           {{"scene", info.scene},
            {"world_seed", info.world_seed},
            {"planner", info.planner},
            {"run_seed", info.run_seed}}},
          {"world", worlds::WorldToJson(world)},
          {"samples", samples},
          {"plans", plans}};
}

}  // namespace warmstart::sim
