// SPDX-License-Identifier: BSD-2-Clause
// A new model and OCP in one file, outside lib/: a cart on a rail (position,
// velocity; force as control) brought from a measured state to rest at the
// origin with least effort. README.md shows this file.
#include <array>
#include <cstdio>
#include <memory>

#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"

struct Cart {
  // x = (position m, velocity m/s), u = force N, no parameters, 20 intervals.
  static constexpr int kNx = 2, kNu = 1, kNp = 0, kN = 20, kNg = 0, kNc = 0, kSubsteps = 1;
  static constexpr sailopt::InitialState kInitialState = sailopt::InitialState::kFixed;
  static constexpr sailopt::Integrator kIntegrator = sailopt::Integrator::kRk4;
  static constexpr std::array<bool, 3> kSeeded = {true, true, true};     // inputs in quadratic terms
  static constexpr std::array<bool, 2> kBoundedStates = {false, true};  // speed limit
  static constexpr std::array<sailopt::CouplingTerm, 0> kCoupling{};
  enum class Status { kOk, kNonFinite };
  static constexpr double kMass = 2.0;  // kg

  template <class T>  // p' = v, v' = F / m
  Status dynamics(const std::array<T, 2>& x, const std::array<T, 1>& u, const std::array<double, 0>&,
                  std::array<T, 2>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0] * (1.0 / kMass);
    return Status::kOk;
  }
  template <class T>
  T stage_cost(int, const std::array<T, 2>& x, const std::array<T, 1>& u, const std::array<double, 0>&) const {
    return 0.01 * (x[0] * x[0]) + 0.001 * (u[0] * u[0]);
  }
  template <class T>
  T terminal_cost(const std::array<T, 2>& x, const std::array<double, 0>&) const {
    return 10.0 * (x[0] * x[0] + x[1] * x[1]);
  }
  template <class T>
  void path_constraints(int, const std::array<T, 2>&, const std::array<T, 1>&, const std::array<double, 0>&,
                        std::array<T, 0>&) const {}
  template <class Data>
  void defaults(Data& d) const {
    d.dt = 0.1;
    d.x0 << 1.0, 0.0;  // the measured state: 1 m out, at rest
    for (auto& v : d.x_lower) v[1] = -1.0;  // |v| <= 1 m/s
    for (auto& v : d.x_upper) v[1] = 1.0;
    for (auto& f : d.u_lower) f[0] = -5.0;  // |F| <= 5 N
    for (auto& f : d.u_upper) f[0] = 5.0;
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui.setZero();
  }
};

int main() {
  using Nlp = sailopt::ShootingNlp<Cart>;
  Nlp nlp;
  Nlp::Vector x0;
  if (!nlp.initial_guess(x0)) return 1;
  auto sqp = std::make_unique<sailopt::Sqp<Nlp, sailopt::CondensedSubproblem<Nlp>>>();  // large: not on the stack
  const auto& r = sqp->solve(nlp, x0);
  std::printf("%s after %d iterations\nobjective = %.12g\nfinal position = %.9f m\n", sailopt::to_string(r.status),
              r.iterations, r.objective, r.x[Nlp::state_index(Cart::kN, 0)]);
  return r.solved() ? 0 : 1;
}
