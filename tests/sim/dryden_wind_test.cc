#include "sim/dryden_wind.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/config_archive.h"
#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::sim {
namespace {

using testing::ErrorOf;
using ::testing::HasSubstr;

WindConfig Turbulent(TurbulenceLevel level) {
  WindConfig config;
  config.enabled = true;
  config.mean_speed_mps = 3.0;
  config.direction_deg = 90.0;  // toward +y: u along +y, v along -x, w along +z
  config.turbulence = level;
  config.altitude_m = 2.0;
  return config;
}

// Gust components along the axes of Turbulent(): u, v, w.
struct Recording {
  std::vector<double> u, v, w;
};

Recording Record(const WindConfig& config, uint64_t seed, double dt_s, double airspeed_mps,
                 int steps) {
  DrydenWind wind(config, seed);
  Recording r;
  for (int i = 0; i < steps; ++i) {
    wind.Step(dt_s, airspeed_mps);
    const Eigen::Vector3d& g = wind.gust_mps();
    r.u.push_back(g.y());
    r.v.push_back(-g.x());
    r.w.push_back(g.z());
  }
  return r;
}

// About the known mean, zero, so that a biased gust fails too.
double Rms(const std::vector<double>& x) {
  double sum = 0;
  for (double xi : x) sum += xi * xi;
  return std::sqrt(sum / x.size());
}

double Autocorrelation(const std::vector<double>& x, size_t lag) {
  double lagged = 0;
  for (size_t i = 0; i + lag < x.size(); ++i) lagged += x[i] * x[i + lag];
  const double rms = Rms(x);
  return lagged / (x.size() - lag) / (rms * rms);
}

// The Dryden autocorrelations at distance x flown: first order (u), second order (v, w).
double FirstOrderCorrelation(double x_m, double length_m) { return std::exp(-x_m / length_m); }
double SecondOrderCorrelation(double x_m, double length_m) {
  return (1.0 - x_m / (2.0 * length_m)) * std::exp(-x_m / length_m);
}

// 10 m/s at 2 m: L_u / V = 2.3 s and L_w / V = 0.30 s, so 2000 s is ~870 correlation times of u
// (the rms then has a relative spread of ~2.4%, the autocorrelation at one L / V ~0.03).
constexpr double kDtS = 0.002;
constexpr double kAirspeedMps = 10.0;
constexpr int kSteps = 1000000;

const Recording& FineRecording() {
  static const Recording recording =
      Record(Turbulent(TurbulenceLevel::kLight), 7, kDtS, kAirspeedMps, kSteps);
  return recording;
}

TEST(DrydenScalesTest, MatchTheStandardAtOneHundredFeet) {
  // h = 100 ft: 0.177 + 0.000823 h = 0.2593; moderate: W20 = 30 kt, sigma_w = 3 kt.
  const DrydenScales s = LowAltitudeDrydenScales(30.48, TurbulenceLevel::kModerate);
  EXPECT_NEAR(s.sigma_w_mps, 1.543333, 1e-6);
  EXPECT_NEAR(s.sigma_u_mps, 2.648127, 1e-6);  // sigma_w / 0.2593^0.4
  EXPECT_NEAR(s.sigma_v_mps, 2.648127, 1e-6);
  EXPECT_NEAR(s.length_w_m, 30.48, 1e-9);     // h
  EXPECT_NEAR(s.length_u_m, 153.9756, 1e-4);  // 100 ft / 0.2593^1.2
  EXPECT_NEAR(s.length_v_m, 153.9756, 1e-4);
}

TEST(DrydenScalesTest, AtOneThousandFeetAllComponentsAgree) {
  const DrydenScales s = LowAltitudeDrydenScales(kDrydenMaxAltitudeM, TurbulenceLevel::kLight);
  EXPECT_NEAR(s.sigma_u_mps, s.sigma_w_mps, 1e-12);
  EXPECT_NEAR(s.length_u_m, 304.8, 1e-9);
  EXPECT_NEAR(s.length_w_m, 304.8, 1e-9);
}

TEST(DrydenScalesTest, BelowTenFeetTheTenFootValuesHold) {
  const DrydenScales ten_ft = LowAltitudeDrydenScales(3.048, TurbulenceLevel::kLight);
  EXPECT_NEAR(ten_ft.sigma_u_mps, 1.514765, 1e-6);
  EXPECT_NEAR(ten_ft.length_u_m, 23.0548, 1e-4);
  EXPECT_NEAR(ten_ft.length_w_m, 3.048, 1e-9);
  for (double altitude_m : {2.0, 0.5}) {
    const DrydenScales s = LowAltitudeDrydenScales(altitude_m, TurbulenceLevel::kLight);
    EXPECT_DOUBLE_EQ(s.sigma_u_mps, ten_ft.sigma_u_mps) << altitude_m;
    EXPECT_DOUBLE_EQ(s.length_u_m, ten_ft.length_u_m) << altitude_m;
    EXPECT_DOUBLE_EQ(s.length_w_m, ten_ft.length_w_m) << altitude_m;
  }
}

TEST(DrydenScalesTest, IntensitiesScaleWithTheLevelAndLengthsDoNot) {
  const DrydenScales none = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kNone);
  const DrydenScales light = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kLight);
  const DrydenScales moderate = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kModerate);
  const DrydenScales severe = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kSevere);
  EXPECT_EQ(none.sigma_u_mps, 0.0);
  EXPECT_EQ(none.sigma_w_mps, 0.0);
  EXPECT_NEAR(light.sigma_w_mps, 0.1 * 15 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(moderate.sigma_u_mps, 2 * light.sigma_u_mps, 1e-12);
  EXPECT_NEAR(moderate.sigma_w_mps, 2 * light.sigma_w_mps, 1e-12);
  EXPECT_NEAR(severe.sigma_v_mps, 3 * light.sigma_v_mps, 1e-12);
  EXPECT_EQ(moderate.length_u_m, light.length_u_m);
  EXPECT_EQ(severe.length_w_m, light.length_w_m);
}

