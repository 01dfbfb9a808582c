// SPDX-License-Identifier: BSD-2-Clause
// A second model on the OCP layer, written outside lib/ as a user would: a
// unicycle drives from a fixed start to a target, around a round obstacle,
// within a lane.
//
// Kinematics (a point with heading theta and forward speed v, no slip):
//   px' = v cos(theta),  py' = v sin(theta),  theta' = omega,  v' = a,
// state x = (px, py, theta, v), controls u = (a, omega).
// Cost: effort sum_i dt (a_i^2 + omega_i^2) / 2, and a terminal penalty
// W/2 |p_N - target|^2 + W/2 v_N^2 that makes the car arrive and stop.
// Path constraint: outside the obstacle, |p_i - c|^2 >= r^2 (i < N).
// Bounds: the lane -1 <= py <= 1.5, the speed 0 <= v <= 1.5, and the
// controls |a| <= 1 m/s^2, |omega| <= 1.5 rad/s. The start is fixed: x0 is a
// runtime value, as a measured state in a controller. Scalar: the type it
// computes in (the constants are in it, so a float instance stays float).
#pragma once

#include <array>
#include <cmath>
#include <concepts>

#include "sailopt/ocp/problem.hpp"

namespace unicycle {

using sailopt::Values;

template <std::floating_point ScalarType = double>
struct BasicProblem : sailopt::OcpDefaults<4, 2, 20, ScalarType> {
  using Base = sailopt::OcpDefaults<4, 2, 20, ScalarType>;
  using Scalar = ScalarType;
  using Stage = sailopt::Stage<0, Scalar>;
  using Status = typename Base::Status;
  using Base::kNx, Base::kNu, Base::kN;
  static constexpr int kNg = 1, kSubsteps = 2;
  static constexpr std::array<bool, kNx> kBoundedStates = {false, true, false, true};  // py, v

  static constexpr Scalar kDt = 0.25;                 // s
  static constexpr Scalar kTargetX = 5.0, kTargetY = 0.0;  // m
  static constexpr Scalar kObstacleX = 2.5, kObstacleY = 0.15, kRadius = 0.8;  // m
  static constexpr Scalar kTerminalWeight = 100.0;

  template <class T>
  Status dynamics(const Stage&, const Values<T, kNx>& x, const Values<T, kNu>& u, Values<T, kNx>& xdot) const {
    using std::cos;
    using std::sin;
    xdot[0] = x[3] * cos(x[2]);
    xdot[1] = x[3] * sin(x[2]);
    xdot[2] = u[1];
    xdot[3] = u[0];
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const Stage& s, const Values<T, kNx>&, const Values<T, kNu>& u) const {
    return (Scalar(0.5) * s.dt) * (u[0] * u[0] + u[1] * u[1]);
  }
  template <class T>
  T terminal_cost(const Stage&, const Values<T, kNx>& x) const {
    const T dx = x[0] - kTargetX, dy = x[1] - kTargetY;
    return (Scalar(0.5) * kTerminalWeight) * (dx * dx + dy * dy + x[3] * x[3]);
  }
  template <class T>
  void path_constraints(const Stage&, const Values<T, kNx>& x, const Values<T, kNu>&, Values<T, kNg>& g) const {
    const T dx = x[0] - kObstacleX, dy = x[1] - kObstacleY;
    g[0] = dx * dx + dy * dy;  // >= r^2
  }
  template <class Data>
  void defaults(Data& d) const {
    using S = Scalar;
    d.dt = kDt;
    d.x0.setZero();
    for (int i = 0; i <= kN; ++i) {
      d.x_lower[i] << -Data::kInf, S(-1.0), -Data::kInf, S(0.0);
      d.x_upper[i] << Data::kInf, S(1.5), Data::kInf, S(1.5);
      if (i == kN) break;
      d.u_lower[i] << S(-1.0), S(-1.5);
      d.u_upper[i] << S(1.0), S(1.5);
      d.g_lower[i][0] = kRadius * kRadius;
    }
  }
  // Accelerate, then brake, steering left first: a guess on the obstacle's
  // left (py > c_y) side, the side both solvers are then expected to keep.
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    using S = Scalar;
    for (int i = 0; i < kN; ++i) u[i] << S(i < kN / 2 ? 0.5 : -0.5), S(i < 4 ? 0.4 : i < 8 ? -0.4 : 0.0);
  }
};
using Problem = BasicProblem<double>;
using Stage = Problem::Stage;

}  // namespace unicycle
