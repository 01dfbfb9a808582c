// SPDX-License-Identifier: BSD-2-Clause
// `sailopt polar`: the boat's polar diagram,
// the best steady speed at each true wind angle and wind speed, from the
// steady-state problems of models/sailboat/steady_state.hpp.
//
// Each grid point is solved by the SQP, warm-started from its neighbour
// (the previous angle, or the same angle at the previous wind speed with
// the velocity scaled by the wind ratio), and cross-checked by Ipopt from
// the same start. The best VMG upwind and downwind per wind speed are the
// free-course problems (the upwind one is the paper's close-hauled problem).
#pragma once

#include <string>
#include <vector>

#include "sailopt/models/sailboat/steady_state.hpp"

namespace sailopt {

struct PolarOptions {
  std::vector<double> winds{3.0, 5.0, 7.0, 9.0};  // true wind speeds, m/s
  double from_deg = 30.0, to_deg = 180.0, step_deg = 5.0;  // true wind angles
  WindSide side = WindSide::kStarboard;
  bool crosscheck = true;  // Ipopt at every point
};

// Ipopt beside the SQP at one point: cold from the SQP's start, else warm
// from the SQP's solution (polar_command.cpp, crosscheck).
struct IpoptCheck {
  bool run = false, solved = false, agrees = false;  // agrees: objective within 1e-8 relative
  std::string status;
  std::string start;  // "same_start" (cold, from the SQP's start) or "sqp_solution" (warm)
  int iterations = 0;
  double objective = 0.0;
};

// One steady state. Course points are in the course frame (the course is
// +x, `wind` the true wind vector there); VMG points in the paper's frame
// (wind along -x). Angles in radians.
struct SteadyPoint {
  double wind = 0.0, twa_deg = 0.0;  // the grid's values (the VMG points: the solution's twa)
  std::string status;                // "solved", "no_steady_state", or the SQP's failure
  std::string reason;                // why, when not solved
  std::string start;                 // "neighbour" or "cold"
  double speed = 0.0;                // |v|, m/s
  double vmg = 0.0;                  // velocity made good against the wind, m/s (< 0 downwind)
  double alpha = 0.0, gamma = 0.0;   // rad
  Wind true_wind{0.0, 0.0};
  State<double> state{};  // x_0 = x_1 up to the positions
  Control<double> control{};
  int iterations = 0;
  double objective = 0.0, solve_time_us = 0.0;
  double acceleration = 0.0;  // |f(x)| of (7) at the point: 0 for a steady state, m/s^2
  IpoptCheck ipopt;
  bool solved() const { return status == "solved"; }
};

struct PolarResult {
  std::vector<SteadyPoint> points;         // wind-major, angles ascending
  std::vector<SteadyPoint> best_upwind;    // one per wind speed
  std::vector<SteadyPoint> best_downwind;  // one per wind speed
  double sweep_seconds = 0.0;              // the whole sweep, wall clock
  double sqp_seconds = 0.0, ipopt_seconds = 0.0;
  int ipopt_disagreements = 0, failures = 0;  // failures: unsolved, not proven impossible
};

// The sweep. Never throws on a hard point: it is reported in its status.
PolarResult sweep_polar(const PolarOptions& options);

// `sailopt polar [--wind LIST] [--angles FROM:TO:STEP] [--json] [--csv FILE]`:
// args are the words after "polar". Returns the exit status.
int command_polar(const std::vector<std::string>& args);

}  // namespace sailopt
