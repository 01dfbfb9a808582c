// SPDX-License-Identifier: BSD-2-Clause
// The paper's three problems (sections IV, V and the appendix; "The
// problems") as OcpProblems, with the figures the paper reports.
//
//   close-hauled  N = 1,  dt = 0.1 s, minimise -v_{z,x,N} (32), constraints (29)-(31), (33)
//   tack7/tack10  N = 7/10, dt = 0.3 s, minimise -p_{z,x,N} (45) (erratum E2),
//                 constraints (40)-(44), (47) (erratum E3: |gamma_i| <= phi_l)
// State (gamma, px, py, vx, vy), controls (omega, alpha), parameters the true
// wind (wind_x, wind_y). Every path constraint is a bound; the boundary
// conditions are coupling rows between x_0 and x_N. Scalar: the type the
// problem computes in (float: the whole solve in single precision).
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "sailopt/models/sailboat/model.hpp"
#include "sailopt/ocp/problem.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"
#include "sailopt/ocp/solver.hpp"

namespace sailopt {

enum class Manoeuvre : unsigned char { kCloseHauled, kTack };

namespace detail {
template <Manoeuvre kManoeuvre>
constexpr auto paper_coupling() {
  if constexpr (kManoeuvre == Manoeuvre::kCloseHauled) {
    return std::array<CouplingTerm, 8>{{
        {0, false, kPx, 1.0},                          // (29) p_{z,0} = 0
        {1, false, kPy, 1.0},
        {2, false, kVx, 1.0}, {2, true, kVx, -1.0},    // (30) v_{z,0} - v_{z,N} = 0
        {3, false, kVy, 1.0}, {3, true, kVy, -1.0},
        {4, false, kGamma, 1.0}, {4, true, kGamma, -1.0},  // (31)
    }};
  } else {
    return std::array<CouplingTerm, 10>{{
        {0, false, kPx, 1.0},                          // (40) p_{z,0} = 0
        {1, false, kPy, 1.0},
        {2, false, kPy, 1.0}, {2, true, kPy, -1.0},    // (41)
        {3, false, kVx, 1.0}, {3, true, kVx, -1.0},    // (42)
        {4, false, kVy, 1.0}, {4, true, kVy, 1.0},     // (43)
        {5, false, kGamma, 1.0}, {5, true, kGamma, 1.0},  // (44)
    }};
  }
}
}  // namespace detail

template <int kIntervals, Manoeuvre kManoeuvre, std::floating_point ScalarType = double>
struct PaperProblem : OcpDefaults<kStateDim, kControlDim, kIntervals, ScalarType> {
  using Scalar = ScalarType;
  static constexpr int kNx = kStateDim, kNu = kControlDim, kNp = 2, kN = kIntervals;
  static constexpr Manoeuvre kKind = kManoeuvre;
  static constexpr InitialState kInitialState = InitialState::kFree;
  // Positions enter only through (4), p' = v: affinely, with constant coefficients.
  static constexpr std::array<bool, kNx + kNu> kSeeded = {true, false, false, true, true, true, true};
  static constexpr std::array<bool, kNx> kBoundedStates = {true, false, false, false, false};  // gamma
  static constexpr auto kCoupling = detail::paper_coupling<kManoeuvre>();
  static constexpr int kNc = kManoeuvre == Manoeuvre::kCloseHauled ? 5 : 6;
  using Status = ModelStatus;

  Scalar dt;  // s
  BasicModelParams<Scalar> params;

  // The paper's step (36), (50) and parameters (21)-(28) by default.
  PaperProblem(Scalar step = Scalar(kManoeuvre == Manoeuvre::kCloseHauled ? 0.1 : 0.3),  // NOLINT: Tack10 ocp(0.3)
               const BasicModelParams<Scalar>& p = kPaperParamsIn<Scalar>)
      : dt(step), params(p) {}

  // The model's constants (ShootingNlp::check() calls it first).
  ParamsStatus check() const { return check_params(params); }

  template <class T>
  Status dynamics(const Stage<kNp, Scalar>& s, const State<T>& x, const Control<T>& u, State<T>& xdot) const {
    return sailopt::dynamics(x, u, params, BasicWind<Scalar>{s.p[0], s.p[1]}, xdot);
  }
  template <class T>
  T stage_cost(const Stage<kNp, Scalar>&, const State<T>&, const Control<T>&) const {
    return T(Scalar(0));
  }
  // -v_{z,x,N} (32), or -p_{z,x,N} (45) with erratum E2.
  template <class T>
  T terminal_cost(const Stage<kNp, Scalar>&, const State<T>& x) const {
    return -x[kManoeuvre == Manoeuvre::kCloseHauled ? kVx : kPx];
  }

