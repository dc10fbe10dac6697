#include "sim/flight.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/random.h"
#include "mapping/occupancy_map.h"
#include "optimizer/config_json.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "sim/flight_metrics.h"
#include "sim/flight_vehicle.h"
#include "sim/plan_verdict.h"
#include "sim/reference_buffer.h"
#include "sim/replan_record.h"
#include "worlds/collision_world.h"

namespace warmstart::sim {
namespace {

// Seeds of the independent random streams of one flight.
uint64_t StreamSeed(uint64_t run_seed, uint64_t stream, uint64_t index = 0) {
  return SplitMix64(SplitMix64(run_seed ^ SplitMix64(stream)) ^ index);
}
// Streams 4 and 5 draw only when their feature is on, so that other flights are unchanged.
enum Stream : uint64_t {
  kEstimateNoise = 1,
  kDepthNoise = 2,
  kInitializer = 3,
  kGaussMarkovEstimate = 4,
  kWind = 5
};

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// The whole state of one flight while it runs.
class FlightRunner {
 public:
  FlightRunner(const worlds::World& world, const Planner& planner, const FlightConfig& config,
               uint64_t run_seed, FlightTrace* trace, const ReplanCallback& on_replan)
      : world_(world),
        planner_(planner),
        config_(config),
        run_seed_(run_seed),
        trace_(trace),
        on_replan_(on_replan),
        vehicle_(config, StreamSeed(run_seed, kEstimateNoise)),
        reference_(world.start),
        metrics_(config.quality_safe_distance_m, config.quality_obstacle_weight) {}

  FlightResult Run() {
    Stopwatch total;
    try {
      Setup();
      Loop();
    } catch (const std::exception& e) {
      End(FailureReason::kError, e.what());
    } catch (...) {
      End(FailureReason::kError, "unknown exception");
    }
    Finish();
    result_.timing.total_ms = total.ElapsedMs();
    return std::move(result_);
  }

 private:
  void Setup() {
    Stopwatch watch;
    config_.Validate();
    collision_ = std::make_unique<worlds::CollisionWorld>(world_);
    sensors::CameraConfig camera_config = config_.camera;
    camera_config.noise_seed = StreamSeed(run_seed_, kDepthNoise);
    camera_ = std::make_unique<sensors::DepthCamera>(world_, camera_config);
    mapping::MappingConfig map_config = config_.map;
    if (config_.map_render == MapRender::kStrided && map_config.pixel_stride > 1) {
      const int stride = map_config.pixel_stride;
      sensors::CameraConfig strided = camera_config;
      strided.width_px = (camera_config.width_px + stride - 1) / stride;
      strided.height_px = (camera_config.height_px + stride - 1) / stride;
      map_camera_ = std::make_unique<sensors::DepthCamera>(world_, strided);
      map_config.pixel_stride = 1;
    }
    map_ = std::make_unique<mapping::OccupancyMap>(map_config);
    map_region_ = sensors::MapTraceRegion(*map_);
    const Eigen::Vector2d to_goal = (world_.goal - world_.start).head<2>();
    yaw_setpoint_rad_ = to_goal.norm() > 1e-9 ? std::atan2(to_goal.y(), to_goal.x()) : 0.0;
    vehicle_.Reset(world_.start, yaw_setpoint_rad_, StreamSeed(run_seed_, kWind),
                   StreamSeed(run_seed_, kGaussMarkovEstimate));
    result_.timing.setup_ms = watch.ElapsedMs();
  }

  void End(FailureReason reason, std::string message) {
    if (ended_) return;
    ended_ = true;
    result_.success = reason == FailureReason::kNone;
    result_.failure = reason;
    result_.message = std::move(message);
  }

  // The true state of the vehicle.
  const QuadrotorState& Truth() const { return vehicle_.Truth(); }