TEST(DrydenWindTest, DisabledReturnsExactlyZero) {
  WindConfig config = Turbulent(TurbulenceLevel::kSevere);
  config.enabled = false;
  config.mean_speed_mps = 5.0;
  DrydenWind wind(config, 1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(wind.Step(kDtS, 5.0), Eigen::Vector3d::Zero());
    EXPECT_EQ(wind.gust_mps(), Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(MeanWindMps(config), Eigen::Vector3d::Zero());
}

TEST(DrydenWindTest, NoTurbulenceReturnsExactlyTheMeanWind) {
  WindConfig config;
  config.enabled = true;
  config.turbulence = TurbulenceLevel::kNone;
  config.mean_speed_mps = 5.0;
  config.direction_deg = 0.0;
  DrydenWind along_x(config, 1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(along_x.Step(kDtS, 3.0), Eigen::Vector3d(5.0, 0.0, 0.0));
    EXPECT_EQ(along_x.gust_mps(), Eigen::Vector3d::Zero());
  }

  // Toward 135 deg counterclockwise from +x: back and to the left.
  config.mean_speed_mps = 3.0 * std::sqrt(2.0);
  config.direction_deg = 135.0;
  DrydenWind diagonal(config, 1);
  const Eigen::Vector3d first = diagonal.Step(kDtS, 3.0);
  EXPECT_LT((first - Eigen::Vector3d(-3.0, 3.0, 0.0)).norm(), 1e-12);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(diagonal.Step(kDtS, 3.0), first);
}

TEST(DrydenWindTest, WindIsTheMeanPlusTheGust) {
  const WindConfig config = Turbulent(TurbulenceLevel::kLight);
  DrydenWind wind(config, 3);
  const Eigen::Vector3d mean(0.0, 3.0, 0.0);
  EXPECT_LT((wind.mean_mps() - mean).norm(), 1e-12);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d w = wind.Step(kDtS, kAirspeedMps);
    EXPECT_EQ(w, wind.mean_mps() + wind.gust_mps());
    EXPECT_GT(wind.gust_mps().norm(), 0.0);
  }
}

TEST(DrydenWindTest, SameSeedSameSequenceOtherSeedOther) {
  const WindConfig config = Turbulent(TurbulenceLevel::kModerate);
  DrydenWind a(config, 42), b(config, 42), c(config, 43);
  int differing = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d wa = a.Step(kDtS, kAirspeedMps);
    EXPECT_EQ(wa, b.Step(kDtS, kAirspeedMps));
    if (wa != c.Step(kDtS, kAirspeedMps)) ++differing;
  }
  EXPECT_EQ(differing, 1000);
}

