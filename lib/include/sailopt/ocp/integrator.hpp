// Classical fourth-order Runge-Kutta (paper section III-A) for any scalar
// type and any dynamics f(x, xdot) -> status, the control held constant.
#pragma once

#include <array>

#include "sailopt/core/jet.hpp"

namespace sailopt {

// kSubsteps steps of length h = dt / kSubsteps, x+ = x + h/6 (k1 + 2k2 + 2k3 + k4).
// The weighted sum of the slopes is accumulated in x_next as they come, so
// that one stage and one slope are live at a time; x_next must not alias x.
template <int kSubsteps, class T, std::size_t kN, class Dynamics>
[[nodiscard]] auto rk4(Dynamics&& f, const std::array<T, kN>& x, double dt, std::array<T, kN>& x_next)
    -> decltype(f(x, x_next)) {
  static_assert(kSubsteps >= 1, "RK4 needs at least one substep");
  using Status = decltype(f(x, x_next));
  const double h = dt / kSubsteps;
  std::array<T, kN> start = x, stage, slope;
  for (int sub = 0; sub < kSubsteps; ++sub) {
    if (sub > 0) start = x_next;
    const auto next_stage = [&](double t, const std::array<T, kN>& k) {  // stage = start + t k
      for (std::size_t i = 0; i < kN; ++i) {
        stage[i] = start[i];
        add_scaled(stage[i], t, k[i]);
      }
    };
    Status s = f(start, x_next);  // k1
    if (s != Status::kOk) return s;
    next_stage(0.5 * h, x_next);
    if (s = f(stage, slope); s != Status::kOk) return s;  // k2
    for (std::size_t i = 0; i < kN; ++i) add_scaled(x_next[i], 2.0, slope[i]);
    next_stage(0.5 * h, slope);
    if (s = f(stage, slope); s != Status::kOk) return s;  // k3
    for (std::size_t i = 0; i < kN; ++i) add_scaled(x_next[i], 2.0, slope[i]);
    next_stage(h, slope);
    if (s = f(stage, slope); s != Status::kOk) return s;  // k4
    for (std::size_t i = 0; i < kN; ++i) {
      x_next[i] += slope[i];
      x_next[i] *= h / 6.0;
      x_next[i] += start[i];
    }
  }
  return Status::kOk;
}

}  // namespace sailopt