  // The time the reference trajectory is read at, at sim time t (ReferenceClock): the last tick
  // at or before t; with `not_before`, the first tick at or after t (when a plan that becomes
  // available at t is first read).
  double ReferenceTime(double t, bool not_before = false) const {
    if (config_.reference_clock == ReferenceClock::kSim) return t;
    const double period = 1.0 / config_.control_rate_hz;
    const double ticks = not_before ? std::ceil(t / period - 1e-9) : std::floor(t / period + 1e-9);
    return ticks * period * (1.0 - config_.tick_drift);
  }

  // The last set-point the controller took from the reference, and when.
  struct HeldSetpoint {
    State state;
    double time_s = 0;
    bool taken = false;
  };

  void Loop() {
    const double dt = config_.dynamics_step_s;
    const double camera_period = 1.0 / config_.camera_rate_hz;
    const double control_period = 1.0 / config_.control_rate_hz;
    const double eps = 1e-9;
    double next_camera = 0, next_control = 0, next_replan = 0, next_sample = 0;
    int64_t step = 0;
    while (!ended_) {
      const double t = step * dt;
      now_s_ = t;
      vehicle_.PublishTruth(t);
      {
        Stopwatch watch;
        CheckEnd(t);
        if (!ended_ && t >= next_sample - eps) {
          SampleMetrics(t);
          next_sample += config_.sample_interval_s;
        }
        result_.timing.checks_ms += watch.ElapsedMs();
      }
      if (ended_) break;
      if (t >= next_camera - eps) {
        RenderAndMap(t);
        next_camera += camera_period;
      }
      if (t >= next_replan - eps && t >= planner_busy_until_s_ - eps) {
        RenderObservationAndReplan(t);
        next_replan = t + config_.replan_interval_s;
        if (ended_) break;
      }
      Stopwatch dynamics_watch;
      if (t >= next_control - eps) {
        TakeSetpoint(t, &held_);
        next_control += control_period;
      }
      StepVehicle(t, dt, held_);
      result_.timing.dynamics_ms += dynamics_watch.ElapsedMs();
      ++step;
    }
    result_.flight_time_s = now_s_;
  }

  // A camera frame at t into the map (and, without a separate map camera, the latest depth).
  void RenderAndMap(double t) {
    const QuadrotorState& s = Truth();
    Stopwatch watch;
    const sensors::DepthCamera& camera = map_camera_ ? *map_camera_ : *camera_;
    // The map camera's images only feed the map, so it traces only what the map reads.
    DepthImage frame = camera.Render(s.Pose(), t, map_camera_ ? &map_region_ : nullptr);
    result_.timing.rendering_ms += watch.ElapsedMs();
    Stopwatch map_watch;
    const mapping::IntegrationStats stats =
        map_->Integrate(frame, s.Pose() * camera.config().T_body_camera);
    result_.timing.mapping_ms += map_watch.ElapsedMs();
    result_.timing.mapping_raycast_ms += stats.raycast_ms;
    result_.timing.mapping_esdf_ms += stats.esdf_ms;
    result_.timing.mapping_publish_ms += stats.publish_ms;
    if (!map_camera_) {
      latest_depth_ = std::move(frame);
      have_depth_ = true;
    }
  }

  void RenderObservationAndReplan(double t) {
    if (map_camera_ && (planner_.ReadsDepth() || on_replan_)) {
      // The Observation's full-resolution image, at t_x, for whoever reads it.
      Stopwatch watch;
      latest_depth_ = camera_->Render(Truth().Pose(), t);
      have_depth_ = true;
      result_.timing.rendering_ms += watch.ElapsedMs();
    }
    Stopwatch watch;
    Replan(t);
    result_.timing.planning_ms += watch.ElapsedMs();
  }

  void TakeSetpoint(double t, HeldSetpoint* held) {
    const double t_ref = ReferenceTime(t);
    const Eigen::Vector3d previous_position = held->state.position;
    const bool had_setpoint = held->taken;
    held->state = reference_.At(t_ref);
    held->time_s = t;
    held->taken = true;
    if (config_.yaw_mode == YawMode::kVelocity) {
      const Eigen::Vector2d v_h = held->state.velocity.head<2>();
      if (v_h.norm() > config_.yaw_hold_speed_mps) {
        yaw_setpoint_rad_ = std::atan2(v_h.y(), v_h.x());
      }
    } else if (had_setpoint) {
      const Eigen::Vector2d step = (held->state.position - previous_position).head<2>();
      if (step.norm() > config_.yaw_hold_speed_mps / config_.control_rate_hz) {
        yaw_setpoint_rad_ = std::atan2(step.y(), step.x());
      }
    }
    reference_.Prune(t_ref);
  }

