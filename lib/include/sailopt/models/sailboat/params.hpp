// Model parameters of paper section II-D, eqs. (21)-(28), SI units.
#pragma once

#include <numbers>

namespace sailopt {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

struct ModelParams {
  double rho_air = 1.2;                      // (21) kg/m^3
  double rho_water = 1000.0;                 // (22) kg/m^3
  double mass = 160.0 + 80.0;                // (23) boat and crew, kg
  double sail_area = 16.0;                   // (24) m^2
  double lateral_area = 0.2 * 5.0 + 0.3 * 0.7;  // (25) hull + fin, m^2 (1.21)
  double wind_x = -5.0;                      // (26) true wind w, m/s: "against the wind" is +x
  double wind_y = 0.0;
  double lift_threshold = deg_to_rad(12.0);  // (27) phi_t, rad
  double angle_limit = deg_to_rad(12.0);     // (27) phi_l, rad: bound on alpha and gamma
  double turn_rate_limit = deg_to_rad(2.0);  // (28) omega_l, rad/s
  // Not in the paper: the lift and drag directions (11), (12), (18), (19) are
  // undefined at |v| = 0 and |s| = 0. Below these speeds (m/s) the model
  // reports a singularity instead of producing NaN or meaningless derivatives.
  double min_boat_speed = 1e-6;
  double min_apparent_wind = 1e-6;
};

inline constexpr ModelParams kPaperParams{};

}  // namespace sailopt