TEST(DrydenWindTest, GustRmsMatchesTheStandardsIntensities) {
  const DrydenScales s = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kLight);
  const Recording& r = FineRecording();
  EXPECT_NEAR(Rms(r.u) / s.sigma_u_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.v) / s.sigma_v_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.w) / s.sigma_w_mps, 1.0, 0.1);
}

TEST(DrydenWindTest, AutocorrelationsHaveTheDrydenShapes) {
  const DrydenScales s = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kLight);
  const Recording& r = FineRecording();
  // At one scale length flown: exp(-1) = 0.37 for u, exp(-1) / 2 = 0.18 for v and w.
  const size_t lag_u = std::lround(s.length_u_m / kAirspeedMps / kDtS);
  const size_t lag_w = std::lround(s.length_w_m / kAirspeedMps / kDtS);
  EXPECT_NEAR(Autocorrelation(r.u, lag_u), std::exp(-1.0), 0.1);
  EXPECT_NEAR(Autocorrelation(r.v, lag_u), std::exp(-1.0) / 2, 0.08);
  EXPECT_NEAR(Autocorrelation(r.w, lag_w), std::exp(-1.0) / 2, 0.08);
  // The second-order spectra cross zero at two scale lengths.
  EXPECT_NEAR(Autocorrelation(r.w, 2 * lag_w), 0.0, 0.05);
}

TEST(DrydenWindTest, ACoarseStepKeepsTheVarianceAndCorrelation) {
  // dt = 0.2 s is two thirds of L_w / V: a discretisation that is right only as dt -> 0 would
  // show here.
  const double dt_s = 0.2;
  const DrydenScales s = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kLight);
  const Recording r = Record(Turbulent(TurbulenceLevel::kLight), 11, dt_s, kAirspeedMps, 50000);
  EXPECT_NEAR(Rms(r.u) / s.sigma_u_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.v) / s.sigma_v_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.w) / s.sigma_w_mps, 1.0, 0.1);
  const size_t lag_u = std::lround(s.length_u_m / kAirspeedMps / dt_s);
  const size_t lag_w = std::lround(s.length_w_m / kAirspeedMps / dt_s);
  const double x_u = lag_u * dt_s * kAirspeedMps, x_w = lag_w * dt_s * kAirspeedMps;
  EXPECT_NEAR(Autocorrelation(r.u, lag_u), FirstOrderCorrelation(x_u, s.length_u_m), 0.08);
  EXPECT_NEAR(Autocorrelation(r.w, 1), SecondOrderCorrelation(dt_s * kAirspeedMps, s.length_w_m),
              0.03);
  EXPECT_NEAR(Autocorrelation(r.w, lag_w), SecondOrderCorrelation(x_w, s.length_w_m), 0.05);
}

TEST(DrydenWindTest, AStepLongerThanTheCorrelationTimesKeepsTheVariance) {
  // At 20 m/s, 1 s flies 0.87 L_u and 6.6 L_w.
  const double dt_s = 1.0, airspeed_mps = 20.0;
  const DrydenScales s = LowAltitudeDrydenScales(2.0, TurbulenceLevel::kLight);
  const Recording r = Record(Turbulent(TurbulenceLevel::kLight), 13, dt_s, airspeed_mps, 20000);
  EXPECT_NEAR(Rms(r.u) / s.sigma_u_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.v) / s.sigma_v_mps, 1.0, 0.1);
  EXPECT_NEAR(Rms(r.w) / s.sigma_w_mps, 1.0, 0.1);
  EXPECT_NEAR(Autocorrelation(r.u, 1), FirstOrderCorrelation(dt_s * airspeed_mps, s.length_u_m),
              0.05);
}

