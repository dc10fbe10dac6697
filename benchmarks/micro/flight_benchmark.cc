// Wall time of whole flights and of the vehicle alone, per vehicle model: poles seed 1 with the
// uniform initializer (fixed latency, so both vehicles fly the same replanning schedule), and
// 10 s of hover-and-track of the plant with its controller. Run pinned, e.g.
//   taskset -c 1 build/benchmarks/micro/flight_benchmark --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "apps/builtin_initializers.h"
#include "planning/registry.h"
#include "sim/flight.h"
#include "sim/iris_plant.h"
#include "sim/px4_cascade.h"
#include "worlds/scene_generator.h"

namespace {

using namespace warmstart;

sim::FlightConfig ConfigFor(const std::string& overrides) {
  sim::FlightConfig config;
  sim::ApplyOverrides({"flight.latency_model=fixed", overrides}, &config);
  return config;
}

void FlyPoles(benchmark::State& state, const std::string& overrides) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  const worlds::World world = worlds::GenerateScene("poles", 1);
  const sim::FlightConfig config = ConfigFor(overrides);
  sim::FlightInfo info;
  info.scene = "poles";
  info.world_seed = 1;
  info.planner = "uniform";
  double sim_s = 0;
  for (auto _ : state) {
    const sim::FlightResult r = sim::Fly(world, registry, info, config);
    if (!r.success) state.SkipWithError(("flight failed: " + r.message).c_str());
    sim_s = r.flight_time_s;
    benchmark::DoNotOptimize(r.trajectory_cost);
  }
  state.counters["flight_s"] = sim_s;
}
BENCHMARK_CAPTURE(FlyPoles, ideal, std::string("vehicle.model=ideal"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FlyPoles, px4_iris, std::string("vehicle.model=px4-iris"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FlyPoles, paper_faithful, std::string("flight.profile=paper-faithful"))
    ->Unit(benchmark::kMillisecond);

constexpr double kDt = 0.002;
constexpr int kSteps = 5000;  // 10 s

sim::ControllerInput InputOf(const sim::QuadrotorState& s) {
  sim::ControllerInput in;
  in.position_m = s.position_m;
  in.velocity_mps = s.velocity_mps;
  in.attitude = s.attitude.toRotationMatrix();
  in.angular_velocity_radps = s.angular_velocity_radps;
  return in;
}

sim::Setpoint MovingSetpoint(int step) {
  sim::Setpoint sp;
  sp.position_m = Eigen::Vector3d(step * kDt, 0, 2);
  sp.velocity_mps = Eigen::Vector3d(1, 0, 0);
  return sp;
}

void IdealVehicle10s(benchmark::State& state) {
  const sim::FlightConfig config;
  for (auto _ : state) {
    sim::Quadrotor vehicle(config.vehicle);
    sim::TrackingController controller(config.controller, config.vehicle);
    vehicle.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
    for (int i = 0; i < kSteps; ++i) {
      vehicle.Step(controller.Compute(MovingSetpoint(i), InputOf(vehicle.state())), kDt);
    }
    benchmark::DoNotOptimize(vehicle.state().position_m);
  }
}
BENCHMARK(IdealVehicle10s)->Unit(benchmark::kMicrosecond);

void Px4IrisVehicle10s(benchmark::State& state) {
  const sim::FlightConfig config;
  for (auto _ : state) {
    sim::IrisPlant plant(config.iris, config.vehicle.gravity_mps2);
    plant.ResetHover(Eigen::Vector3d(0, 0, 2), 0);
    sim::Px4Cascade cascade(config.px4, plant.HoverOutput(), config.vehicle.gravity_mps2, kDt);
    for (int i = 0; i < kSteps; ++i) {
      plant.Step(cascade.StepPosition(i * kDt, MovingSetpoint(i), InputOf(plant.state())), kDt);
    }
    benchmark::DoNotOptimize(plant.state().position_m);
  }
}
BENCHMARK(Px4IrisVehicle10s)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
