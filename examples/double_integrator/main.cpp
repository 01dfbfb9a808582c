// SPDX-License-Identifier: BSD-2-Clause
// A new model and OCP in one file, outside lib/: a cart on a rail (position,
// velocity; force as control) brought from a measured state to rest at the
// origin with least effort. README.md shows this file.
#include <array>
#include <cstdio>
#include <memory>

#include "sailopt/ocp/solver.hpp"

template <class Scalar = double>  // float: the whole solve in single precision
struct Cart : sailopt::OcpDefaults<2, 1, 20, Scalar> {
  // x = (position m, velocity m/s), u = force N, 20 intervals; no parameters.
  using Status = sailopt::DefaultStatus;
  using Stage = sailopt::Stage<0, Scalar>;
  static constexpr std::array<bool, 2> kBoundedStates = {false, true};  // speed limit
  static constexpr Scalar kMass = 2.0;  // kg; constants in Scalar, so a float Cart computes in float

  template <class T>  // p' = v, v' = F / m
  Status dynamics(const Stage&, const std::array<T, 2>& x, const std::array<T, 1>& u, std::array<T, 2>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0] * (Scalar(1) / kMass);
    return Status::kOk;
  }
  template <class T>  // the running cost per second, times the interval length
  T stage_cost(const Stage& s, const std::array<T, 2>& x, const std::array<T, 1>& u) const {
    return s.dt * (Scalar(0.1) * (x[0] * x[0]) + Scalar(0.01) * (u[0] * u[0]));
  }
  template <class T>
  T terminal_cost(const Stage&, const std::array<T, 2>& x) const {
    return Scalar(10) * (x[0] * x[0] + x[1] * x[1]);
  }
  template <class Data>
  void defaults(Data& d) const {
    d.dt = Scalar(0.1);
    d.x0 << 1, 0;  // the measured state: 1 m out, at rest
    for (auto& v : d.x_lower) v[1] = -1;  // |v| <= 1 m/s
    for (auto& v : d.x_upper) v[1] = 1;
    for (auto& f : d.u_lower) f[0] = -5;  // |F| <= 5 N
    for (auto& f : d.u_upper) f[0] = 5;
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui.setZero();
  }
};

int main() {
  using Nlp = sailopt::ShootingNlp<Cart<>>;
  Nlp nlp;
  Nlp::Vector x0;
  if (!nlp.initial_guess(x0)) return 1;
  auto sqp = std::make_unique<sailopt::OcpSqp<Nlp>>();  // large: not on the stack
  const auto& r = sqp->solve(nlp, x0);
  std::printf("%s after %d iterations\nobjective = %.12g\nfinal position = %.9f m\n", sailopt::to_string(r.status),
              r.iterations, r.objective, r.x[Nlp::state_index(Nlp::kN, 0)]);
  return r.solved() ? 0 : 1;
}