TEST(DrydenWindTest, ModerateGustIsTwiceLight) {
  DrydenWind light(Turbulent(TurbulenceLevel::kLight), 5);
  DrydenWind moderate(Turbulent(TurbulenceLevel::kModerate), 5);
  for (int i = 0; i < 1000; ++i) {
    light.Step(kDtS, kAirspeedMps);
    moderate.Step(kDtS, kAirspeedMps);
    EXPECT_LT((moderate.gust_mps() - 2 * light.gust_mps()).norm(), 1e-12);
  }
  EXPECT_GT(light.gust_mps().norm(), 0.0);
}

TEST(DrydenWindTest, HoverUsesTheAirspeedFloor) {
  const WindConfig config = Turbulent(TurbulenceLevel::kLight);
  DrydenWind at_floor(config, 9), hovering(config, 9), slow(config, 9);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d w = at_floor.Step(kDtS, DrydenWind::kMinAirspeedMps);
    EXPECT_TRUE(w.allFinite());
    EXPECT_EQ(hovering.Step(kDtS, 0.0), w);
    EXPECT_EQ(slow.Step(kDtS, 0.5), w);
  }
}

// These read JSON through JsonObjectReader, so they link warmstart_common (json_reader.cc).
TEST(WindConfigJsonTest, ReadsAndWritesEveryField) {
  WindConfig config;
  ApplyJson(nlohmann::json{{"enabled", true},
                           {"mean_speed_mps", 4.5},
                           {"direction_deg", -30.0},
                           {"turbulence", "severe"},
                           {"altitude_m", 10.0}},
            "test.json", &config);
  EXPECT_TRUE(config.enabled);
  EXPECT_EQ(config.mean_speed_mps, 4.5);
  EXPECT_EQ(config.direction_deg, -30.0);
  EXPECT_EQ(config.turbulence, TurbulenceLevel::kSevere);
  EXPECT_EQ(config.altitude_m, 10.0);
  const nlohmann::json json = WriteJson(config);
  EXPECT_EQ(json["turbulence"], "severe");
  WindConfig back;
  ApplyJson(json, "back.json", &back);
  EXPECT_EQ(WriteJson(back), json);
  EXPECT_EQ(WriteJson(WindConfig())["turbulence"], "light");
}

TEST(WindConfigJsonTest, RejectsBadValuesNamingTheKey) {
  WindConfig config;
  const nlohmann::json before = WriteJson(config);
  EXPECT_THAT(ErrorOf([&] {
                ApplyJson(nlohmann::json{{"turbulence", "extreme"}}, "test.json", &config);
              }),
              HasSubstr("test.json: turbulence: expected one of \"none\", \"light\", "
                        "\"moderate\", \"severe\", got \"extreme\""));
  EXPECT_THAT(ErrorOf([&] {
                ApplyJson(nlohmann::json{{"mean_speed_mps", -1.0}}, "test.json", &config);
              }),
              HasSubstr("mean_speed_mps"));
  EXPECT_THAT(ErrorOf([&] {
                ApplyJson(nlohmann::json{{"altitude_m", 400.0}}, "test.json", &config);
              }),
              HasSubstr("altitude_m: expected a number <= 304.8"));
  EXPECT_THAT(ErrorOf([&] {
                ApplyJson(nlohmann::json{{"speed", 1.0}}, "test.json", &config);
              }),
              HasSubstr("speed: unknown key"));
  EXPECT_EQ(WriteJson(config), before);
}

}  // namespace
}  // namespace warmstart::sim