  // One dynamics step of dt. Between set-points the controller extrapolates the last one with
  // its own derivatives.
  void StepVehicle(double t, double dt, const HeldSetpoint& held) {
    const double age = config_.setpoint_hold == SetpointHold::kZeroOrder ? 0.0 : t - held.time_s;
    Setpoint setpoint;
    setpoint.position_m = held.state.position + age * held.state.velocity +
                          0.5 * age * age * held.state.acceleration;
    setpoint.velocity_mps = held.state.velocity + age * held.state.acceleration;
    setpoint.acceleration_mps2 = held.state.acceleration;
    setpoint.yaw_rad = yaw_setpoint_rad_;
    vehicle_.Step(t, dt, setpoint);
  }

  void CheckEnd(double t) {
    const Eigen::Vector3d& p = Truth().position_m;
    const double radius = config_.vehicle_radius_m;
    // Exact clearance as a prefilter; FCL decides when the sphere is near an obstacle.
    const double clearance = collision_->Clearance(p);
    if (p.z() < radius) {
      End(FailureReason::kCollision, "hit the ground at t = " + std::to_string(t));
      return;
    }
    if (clearance < radius + 0.05 && collision_->SphereCollides(p, radius)) {
      std::ostringstream msg;
      msg << "collision at t = " << t << " s, position (" << p.x() << ", " << p.y() << ", " << p.z()
          << ")";
      End(FailureReason::kCollision, msg.str());
      return;
    }
    if ((p - world_.goal).head<2>().norm() <= config_.goal_tolerance_m) {
      End(FailureReason::kNone, "");
      return;
    }
    if (t >= config_.timeout_s) {
      End(FailureReason::kTimeout, "no goal after " + std::to_string(config_.timeout_s) + " s");
    }
  }

  void SampleMetrics(double t) {
    const QuadrotorState& s = Truth();
    const State desired = reference_.At(ReferenceTime(t));
    const double v_max = planner_.optimizer().config().cost.max_speed_mps;
    const double clearance = collision_->Clearance(s.position_m);
    metrics_.Add(t, s.position_m, s.velocity_mps, clearance, v_max);
    SampleTracking(t, s, desired);
    if (trace_) {
      FlightTrace::Sample sample;
      sample.t_s = t;
      sample.position_m = s.position_m;
      sample.velocity_mps = s.velocity_mps;
      sample.desired_position_m = desired.position;
      sample.desired_velocity_mps = desired.velocity;
      sample.yaw_rad = s.Yaw();
      trace_->samples.push_back(sample);
    }
  }

  // The tracking error: the truth against the reference now, in 3-D; or what the reference node
  // records: its latest estimate against the set-point being sent, in x and y.
  void SampleTracking(double t, const QuadrotorState& s, const State& desired) {
    if (config_.tracking_metric == TrackingMetric::kTruth) {
      metrics_.AddTracking((desired.position - s.position_m).squaredNorm(),
                           (desired.velocity - s.velocity_mps).squaredNorm());
      return;
    }
    if (!held_.taken) return;
    Eigen::Vector3d position, velocity;
    vehicle_.NodeEstimate(t, &position, &velocity);
    metrics_.AddTracking((held_.state.position - position).head<2>().squaredNorm(),
                         (held_.state.velocity - velocity).head<2>().squaredNorm());
  }

  double Latency(const PlanResult& plan) const {
    if (config_.latency_model == LatencyModel::kFixed) return config_.fixed_latency_s;
    const double ms =
        config_.latency_clock == LatencyClock::kCpu ? plan.total_cpu_ms : plan.total_wall_ms;
    return ms * 1e-3 * config_.latency_scale + config_.injected_delay_s;
  }

