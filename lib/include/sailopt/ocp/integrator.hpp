// SPDX-License-Identifier: BSD-2-Clause
// Classical fourth-order Runge-Kutta (paper section III-A) for any scalar
// type and any dynamics f(x, xdot) -> status, the control held constant.
// The step length's type H is the computation's (float for a float model:
// its constants then stay single precision).
#pragma once

#include <array>
#include <concepts>
#include <type_traits>

#include "sailopt/core/jet.hpp"

namespace sailopt {

namespace detail {
// One RK4 step of length h from `start` into x_next, with the caller's
// storage for a stage and a slope: x_next = start + h/6 (k1 + 2k2 + 2k3 + k4).
// The weighted sum of the slopes is accumulated in x_next as they come, so
// that one stage and one slope are live at a time; x_next must not alias start.
template <class T, std::size_t kN, class Dynamics, std::floating_point H>
[[nodiscard]] auto rk4_substep(Dynamics& f, const std::array<T, kN>& start, H h, std::array<T, kN>& stage,
                               std::array<T, kN>& slope, std::array<T, kN>& x_next) -> decltype(f(start, x_next)) {
  using Status = decltype(f(start, x_next));
  const auto next_stage = [&](H t, const std::array<T, kN>& k) {  // stage = start + t k
    for (std::size_t i = 0; i < kN; ++i) assign_scaled_sum(stage[i], start[i], t, k[i]);
  };
  Status s = f(start, x_next);  // k1
  if (s != Status::kOk) return s;
  next_stage(H(0.5) * h, x_next);
  if (s = f(stage, slope); s != Status::kOk) return s;  // k2
  for (std::size_t i = 0; i < kN; ++i) add_scaled(x_next[i], H(2), slope[i]);
  next_stage(H(0.5) * h, slope);
  if (s = f(stage, slope); s != Status::kOk) return s;  // k3
  for (std::size_t i = 0; i < kN; ++i) add_scaled(x_next[i], H(2), slope[i]);
  next_stage(h, slope);
  if (s = f(stage, slope); s != Status::kOk) return s;  // k4
  for (std::size_t i = 0; i < kN; ++i) {
    x_next[i] += slope[i];
    x_next[i] *= h / H(6);
    x_next[i] += start[i];
  }
  return Status::kOk;
}
}  // namespace detail

// kSubsteps steps of length h = dt / kSubsteps; x_next must not alias x. A
// single step reads x in place; later substeps start from a copy of the
// last one's end.
template <int kSubsteps, class T, std::size_t kN, class Dynamics, std::floating_point H>
[[nodiscard]] auto rk4(Dynamics&& f, const std::array<T, kN>& x, H dt, std::array<T, kN>& x_next)
    -> decltype(f(x, x_next)) {
  static_assert(kSubsteps >= 1, "RK4 needs at least one substep");
  const H h = dt / H(kSubsteps);
  std::array<T, kN> stage, slope;
  auto s = detail::rk4_substep(f, x, h, stage, slope, x_next);
  if constexpr (kSubsteps > 1) {
    std::array<T, kN> start;
    for (int sub = 1; sub < kSubsteps && s == decltype(s)::kOk; ++sub) {
      start = x_next;
      s = detail::rk4_substep(f, start, h, stage, slope, x_next);
    }
  }
  return s;
}

}  // namespace sailopt
