// The reference node's habits (flight.* options) and the paper-faithful profile in whole flights.
#include <gtest/gtest.h>

#include "apps/builtin_initializers.h"
#include "planning/registry.h"
#include "sim/flight.h"
#include "sim/flight_record.h"
#include "worlds/scene_generator.h"

namespace warmstart::sim {
namespace {

class FlightHabitsTest : public ::testing::Test {
 protected:
  FlightHabitsTest() { RegisterBuiltinInitializers(&registry_); }
  FlightResult FlyWith(const std::vector<std::string>& overrides, uint64_t run_seed = 7) {
    FlightConfig config;
    ApplyOverrides({"map.pixel_stride=4", "flight.latency_model=fixed"}, &config);
    ApplyOverrides(overrides, &config);
    FlightInfo info;
    info.scene = "poles";
    info.world_seed = 1;
    info.run_seed = run_seed;
    info.planner = "uniform";
    return Fly(poles_, registry_, info, config);
  }
  static nlohmann::json Record(const FlightResult& r) {
    FlightInfo info;
    return WithoutWallClockFields(FlightRecordToJson(r, info, FlightConfig{}));
  }
  InitializerRegistry registry_;
  const worlds::World poles_ = worlds::GenerateScene("poles", 1);
};

double MaxAccelerationJump(const FlightResult& r) {
  double jump = 0;
  for (const auto& replan : r.replan_log) jump = std::max(jump, replan.jump_acceleration_mps2);
  return jump;
}

TEST_F(FlightHabitsTest, ZeroStartAccelerationBreaksTheC2Splice) {
  const FlightResult c2 = FlyWith({});
  const FlightResult zero = FlyWith({"flight.start_acceleration=zero"});
  ASSERT_TRUE(c2.success) << c2.message;
  ASSERT_TRUE(zero.success) << zero.message;
  EXPECT_LT(MaxAccelerationJump(c2), 1e-6);
  EXPECT_GT(MaxAccelerationJump(zero), 0.05);
}

TEST_F(FlightHabitsTest, LostTicksSlowTheReferenceDown) {
  const FlightResult on_time = FlyWith({"flight.reference_clock=ticks"});
  const FlightResult drifting = FlyWith({"flight.reference_clock=ticks", "flight.tick_drift=0.2"});
  ASSERT_TRUE(on_time.success) << on_time.message;
  ASSERT_TRUE(drifting.success) << drifting.message;
  EXPECT_GT(drifting.flight_time_s, 1.1 * on_time.flight_time_s);
}

TEST_F(FlightHabitsTest, NodeMetricSeesTheEstimatorsErrors) {
  const FlightResult truth = FlyWith({"flight.estimate_model=gauss-markov"});
  const FlightResult node = FlyWith({"flight.estimate_model=gauss-markov",
                                     "flight.tracking_metric=node",
                                     "flight.gm_position_sigma_m=0.2"});
  ASSERT_TRUE(truth.success) << truth.message;
  // A 0.2 m position error per axis (x and y) dominates what the node records.
  EXPECT_GT(node.tracking_rmse_position_m, 0.2);
  EXPECT_LT(truth.tracking_rmse_position_m, 0.1);
}

TEST_F(FlightHabitsTest, PaperFaithfulFlightsAreDeterministicBySeed) {
  const FlightResult a = FlyWith({"flight.profile=paper-faithful"}, 3);
  const FlightResult b = FlyWith({"flight.profile=paper-faithful"}, 3);
  const FlightResult c = FlyWith({"flight.profile=paper-faithful"}, 4);
  EXPECT_TRUE(a.success) << a.message;
  EXPECT_EQ(Record(a), Record(b));
  // Another run seed draws other estimator errors.
  EXPECT_NE(a.tracking_rmse_position_m, c.tracking_rmse_position_m);
}

}  // namespace
}  // namespace warmstart::sim
