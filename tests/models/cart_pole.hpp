// The pendulum on a cart (acados' example model, written on the OCP layer
// as a user would), for the structured QP's tests and benchmark: swing the
// pole up from hanging down and hold it, with the horizon a template
// parameter.
//
// Dynamics (cart mass M, pole mass m, length l, force F on the cart):
//   p' = v,  theta' = w,
//   v' = (-m l sin(theta) w^2 + m g cos(theta) sin(theta) + F) / (M + m - m cos(theta)^2),
//   w' = (-m l cos(theta) sin(theta) w^2 + F cos(theta) + (M + m) g sin(theta))
//        / (l (M + m - m cos(theta)^2)),
// theta = 0 upright. State x = (p, theta, v, w), control u = F.
// Cost: dt/2 (x'Q x + R F^2), terminal x'Q_N x / 2 (the upright rest);
// bounds |F| <= 80 N and |p| <= 2 m (a track); no path rows.
#pragma once

#include <array>
#include <cmath>

#include "sailopt/ocp/problem.hpp"

namespace cart_pole {

using sailopt::Values;

enum class Status { kOk, kNonFinite };
constexpr const char* to_string(Status s) { return s == Status::kOk ? "ok" : "non_finite"; }

template <int kHorizon>
struct Problem {
  static constexpr int kNx = 4, kNu = 1, kNp = 0, kN = kHorizon, kNg = 0, kNc = 0, kSubsteps = 2;
  static constexpr sailopt::InitialState kInitialState = sailopt::InitialState::kFixed;
  static constexpr sailopt::Integrator kIntegrator = sailopt::Integrator::kRk4;
  static constexpr std::array<bool, kNx + kNu> kSeeded = {true, true, true, true, true};
  static constexpr std::array<bool, kNx> kBoundedStates = {true, false, false, false};  // p
  static constexpr std::array<sailopt::CouplingTerm, 0> kCoupling{};
  using Status = cart_pole::Status;

  static constexpr double kCart = 1.0, kPole = 0.1, kLength = 0.8, kGravity = 9.81;
  static constexpr double kHorizonTime = 2.0;  // s, whatever N
  static constexpr double kDt = kHorizonTime / kHorizon;
  static constexpr std::array<double, kNx> kQ = {1e3, 1e3, 1e-2, 1e-2};
  static constexpr double kR = 1e-2, kForce = 80.0, kTrack = 2.0;

  template <class T>
  Status dynamics(const Values<T, kNx>& x, const Values<T, kNu>& u, const Values<double, kNp>&,
                  Values<T, kNx>& xdot) const {
    using std::cos;
    using std::sin;
    const T s = sin(x[1]), c = cos(x[1]);
    const T den = kCart + kPole - kPole * c * c;
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (-kPole * kLength * s * x[3] * x[3] + kPole * kGravity * c * s + u[0]) / den;
    xdot[3] = (-kPole * kLength * c * s * x[3] * x[3] + u[0] * c + (kCart + kPole) * kGravity * s) / (kLength * den);
    return Status::kOk;
  }
  template <class T>
  static T weighted(const Values<T, kNx>& x) {
    T v = T(0.0);
    for (int k = 0; k < kNx; ++k) v += kQ[k] * x[k] * x[k];
    return v;
  }
  template <class T>
  T stage_cost(int, const Values<T, kNx>& x, const Values<T, kNu>& u, const Values<double, kNp>&) const {
    return (0.5 * kDt) * (weighted(x) + kR * u[0] * u[0]);
  }
  template <class T>
  T terminal_cost(const Values<T, kNx>& x, const Values<double, kNp>&) const {
    return 0.5 * weighted(x);
  }
  template <class T>
  void path_constraints(int, const Values<T, kNx>&, const Values<T, kNu>&, const Values<double, kNp>&,
                        Values<T, kNg>&) const {}
  template <class Data>
  void defaults(Data& d) const {
    d.dt = kDt;
    d.x0 << 0.0, M_PI, 0.0, 0.0;  // hanging down
    for (int i = 0; i <= kN; ++i) {
      d.x_lower[i] << -kTrack, -Data::kInf, -Data::kInf, -Data::kInf;
      d.x_upper[i] << kTrack, Data::kInf, Data::kInf, Data::kInf;
      if (i == kN) break;
      d.u_lower[i] << -kForce;
      d.u_upper[i] << kForce;
    }
  }
  // At rest: the NLP simulates the hanging pole forward.
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui.setZero();
  }
};

}  // namespace cart_pole
