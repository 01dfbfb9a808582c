// SPDX-License-Identifier: BSD-2-Clause
// The sailboat model of paper section II: state (1), controls (3), dynamics
// (4)-(20) with the erratum E1 (docs/paper-reproduction.md), and one RK4 step (section III-A).
//
// Every function is templated on the scalar type T, so the same code runs in
// double, in float and in the automatic-differentiation jets of jet.hpp.
// Constants and parameters are converted to T's scalar (ScalarOf<T>) before
// they meet T, so that a float model computes in float throughout.
#pragma once

#include <array>
#include <cmath>

#include "sailopt/core/jet.hpp"
#include "sailopt/ocp/integrator.hpp"
#include "sailopt/models/sailboat/params.hpp"

namespace sailopt {

// State (1): bow angle relative to the velocity, position, velocity.
inline constexpr int kGamma = 0, kPx = 1, kPy = 2, kVx = 3, kVy = 4, kStateDim = 5;
// Controls (3): bow turn rate, sail angle of attack.
inline constexpr int kOmega = 0, kAlpha = 1, kControlDim = 2;

template <typename T>
using State = std::array<T, kStateDim>;
template <typename T>
using Control = std::array<T, kControlDim>;

enum class ModelStatus : unsigned char {
  kOk,
  kZeroBoatSpeed,     // |v| below min_boat_speed: water lift/drag directions (12), (19) undefined
  kZeroApparentWind,  // |s| below min_apparent_wind: sail lift/drag directions (11), (18) undefined
  kNonFinite,         // NaN or infinity in the inputs or the result
};

constexpr const char* to_string(ModelStatus s) {
  switch (s) {
    case ModelStatus::kOk: return "ok";
    case ModelStatus::kZeroBoatSpeed: return "zero_boat_speed";
    case ModelStatus::kZeroApparentWind: return "zero_apparent_wind";
    case ModelStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

// (13): thin-aerofoil lift coefficient, 2 pi phi 10/12.
template <typename T>
T lift_coefficient_linear(const T& phi) {
  constexpr ScalarOf<T> kSlope = 2.0 * std::numbers::pi * 10.0 / 12.0;
  return kSlope * phi;
}

// (14): (13) with the stall terms; the exponent is in degrees.
// For a jet the chain rule is applied once to the whole function,
//   C' = 2 pi 10/12 - k (e+ + e-),  C'' = k^2 (e- - e+),
// with k = 360/(2 pi), e+ = exp(k (phi - phi_t)), e- = exp(k (-phi - phi_t)),
// and the value computed exactly as for a plain scalar.
template <typename T, class S>
T lift_coefficient(const T& phi, const BasicModelParams<S>& p) {
  using std::exp;
  using R = ScalarOf<T>;
  constexpr R kPerDegree = 360.0 / (2.0 * std::numbers::pi);
  const R threshold = R(p.lift_threshold);
  if constexpr (kIsJet<T>) {
    const R up = exp((phi.v - threshold) * kPerDegree);
    const R down = exp((-phi.v - threshold) * kPerDegree);
    return chain(phi, lift_coefficient_linear(phi.v) - up + down,
                 lift_coefficient_linear(R(1)) - kPerDegree * (up + down),
                 kPerDegree * kPerDegree * (down - up));
  } else {
    return lift_coefficient_linear(phi) - exp((phi - threshold) * kPerDegree) +
           exp((-phi - threshold) * kPerDegree);
  }
}

// (20): drag coefficient from the lift coefficient (for a jet, one chain rule).
template <typename T>
T drag_coefficient(const T& lift) {
  using R = ScalarOf<T>;
  constexpr R kFactor = 1.0 / (10.0 * std::numbers::pi);
  constexpr R kBase = 0.01;
  if constexpr (kIsJet<T>) {
    return chain(lift, kBase + lift.v * lift.v * kFactor, R(2) * kFactor * lift.v, R(2) * kFactor);
  } else {
    return kBase + lift * lift * kFactor;
  }
}

template <typename T>
struct Vec2 {
  T x, y;
};

// The true wind w (26), m/s.
template <std::floating_point S>
struct BasicWind {
  S x, y;
};
using Wind = BasicWind<double>;
template <class S>
BasicWind<S> paper_wind(const BasicModelParams<S>& p) { return {p.wind_x, p.wind_y}; }

// The four forces of (8), in N.
template <typename T>
struct Forces {
  Vec2<T> sail_lift;    // (9) with direction (11)
  Vec2<T> sail_drag;    // (16) with direction (18), erratum E1: +s/|s|
  Vec2<T> water_lift;   // (10) with direction (12)
  Vec2<T> water_drag;   // (17) with direction (19)
};

namespace detail {
inline bool finite(double x) { return std::isfinite(x); }
inline bool finite(float x) { return std::isfinite(x); }
template <int kDim, bool kSo, int kC, class S>
bool finite(const Jet<kDim, kSo, kC, S>& x) { return std::isfinite(x.v); }

// 1/2 rho |s|^2 C A e with e = (rotated) s/|s| is (1/2 rho A C |s|) (rotated s),
// likewise for v: the four bracketed scalars, and s = w - v (2).
template <typename T>
struct ForceFactors {
  T sx, sy;
  T sail_lift, sail_drag, keel_lift, keel_drag;
};

template <typename T, class S, class W>
[[nodiscard]] ModelStatus force_factors(const State<T>& x, const Control<T>& u, const BasicModelParams<S>& p,
                                        const BasicWind<W>& wind, ForceFactors<T>& f) {
  using std::sqrt;
  using R = ScalarOf<T>;
  const T& gamma = x[kGamma];
  const T& alpha = u[kAlpha];
  const T& vx = x[kVx];
  const T& vy = x[kVy];
  for (const T* t : {&gamma, &alpha, &vx, &vy}) {
    if (!finite(*t)) return ModelStatus::kNonFinite;
  }
  if (!std::isfinite(wind.x) || !std::isfinite(wind.y)) return ModelStatus::kNonFinite;
  f.sx = R(wind.x) - vx;
  f.sy = R(wind.y) - vy;
  // The scopes end each jet's life early, so that its stack slot is reused.
  T air, water;
  {
    T v_sq = square(vx);
    v_sq += square(vy);
    T s_sq = square(f.sx);
    s_sq += square(f.sy);
    const R min_v = R(p.min_boat_speed), min_s = R(p.min_apparent_wind);
    if (!(value_of(v_sq) >= min_v * min_v)) return ModelStatus::kZeroBoatSpeed;
    if (!(value_of(s_sq) >= min_s * min_s)) return ModelStatus::kZeroApparentWind;
    air = (R(0.5) * R(p.rho_air) * R(p.sail_area)) * sqrt(s_sq);
    water = (R(0.5) * R(p.rho_water) * R(p.lateral_area)) * sqrt(v_sq);
  }
  {
    const T cl = lift_coefficient(alpha, p);
    assign_product(f.sail_lift, air, cl);
    assign_product(f.sail_drag, air, drag_coefficient(cl));
  }
  {
    const T cl = lift_coefficient(gamma, p);
    assign_product(f.keel_lift, water, cl);
    assign_product(f.keel_drag, water, drag_coefficient(cl));
  }
  return ModelStatus::kOk;
}
}  // namespace detail

template <typename T, class S>
[[nodiscard]] ModelStatus forces(const State<T>& x, const Control<T>& u, const BasicModelParams<S>& p,
                                 Forces<T>& f) {
  detail::ForceFactors<T> a;
  if (const ModelStatus s = detail::force_factors(x, u, p, paper_wind(p), a); s != ModelStatus::kOk) return s;
  const T& vx = x[kVx];
  const T& vy = x[kVy];
  f.sail_lift = {a.sail_lift * a.sy, -(a.sail_lift * a.sx)};  // (11): [0 1; -1 0] s
  f.sail_drag = {a.sail_drag * a.sx, a.sail_drag * a.sy};     // (18), E1: +s
  f.water_lift = {-(a.keel_lift * vy), a.keel_lift * vx};     // (12): [0 -1; 1 0] v
  f.water_drag = {-(a.keel_drag * vx), -(a.keel_drag * vy)};  // (19): -v
  return ModelStatus::kOk;
}

// (4)-(7): time derivative of the state in the true wind `wind` (xdot must
// not alias x).
template <typename T, class S, class W>
[[nodiscard]] ModelStatus dynamics(const State<T>& x, const Control<T>& u, const BasicModelParams<S>& p,
                                   const BasicWind<W>& wind, State<T>& xdot) {
  {
    detail::ForceFactors<T> a;
    if (const ModelStatus s = detail::force_factors(x, u, p, wind, a); s != ModelStatus::kOk) return s;
    // (7), (8): the forces of forces() summed in the same order, without
    // forming the eight components.
    const T& vx = x[kVx];
    const T& vy = x[kVy];
    // Accumulated in place, without temporary products.
    const ScalarOf<T> inv_mass = ScalarOf<T>(1) / ScalarOf<T>(p.mass);
    T& ax = xdot[kVx];
    assign_product(ax, a.sail_lift, a.sy);
    add_product(ax, a.sail_drag, a.sx);
    subtract_product(ax, a.keel_lift, vy);
    subtract_product(ax, a.keel_drag, vx);
    ax *= inv_mass;
    T& ay = xdot[kVy];
    assign_product(ay, a.sail_drag, a.sy);
    subtract_product(ay, a.sail_lift, a.sx);
    add_product(ay, a.keel_lift, vx);
    subtract_product(ay, a.keel_drag, vy);
    ay *= inv_mass;
  }
  if (!detail::finite(u[kOmega])) return ModelStatus::kNonFinite;
  xdot[kGamma] = u[kOmega];  // (5)
  xdot[kPx] = x[kVx];        // (4)
  xdot[kPy] = x[kVy];
  for (const T& d : xdot) {
    if (!detail::finite(d)) return ModelStatus::kNonFinite;
  }
  return ModelStatus::kOk;
}

// The same in the wind of p, (26) by default.
template <typename T, class S>
[[nodiscard]] ModelStatus dynamics(const State<T>& x, const Control<T>& u, const BasicModelParams<S>& p,
                                   State<T>& xdot) {
  return dynamics(x, u, p, paper_wind(p), xdot);
}

// One RK4 step of length dt with the control held (section III-A), in the wind of p.
template <typename T, class S>
[[nodiscard]] ModelStatus rk4_step(const State<T>& x, const Control<T>& u, ScalarOf<T> dt,
                                   const BasicModelParams<S>& p, State<T>& x_next) {
  return rk4<1>([&](const State<T>& xs, State<T>& xdot) { return dynamics(xs, u, p, xdot); }, x, dt, x_next);
}

}  // namespace sailopt
