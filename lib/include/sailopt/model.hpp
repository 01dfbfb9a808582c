// The sailboat model of paper section II: state (1), controls (3), dynamics
// (4)-(20) with SPEC.md's erratum E1, and one RK4 step (section III-A).
//
// Every function is templated on the scalar type T, so the same code runs in
// double, in float and in the automatic-differentiation jets of jet.hpp.
#pragma once

#include <array>
#include <cmath>

#include "sailopt/jet.hpp"
#include "sailopt/params.hpp"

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
  return (2.0 * std::numbers::pi * 10.0 / 12.0) * phi;
}

// (14): (13) with the stall terms; the exponent is in degrees (SPEC.md, units).
template <typename T>
T lift_coefficient(const T& phi, const ModelParams& p) {
  using std::exp;
  constexpr double kPerDegree = 360.0 / (2.0 * std::numbers::pi);
  return lift_coefficient_linear(phi) - exp((phi - p.lift_threshold) * kPerDegree) +
         exp((-phi - p.lift_threshold) * kPerDegree);
}

// (20): drag coefficient from the lift coefficient.
template <typename T>
T drag_coefficient(const T& lift) {
  return 0.01 + lift * lift * (1.0 / (10.0 * std::numbers::pi));
}

template <typename T>
struct Vec2 {
  T x, y;
};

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
template <int kDim, bool kSo>
bool finite(const Jet<kDim, kSo>& x) { return std::isfinite(x.v); }
}  // namespace detail

template <typename T>
[[nodiscard]] ModelStatus forces(const State<T>& x, const Control<T>& u, const ModelParams& p,
                                 Forces<T>& f) {
  using std::sqrt;
  const T& gamma = x[kGamma];
  const T& alpha = u[kAlpha];
  const T vx = x[kVx], vy = x[kVy];
  const T sx = p.wind_x - vx, sy = p.wind_y - vy;  // (2): s = w - v
  const T v_sq = vx * vx + vy * vy;
  const T s_sq = sx * sx + sy * sy;
  for (const T* t : {&gamma, &alpha, &vx, &vy}) {
    if (!detail::finite(*t)) return ModelStatus::kNonFinite;
  }
  if (!(value_of(v_sq) >= p.min_boat_speed * p.min_boat_speed)) return ModelStatus::kZeroBoatSpeed;
  if (!(value_of(s_sq) >= p.min_apparent_wind * p.min_apparent_wind)) {
    return ModelStatus::kZeroApparentWind;
  }
  // 1/2 rho |s|^2 C A e with e = (rotated) s/|s| is 1/2 rho A C |s| (rotated s).
  const T speed = sqrt(v_sq), wind = sqrt(s_sq);
  const T cl_sail = lift_coefficient(alpha, p), cl_keel = lift_coefficient(gamma, p);
  const T air = (0.5 * p.rho_air * p.sail_area) * wind;
  const T water = (0.5 * p.rho_water * p.lateral_area) * speed;
  const T sail_lift = air * cl_sail, sail_drag = air * drag_coefficient(cl_sail);
  const T keel_lift = water * cl_keel, keel_drag = water * drag_coefficient(cl_keel);
  f.sail_lift = {sail_lift * sy, -(sail_lift * sx)};  // (11): [0 1; -1 0] s
  f.sail_drag = {sail_drag * sx, sail_drag * sy};     // (18), E1: +s
  f.water_lift = {-(keel_lift * vy), keel_lift * vx}; // (12): [0 -1; 1 0] v
  f.water_drag = {-(keel_drag * vx), -(keel_drag * vy)};  // (19): -v
  return ModelStatus::kOk;
}

// (4)-(7): time derivative of the state.
template <typename T>
[[nodiscard]] ModelStatus dynamics(const State<T>& x, const Control<T>& u, const ModelParams& p,
                                   State<T>& xdot) {
  Forces<T> f;
  if (const ModelStatus s = forces(x, u, p, f); s != ModelStatus::kOk) return s;
  if (!detail::finite(u[kOmega])) return ModelStatus::kNonFinite;
  const double inv_mass = 1.0 / p.mass;
  xdot[kGamma] = u[kOmega];  // (5)
  xdot[kPx] = x[kVx];        // (4)
  xdot[kPy] = x[kVy];
  xdot[kVx] = (f.sail_lift.x + f.sail_drag.x + f.water_lift.x + f.water_drag.x) * inv_mass;  // (7), (8)
  xdot[kVy] = (f.sail_lift.y + f.sail_drag.y + f.water_lift.y + f.water_drag.y) * inv_mass;
  for (const T& d : xdot) {
    if (!detail::finite(d)) return ModelStatus::kNonFinite;
  }
  return ModelStatus::kOk;
}

// One classical RK4 step of length dt with the control held constant.
template <typename T>
[[nodiscard]] ModelStatus rk4_step(const State<T>& x, const Control<T>& u, double dt,
                                   const ModelParams& p, State<T>& x_next) {
  State<T> k1, k2, k3, k4, stage;
  const auto axpy = [&](const State<T>& k, double h) {
    for (int i = 0; i < kStateDim; ++i) stage[i] = x[i] + h * k[i];
  };
  ModelStatus s = dynamics(x, u, p, k1);
  if (s != ModelStatus::kOk) return s;
  axpy(k1, 0.5 * dt);
  if (s = dynamics(stage, u, p, k2); s != ModelStatus::kOk) return s;
  axpy(k2, 0.5 * dt);
  if (s = dynamics(stage, u, p, k3); s != ModelStatus::kOk) return s;
  axpy(k3, dt);
  if (s = dynamics(stage, u, p, k4); s != ModelStatus::kOk) return s;
  for (int i = 0; i < kStateDim; ++i) {
    x_next[i] = x[i] + (dt / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return ModelStatus::kOk;
}

}  // namespace sailopt
