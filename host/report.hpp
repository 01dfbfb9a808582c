// SPDX-License-Identifier: BSD-2-Clause
// One solve of one scenario, as the CLI prints it (the
// contract): JSON, CSV trajectories, and the rows of the paper table.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kkt.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {

struct SolveReport {
  std::string scenario, solver, status;
  int intervals = 0;
  double dt = 0.0;
  bool solved = false;
  int iterations = 0;
  // Evaluations of f and c, and of their first derivatives, at distinct
  // points (-1: the solver does not count them).
  int function_evaluations = -1, derivative_evaluations = -1;
  double objective = 0.0, vmg = 0.0;
  double solve_time_us = 0.0;  // median wall time per solve
  double solve_cpu_us = 0.0;   // median CPU time (of the solving thread) per solve
  NlpKkt kkt;
  std::vector<State<double>> states;      // N + 1 rows
  std::vector<Control<double>> controls;  // N rows
  ModelParams params;
};

// The trajectory of a decision vector.
template <class Ocp>
void fill_trajectory(const Ocp& ocp, const typename Ocp::Vector& x, SolveReport& r) {
  r.intervals = Ocp::kN;
  r.dt = ocp.dt();
  r.vmg = vmg(ocp, x);
  r.params = ocp.problem().params;
  r.states.assign(Ocp::kN + 1, State<double>{});
  r.controls.assign(Ocp::kN, Control<double>{});
  for (int i = 0; i <= Ocp::kN; ++i) {
    for (int k = 0; k < kStateDim; ++k) r.states[i][k] = x[Ocp::state_index(i, k)];
    if (i == Ocp::kN) break;
    for (int k = 0; k < kControlDim; ++k) r.controls[i][k] = x[Ocp::control_index(i, k)];
  }
}

inline void print_number(std::FILE* out, double v) {
  if (std::isfinite(v)) {
    std::fprintf(out, "%.17g", v);
  } else {
    std::fputs("null", out);  // JSON has no NaN or infinity
  }
}

inline void print_json(std::FILE* out, const SolveReport& r) {
  std::fprintf(out, "{\"scenario\":\"%s\",\"N\":%d,\"dt\":", r.scenario.c_str(), r.intervals);
  print_number(out, r.dt);
  std::fprintf(out, ",\"solver\":\"%s\",\"status\":\"%s\",\"iterations\":%d,\"objective\":",
               r.solver.c_str(), r.status.c_str(), r.iterations);
  print_number(out, r.objective);
  std::fputs(",\"vmg\":", out);
  print_number(out, r.vmg);
  std::fputs(",\"kkt\":{\"stationarity\":", out);
  print_number(out, r.kkt.stationarity);
  std::fputs(",\"feasibility\":", out);
  print_number(out, r.kkt.feasibility);
  std::fputs(",\"complementarity\":", out);
  print_number(out, r.kkt.complementarity);
  std::fputs("},\"states\":[", out);
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    std::fputs(i ? ",[" : "[", out);
    for (int k = 0; k < kStateDim; ++k) {
      if (k) std::fputc(',', out);
      print_number(out, r.states[i][k]);
    }
    std::fputc(']', out);
  }
  std::fputs("],\"controls\":[", out);
  for (std::size_t i = 0; i < r.controls.size(); ++i) {
    std::fputs(i ? ",[" : "[", out);
    print_number(out, r.controls[i][kOmega]);
    std::fputc(',', out);
    print_number(out, r.controls[i][kAlpha]);
    std::fputc(']', out);
  }
  std::fputs("],\"solve_time_us\":", out);
  print_number(out, r.solve_time_us);
  std::fputs("}\n", out);
}

// CSV, one row per shooting node: time, state, the control applied from
// that node (empty at the last node), the apparent wind s = w - v (2) and the
// sail direction: the unit apparent wind turned by the angle of attack.
// Writes to f (opened by the caller, so that an unwritable path is reported
// before the solve); false on a write error (errno says why).
inline bool write_csv(std::FILE* f, const SolveReport& r) {
  std::fputs("t,gamma,px,py,vx,vy,omega,alpha,sx,sy,sail_x,sail_y\n", f);
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    const State<double>& z = r.states[i];
    const double sx = r.params.wind_x - z[kVx], sy = r.params.wind_y - z[kVy];
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,", i * r.dt, z[kGamma], z[kPx], z[kPy], z[kVx], z[kVy]);
    if (i < r.controls.size()) {
      const double alpha = r.controls[i][kAlpha], norm = std::hypot(sx, sy);
      const double ux = sx / norm, uy = sy / norm;
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.controls[i][kOmega], alpha, sx, sy,
                   std::cos(alpha) * ux - std::sin(alpha) * uy, std::sin(alpha) * ux + std::cos(alpha) * uy);
    } else {
      std::fprintf(f, ",,%.17g,%.17g,,\n", sx, sy);
    }
  }
  return std::fflush(f) == 0 && !std::ferror(f);
}

}  // namespace sailopt