  // One replanning cycle at sim time t_x, for the plan that takes over at t_x + foresight.
  void Replan(double t_x) {
    ReplanRecord record;
    record.index = static_cast<int>(result_.replan_log.size());
    record.sim_time_s = t_x;
    record.initializer = planner_.name();
    const double t_start = ReferenceTime(t_x) + config_.foresight_s;
    const std::shared_ptr<const mapping::EsdfSnapshot> snapshot = map_->Snapshot();
    const Observation obs = Observe(t_start, *snapshot, &record);
    const PlanResult plan = PlanFrom(obs);
    RecordPlanResult(plan, &record);
    record.latency_s = Latency(plan);
    JudgeOnMap(plan, *snapshot, &record);
    // The planner is busy until its result is available; the next replan waits for it.
    planner_busy_until_s_ = t_x + record.latency_s;
    if (record.accepted) {
      Splice(plan, t_x, t_start, &record);
    } else {
      ++consecutive_failures_;
      ++result_.failed_replans;
    }
    if (trace_) {
      trace_->plans.push_back(
          TracedPlan(obs, plan, record, t_x, t_start, config_.sample_interval_s));
    }
    result_.replan_log.push_back(std::move(record));
    if (consecutive_failures_ >= config_.planner_failure_limit) {
      End(FailureReason::kPlannerFailure, std::to_string(consecutive_failures_) +
                                              " consecutive failed replans (last: " +
                                              result_.replan_log.back().reject_reason + ")");
    }
  }

  // What the planner sees: the reference state at t_start, a local target on the map, the
  // latest depth image, the estimated pose and the previous plan. Sets record->start, ->target.
  Observation Observe(double t_start, const mapping::EsdfSnapshot& snapshot,
                      ReplanRecord* record) {
    record->start = reference_.At(t_start);
    if (config_.start_acceleration == StartAcceleration::kZero) {
      record->start.acceleration.setZero();
    }
    Eigen::Vector3d position, velocity;
    vehicle_.NodeEstimate(now_s_, &position, &velocity);
    const Eigen::Matrix3d R = Truth().attitude.toRotationMatrix();
    const double altitude = config_.dimension == 2 ? record->start.position.z() : world_.goal.z();
    const double v_max = planner_.optimizer().config().cost.max_speed_mps;
    record->target =
        SelectLocalTarget(position, world_.goal, altitude, v_max, snapshot, config_.local_target);

    Observation obs;
    obs.depth = have_depth_ ? &latest_depth_ : nullptr;
    obs.T_world_body.linear() = R;
    obs.T_world_body.translation() = position;
    obs.body_velocity = R.transpose() * velocity;
    obs.start = record->start;
    obs.target = record->target.state;
    obs.map = &snapshot;
    obs.previous = previous_.get();
    obs.previous_time_at_start_s = previous_ ? t_start - previous_origin_s_ : 0.0;
    obs.piece_count = config_.piece_count;
    obs.dimension = config_.dimension;
    ApplyOptimizerSettings(planner_.optimizer().config(), &obs);
    obs.seed = StreamSeed(run_seed_, kInitializer, static_cast<uint64_t>(record->index));
    return obs;
  }

  PlanResult PlanFrom(const Observation& obs) {
    const Deadline deadline =
        config_.init_budget_ms > 0 ? Deadline::InMs(config_.init_budget_ms) : Deadline::Never();
    PlanResult plan = planner_.Plan(obs, deadline);
    if (on_replan_) on_replan_(obs, plan);
    return plan;
  }

  // The acceptance check on the map the plan was made on.
  void JudgeOnMap(const PlanResult& plan, const mapping::EsdfSnapshot& snapshot,
                  ReplanRecord* record) const {
    const PlanVerdict verdict = JudgePlan(plan, snapshot, config_);
    record->reject_reason = verdict.reject_reason;
    record->min_map_clearance_m = verdict.min_map_clearance_m;
    record->accepted = verdict.accepted();
  }