  // dt, the wind (26), and the bounds (33)/(47): |omega| <= omega_l,
  // |alpha| <= phi_l, |gamma_i| <= phi_l at every node (erratum E3).
  template <class Data>
  void defaults(Data& d) const {
    d.dt = dt;
    d.parameters = {params.wind_x, params.wind_y};
    for (int i = 0; i <= kN; ++i) {
      d.x_lower[i][kGamma] = -params.angle_limit;
      d.x_upper[i][kGamma] = params.angle_limit;
      if (i == kN) break;
      d.u_lower[i] << -params.turn_rate_limit, -params.angle_limit;
      d.u_upper[i] << params.turn_rate_limit, params.angle_limit;
    }
  }

  // Appendix A (53)-(57) and B (59)-(63): x_0 and the controls as printed
  // (the NLP simulates the later states, (58) and (64)). Appendix B starts
  // from the close-hauled optimum; the paper's printed (37)-(39) are used,
  // so that the tack guesses do not depend on another solve.
  template <class StateVec, class Controls>
  void initial_guess(StateVec& x0, Controls& u) const {
    // Computed in double and rounded once: the guess is set up once per solve.
    x0.setZero();
    if constexpr (kManoeuvre == Manoeuvre::kCloseHauled) {
      x0[kGamma] = Scalar(deg_to_rad(-0.75));  // (53)
      x0[kVx] = Scalar(2.0);                   // (55)
      x0[kVy] = Scalar(2.0);
      for (auto& ui : u) ui << Scalar(0.0), Scalar(deg_to_rad(5.0));  // (56), (57)
    } else {
      x0[kGamma] = Scalar(deg_to_rad(-0.3922));  // (59) with (39)
      x0[kVx] = Scalar(4.6432);                  // (61) with (37)
      x0[kVy] = Scalar(3.8115);
      for (int i = 0; i < kN; ++i) {
        const double phase = (i + 1) * std::numbers::pi / kN;
        u[i] << Scalar(-deg_to_rad(0.6) * std::cos(phase)),  // (62)
            Scalar(deg_to_rad(9.6073) * std::sin(phase));    // (63) with (38)
      }
    }
  }
};

template <int kIntervals, Manoeuvre kManoeuvre, class Scalar = double>
using PaperNlp = ShootingNlp<PaperProblem<kIntervals, kManoeuvre, Scalar>>;
template <class Scalar = double>
using CloseHauledIn = PaperNlp<1, Manoeuvre::kCloseHauled, Scalar>;
template <class Scalar = double>
using Tack7In = PaperNlp<7, Manoeuvre::kTack, Scalar>;
template <class Scalar = double>
using Tack10In = PaperNlp<10, Manoeuvre::kTack, Scalar>;
using CloseHauled = CloseHauledIn<>;
using Tack7 = Tack7In<>;
using Tack10 = Tack10In<>;

// The paper's reported figure: v_{z,x,N}, or p_{z,x,N} / (N dt) for a tack (51)-(52).
template <class Nlp>
typename Nlp::Scalar vmg(const Nlp& nlp, const typename Nlp::Vector& x) {
  constexpr int n = Nlp::kN;
  if constexpr (Nlp::Problem::kKind == Manoeuvre::kCloseHauled) return x[Nlp::state_index(n, kVx)];
  return x[Nlp::state_index(n, kPx)] / (n * nlp.dt());
}

struct Scenario {
  const char* name;
  int intervals;
  double dt;             // s, (36) and (50)
  double paper_vmg;      // m/s: (37) v_x; (51), (52) p_x,N / (N dt)
  int paper_iterations;  // fmincon SQP iterations the paper reports
};

inline constexpr Scenario kCloseHauledScenario{"close-hauled", 1, 0.1, 4.6432, 18};
inline constexpr Scenario kTack7Scenario{"tack7", 7, 0.3, 4.2553, 49};
inline constexpr Scenario kTack10Scenario{"tack10", 10, 0.3, 4.4115, 64};

// Calls visit.template operator()<Nlp>(scenario) for each problem, in order.
template <class Scalar = double, class Visitor>
void for_each_scenario(Visitor&& visit) {
  visit.template operator()<CloseHauledIn<Scalar>>(kCloseHauledScenario);
  visit.template operator()<Tack7In<Scalar>>(kTack7Scenario);
  visit.template operator()<Tack10In<Scalar>>(kTack10Scenario);
}

}  // namespace sailopt
