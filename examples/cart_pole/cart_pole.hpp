// SPDX-License-Identifier: BSD-2-Clause
// The pendulum on a cart of acados' getting-started example, as an
// OcpProblem: swing the pole up from hanging (theta = pi) to upright
// (theta = 0) and hold it, the cart pushed by a force |F| <= 80 N.
//
//   state    x = (p, theta, v, omega): cart position m, pole angle rad
//            (0 upright), cart velocity m/s, pole rate rad/s
//   control  u = F, N
//   dynamics with c = cos(theta), s = sin(theta), d = M + m - m c^2:
//              p' = v,  theta' = omega,
//              v' = (-m l s omega^2 + m g c s + F) / d,
//              omega' = (-m l c s omega^2 + F c + (M + m) g s) / (l d)
//   cost     acados' least squares, 1/2 |y|_W^2 with y = (x, u) on every
//            interval, times its length (acados scales stage costs by the
//            time step), and 1/2 x_N' Q x_N at the end:
//            Q = 2 diag(1e3, 1e3, 1e-2, 1e-2), R = 2e-2
//   grid     N intervals over 1 s, one RK4 step each (acados' ERK default)
// Scalar: the type it computes in; the constants are its own copies in it,
// so that a float instance never computes in double.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <numbers>

#include "sailopt/ocp/problem.hpp"

namespace cart_pole {

inline constexpr double kCartMass = 1.0;   // M, kg
inline constexpr double kPoleMass = 0.1;   // m, kg
inline constexpr double kLength = 0.8;     // l, m
inline constexpr double kGravity = 9.81;   // g, m/s^2
inline constexpr double kForceMax = 80.0;  // N
inline constexpr double kHorizon = 1.0;    // s
inline constexpr std::array<double, 4> kQ = {2e3, 2e3, 2e-2, 2e-2};
inline constexpr double kR = 2e-2;

template <int kIntervals = 20, std::floating_point ScalarType = double>
struct CartPole : sailopt::OcpDefaults<4, 1, kIntervals, ScalarType> {
  using Scalar = ScalarType;
  using Stage = sailopt::Stage<0, Scalar>;
  static constexpr Scalar kM = kCartMass, kMp = kPoleMass, kL = kLength, kG = kGravity, kRu = kR;
  static constexpr std::array<Scalar, 4> kW = {kQ[0], kQ[1], kQ[2], kQ[3]};
  template <class T>
  using X = std::array<T, 4>;
  template <class T>
  using U = std::array<T, 1>;
  using Status = sailopt::DefaultStatus;

  template <class T>
  Status dynamics(const Stage&, const X<T>& x, const U<T>& u, X<T>& xdot) const {
    using std::cos;
    using std::sin;
    const T c = cos(x[1]), s = sin(x[1]);
    const T d = (kM + kMp) - kMp * c * c;
    const T w2 = x[3] * x[3];
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = ((-kMp * kL) * s * w2 + (kMp * kG) * c * s + u[0]) / d;
    xdot[3] = ((-kMp * kL) * c * s * w2 + u[0] * c + ((kM + kMp) * kG) * s) / (kL * d);
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const Stage& s, const X<T>& x, const U<T>& u) const {
    return (Scalar(0.5) * s.dt) * (weighted_squares(x) + kRu * (u[0] * u[0]));
  }
  template <class T>
  T terminal_cost(const Stage&, const X<T>& x) const {
    return Scalar(0.5) * weighted_squares(x);
  }
  template <class Data>
  void defaults(Data& d) const {
    d.dt = Scalar(kHorizon / kIntervals);
    d.x0 << Scalar(0), Scalar(std::numbers::pi), Scalar(0), Scalar(0);  // hanging, at rest
    for (auto& f : d.u_lower) f[0] = Scalar(-kForceMax);
    for (auto& f : d.u_upper) f[0] = Scalar(kForceMax);
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& f : u) f.setZero();
  }

 private:
  template <class T>
  static T weighted_squares(const X<T>& x) {
    T sum = kW[0] * (x[0] * x[0]);
    for (int k = 1; k < 4; ++k) sum += kW[k] * (x[k] * x[k]);
    return sum;
  }
};

}  // namespace cart_pole
