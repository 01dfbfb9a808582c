// SPDX-License-Identifier: BSD-2-Clause
// Model parameters of paper section II-D, eqs. (21)-(28), SI units, in the
// scalar the model computes in (float for a single-precision FPU: the
// constants are rounded once, here, not converted at every use).
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>

namespace sailopt {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

template <std::floating_point S = double>
struct BasicModelParams {
  S rho_air = S(1.2);                           // (21) kg/m^3
  S rho_water = S(1000.0);                      // (22) kg/m^3
  S mass = S(160.0 + 80.0);                     // (23) boat and crew, kg
  S sail_area = S(16.0);                        // (24) m^2
  S lateral_area = S(0.2 * 5.0 + 0.3 * 0.7);    // (25) hull + fin, m^2 (1.21)
  S wind_x = S(-5.0);                           // (26) true wind w, m/s: "against the wind" is +x
  S wind_y = S(0.0);
  S lift_threshold = S(deg_to_rad(12.0));       // (27) phi_t, rad
  S angle_limit = S(deg_to_rad(12.0));          // (27) phi_l, rad: bound on alpha and gamma
  S turn_rate_limit = S(deg_to_rad(2.0));       // (28) omega_l, rad/s
  // Not in the paper: the lift and drag directions (11), (12), (18), (19) are
  // undefined at |v| = 0 and |s| = 0. Below these speeds (m/s) the model
  // reports a singularity instead of producing NaN or meaningless derivatives.
  S min_boat_speed = S(1e-6);
  S min_apparent_wind = S(1e-6);
};
using ModelParams = BasicModelParams<double>;

template <std::floating_point S = double>
inline constexpr BasicModelParams<S> kPaperParamsIn{};
inline constexpr ModelParams kPaperParams{};

// The first ModelParams field out of its range (check_params), or kOk.
enum class ParamsStatus : unsigned char {
  kOk,
  kRhoAir, kRhoWater, kMass, kSailArea, kLateralArea,  // finite and > 0
  kWind,                                               // both components finite
  kLiftThreshold,                                      // finite and > 0
  kAngleLimit, kTurnRateLimit,                         // >= 0, +inf allowed (no bound)
  kMinBoatSpeed, kMinApparentWind,                     // finite and > 0
};

constexpr const char* to_string(ParamsStatus s) {
  switch (s) {
    case ParamsStatus::kOk: return "ok";
    case ParamsStatus::kRhoAir: return "rho_air";
    case ParamsStatus::kRhoWater: return "rho_water";
    case ParamsStatus::kMass: return "mass";
    case ParamsStatus::kSailArea: return "sail_area";
    case ParamsStatus::kLateralArea: return "lateral_area";
    case ParamsStatus::kWind: return "wind";
    case ParamsStatus::kLiftThreshold: return "lift_threshold";
    case ParamsStatus::kAngleLimit: return "angle_limit";
    case ParamsStatus::kTurnRateLimit: return "turn_rate_limit";
    case ParamsStatus::kMinBoatSpeed: return "min_boat_speed";
    case ParamsStatus::kMinApparentWind: return "min_apparent_wind";
  }
  return "unknown";
}

// Why these ranges: the densities, the mass and the areas scale the forces
// (7)-(10), (16), (17), and 1/mass is taken, so only positive finite values
// are a boat (a negative mass "solves" to a meaningless optimum); phi_t is the
// stall angle of (14); the limits are the bounds (33), (47), where +inf means
// none and a negative one would cross them; the two speeds keep (11), (12),
// (18), (19) away from their singularity, which 0 or NaN would not.
template <class S>
ParamsStatus check_params(const BasicModelParams<S>& p) {
  const auto positive = [](S v) { return std::isfinite(v) && v > 0; };
  if (!positive(p.rho_air)) return ParamsStatus::kRhoAir;
  if (!positive(p.rho_water)) return ParamsStatus::kRhoWater;
  if (!positive(p.mass)) return ParamsStatus::kMass;
  if (!positive(p.sail_area)) return ParamsStatus::kSailArea;
  if (!positive(p.lateral_area)) return ParamsStatus::kLateralArea;
  if (!std::isfinite(p.wind_x) || !std::isfinite(p.wind_y)) return ParamsStatus::kWind;
  if (!positive(p.lift_threshold)) return ParamsStatus::kLiftThreshold;
  if (!(p.angle_limit >= 0)) return ParamsStatus::kAngleLimit;
  if (!(p.turn_rate_limit >= 0)) return ParamsStatus::kTurnRateLimit;
  if (!positive(p.min_boat_speed)) return ParamsStatus::kMinBoatSpeed;
  if (!positive(p.min_apparent_wind)) return ParamsStatus::kMinApparentWind;
  return ParamsStatus::kOk;
}

}  // namespace sailopt
