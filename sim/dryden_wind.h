#pragma once

// Wind for the flight simulation: a steady mean wind plus Dryden turbulence, the low-altitude
// model (h < 1000 ft) of MIL-F-8785C, 3.7.2 (the same model is in MIL-HDBK-1797).
//
// Intensities (rms gust speeds) and scale lengths, h the height above ground in ft and W20 the
// wind speed at 20 ft that names the turbulence level:
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//   L_w = h,            L_u = L_v = h / (0.177 + 0.000823 h)^1.2
// The vehicle flies through a frozen turbulence field at airspeed V (Taylor's hypothesis), so
// each gust component is unit white noise through its shaping filter:
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2
//   H_w(s)   as H_v with sigma_w, L_w
// which gives the autocorrelations sigma_u^2 exp(-x / L_u) and
// sigma_v^2 (1 - x / (2 L_v)) exp(-x / L_v) in the distance flown x = V t.
// The gust axes follow the mean wind: u along it (world +x when there is none), v horizontal and
// 90 deg counterclockwise from u, w up (+z).
//
// Each filter is advanced by the exact discretisation of its state-space form (dryden_wind.cc),
// so the gusts have the standard's variance and autocorrelation at any step size.

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "common/config_archive.h"

namespace warmstart::sim {

enum class TurbulenceLevel { kNone, kLight, kModerate, kSevere };
// "none", "light", "moderate", "severe".
const EnumNames<TurbulenceLevel>& TurbulenceLevelNames();

// The low-altitude model holds below 1000 ft.
inline constexpr double kDrydenMaxAltitudeM = 304.8;

// Section "wind" of a flight config. Off by default (the paper's Gazebo worlds have no wind).
struct WindConfig {
  bool enabled = false;
  double mean_speed_mps = 0.0;  // steady wind speed at the flight altitude
  // The direction the wind blows toward, from world +x, counterclockwise (x forward, y left,
  // z up).
  double direction_deg = 0.0;
  // MIL-F-8785C low-altitude intensity: W20 = 15 / 30 / 45 knots for light / moderate / severe.
  TurbulenceLevel turbulence = TurbulenceLevel::kLight;
  // Height above ground that sets the scale lengths and intensities (the paper flies at 2 m).
  double altitude_m = 2.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("mean_speed_mps", &mean_speed_mps, NonNegative());
    a->Visit("direction_deg", &direction_deg);
    a->Visit("turbulence", &turbulence, TurbulenceLevelNames());
    a->Visit("altitude_m", &altitude_m, Positive());
    a->Check(altitude_m <= kDrydenMaxAltitudeM, "altitude_m",
             "a number <= 304.8 (the low-altitude turbulence model holds below 1000 ft)",
             altitude_m);
  }
};

// The standard's intensities and scale lengths of one turbulence level at one altitude.
struct DrydenScales {
  double sigma_u_mps = 0, sigma_v_mps = 0, sigma_w_mps = 0;  // rms gust speeds
  double length_u_m = 0, length_v_m = 0, length_w_m = 0;     // scale lengths L
};
DrydenScales LowAltitudeDrydenScales(double altitude_m, TurbulenceLevel level);

// The steady wind of `config`, world frame (zero when disabled).
Eigen::Vector3d MeanWindMps(const WindConfig& config);

// Dryden gusts (MIL-F-8785C low-altitude model) plus the mean wind.
class DrydenWind {
 public:
  // The filters' time scales are L / V; slower airspeeds count as this one, so that a hovering
  // vehicle still sees the turbulence evolve (at the pace of a 1 m/s drift through the field).
  static constexpr double kMinAirspeedMps = 1.0;

  // The filter states start in their stationary distribution (no warm-up transient).
  DrydenWind(const WindConfig& config, uint64_t seed);

  // Advances the shaping filters by dt_s (> 0) for a vehicle moving at airspeed_mps and returns
  // the wind velocity, world frame, m/s (mean + gust). With config.enabled == false it returns
  // zero and draws nothing; with kNone it returns the mean wind alone.
  Eigen::Vector3d Step(double dt_s, double airspeed_mps);

  // The gust of the last Step alone, world frame (zero before the first).
  const Eigen::Vector3d& gust_mps() const { return gust_mps_; }
  const Eigen::Vector3d& mean_mps() const { return mean_mps_; }
  const DrydenScales& scales() const { return scales_; }

 private:
  bool enabled_;
  bool turbulent_;  // enabled with a level other than kNone
  DrydenScales scales_;
  Eigen::Vector3d mean_mps_;
  Eigen::Vector3d u_axis_, v_axis_;  // horizontal gust axes, world frame (w is +z)
  std::mt19937_64 rng_;
  // Filter states, each scaled to unit stationary variance (see dryden_wind.cc).
  double u_state_ = 0;
  Eigen::Vector2d v_state_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d w_state_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d gust_mps_ = Eigen::Vector3d::Zero();
};

}  // namespace warmstart::sim