  // An accepted plan joins the reference when it becomes available (t_x + latency).
  void Splice(const PlanResult& plan, double t_x, double t_start, ReplanRecord* record) {
    auto trajectory = std::make_shared<const Trajectory>(plan.trajectory);
    const SpliceOutcome splice = reference_.SpliceWhenAvailable(
        trajectory, t_start, ReferenceTime(t_x + record->latency_s, /*not_before=*/true),
        record->index);
    record->activation_s = splice.activation_s;
    record->late_splice = splice.late;
    record->jump_position_m = splice.jump_position_m.norm();
    record->jump_velocity_mps = splice.jump_velocity_mps.norm();
    record->jump_acceleration_mps2 = splice.jump_acceleration_mps2.norm();
    if (splice.late) {
      LateSplice late;
      late.replan_index = record->index;
      late.sim_time_s = t_x;
      late.latency_s = record->latency_s;
      late.activation_s = splice.activation_s;
      late.jump_position_m = record->jump_position_m;
      late.jump_velocity_mps = record->jump_velocity_mps;
      result_.late_splices.push_back(late);
    }
    previous_ = trajectory;
    previous_origin_s_ = t_start;
    consecutive_failures_ = 0;
  }

  void Finish() {
    result_.final_position_m = Truth().position_m;
    metrics_.WriteTo(&result_);
    SummarizeReplans(&result_);
    if (!ended_) End(FailureReason::kError, "flight loop ended without an outcome");
  }

  const worlds::World& world_;
  const Planner& planner_;
  const FlightConfig& config_;
  uint64_t run_seed_;
  FlightTrace* trace_;
  const ReplanCallback& on_replan_;

  FlightVehicle vehicle_;
  HeldSetpoint held_;
  ReferenceBuffer reference_;
  std::unique_ptr<worlds::CollisionWorld> collision_;
  std::unique_ptr<sensors::DepthCamera> camera_;
  std::unique_ptr<sensors::DepthCamera> map_camera_;  // MapRender::kStrided only
  sensors::TraceRegion map_region_;                   // what the map reads of its images
  std::unique_ptr<mapping::OccupancyMap> map_;
  DepthImage latest_depth_;
  bool have_depth_ = false;
  double yaw_setpoint_rad_ = 0;
  double now_s_ = 0;
  double planner_busy_until_s_ = 0;
  std::shared_ptr<const Trajectory> previous_;
  double previous_origin_s_ = 0;
  int consecutive_failures_ = 0;
  bool ended_ = false;

  FlightMetrics metrics_;
  FlightResult result_;
};

}  // namespace

const char* ToString(FailureReason reason) {
  static const EnumNames<FailureReason> names = {
      {FailureReason::kNone, ""},
      {FailureReason::kCollision, "collision"},
      {FailureReason::kTimeout, "timeout"},
      {FailureReason::kPlannerFailure, "planner_failure"},
      {FailureReason::kError, "error"}};
  return names.Name(reason);
}

FlightResult RunFlight(const worlds::World& world, const Planner& planner,
                       const FlightConfig& config, uint64_t run_seed, FlightTrace* trace,
                       const ReplanCallback& on_replan) {
  return FlightRunner(world, planner, config, run_seed, trace, on_replan).Run();
}

Planner MakeFlightPlanner(const InitializerRegistry& registry, const std::string& initializer,
                          const nlohmann::json& params, const FlightConfig& config,
                          const std::string& source, const std::string& params_path) {
  return Planner(initializer, registry.Make(initializer, params, source, params_path),
                 optimizer::MincoOptimizer(config.optimizer),
                 registry.Info(initializer).optimize_candidates, config.retry);
}

FlightResult Fly(const worlds::World& world, const InitializerRegistry& registry,
                 const FlightInfo& info, const FlightConfig& config, FlightTrace* trace,
                 const ReplanCallback& on_replan) {
  const Planner planner = MakeFlightPlanner(registry, info.planner, info.planner_params, config);
  FlightResult result = RunFlight(world, planner, config, info.run_seed, trace, on_replan);
  result.init_time_includes = registry.Info(info.planner).time_includes;
  return result;
}

}  // namespace warmstart::sim
