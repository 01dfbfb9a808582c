// SPDX-License-Identifier: BSD-2-Clause
// The stage-wise optimal-control problem a user writes, and the runtime data
// that goes with it.
//
//   minimise    sum_{i<N} l_i(x_i, u_i, p) + l_N(x_N, p)
//   subject to  x_{i+1} = F(x_i, u_i, p)          F: RK4 on f, or a discrete map
//               xl_i <= x_i <= xu_i,  ul_i <= u_i <= uu_i
//               gl_i <= g_i(x_i, u_i, p) <= gu_i   (i < N, kNg rows per stage)
//               x_0 = x0 (fixed), or C0 x_0 + CN x_N = r (free x_0, kNc rows)
//
// A problem is a type with compile-time sizes and scalar-generic functions
// (templated on T, so that double and the AD jets run the same code); the
// concept OcpProblem states what it must provide. Sizes: kNx states, kNu
// controls, kNp runtime parameters, kN intervals.
#pragma once

#include <Eigen/Core>
#include <array>
#include <concepts>
#include <limits>

#include "sailopt/core/jet.hpp"

namespace sailopt {

enum class InitialState : unsigned char {
  kFixed,  // x_0 is a runtime value (a measured state): dz_0 leaves the QP
  kFree,   // x_0 is a decision variable, tied to x_N by the coupling rows
};

enum class Integrator : unsigned char {
  kRk4,       // F = kSubsteps classical RK4 steps of length dt / kSubsteps on dynamics()
  kDiscrete,  // F = discrete_step(), the user's own map
};

// One term of a coupling row: coefficient * x_node[component], node 0 or N.
struct CouplingTerm {
  int row;
  bool at_end;  // false: x_0, true: x_N
  int component;
  double coefficient;
};

// Values of any scalar type, one per state, control, parameter or constraint.
template <class T, int kSize>
using Values = std::array<T, static_cast<std::size_t>(kSize)>;

// A jet type to check the concepts with: models must be generic in T.
using ConceptJet = Jet<2, true>;

namespace detail {
template <class P, class T>
concept StageFunctionsFor =
    requires(const P& p, int i, const Values<T, P::kNx>& x, const Values<T, P::kNu>& u,
             const Values<double, P::kNp>& par, Values<T, P::kNx>& out, Values<T, P::kNg>& g) {
      { p.stage_cost(i, x, u, par) } -> std::convertible_to<T>;
      { p.terminal_cost(x, par) } -> std::convertible_to<T>;
      { p.path_constraints(i, x, u, par, g) } -> std::same_as<void>;
    };
template <class P, class T>
concept ContinuousFor = requires(const P& p, const Values<T, P::kNx>& x, const Values<T, P::kNu>& u,
                                 const Values<double, P::kNp>& par, Values<T, P::kNx>& out) {
  { p.dynamics(x, u, par, out) } -> std::same_as<typename P::Status>;
};
template <class P, class T>
concept DiscreteFor = requires(const P& p, const Values<T, P::kNx>& x, const Values<T, P::kNu>& u,
                               const Values<double, P::kNp>& par, double dt, Values<T, P::kNx>& out) {
  { p.discrete_step(x, u, par, dt, out) } -> std::same_as<typename P::Status>;
};
template <class P, class T>
concept StepFor = (P::kIntegrator == Integrator::kRk4 && ContinuousFor<P, T>) ||
                  (P::kIntegrator == Integrator::kDiscrete && DiscreteFor<P, T>);
}  // namespace detail

// What a user's problem type provides:
//   static constexpr int kNx, kNu, kNp, kN, kNg, kNc, kSubsteps;
//   static constexpr InitialState kInitialState;  Integrator kIntegrator;
//   static constexpr std::array<bool, kNx + kNu> kSeeded: the inputs (x, u)
//     in which some stage function is nonlinear. The others must enter F,
//     l_i and g_i affinely with constant coefficients (positions in the
//     sailboat): they get first derivatives only, which makes AD cheaper.
//   static constexpr std::array<bool, kNx> kBoundedStates: the components
//     that may carry bounds at nodes 1..N (each becomes a QP row per node).
//   static constexpr std::array<CouplingTerm, K> kCoupling (free x_0).
//   enum class Status { kOk, ..., kNonFinite, ... }: the model's status.
//   Status dynamics(x, u, p, xdot) or Status discrete_step(x, u, p, dt, next);
//   T stage_cost(i, x, u, p); T terminal_cost(x, p);
//   void path_constraints(i, x, u, p, g)  (g has kNg entries; may be empty);
//   void defaults(OcpData<P>&): dt, bounds, parameters, x0, coupling rhs;
//   void initial_guess(x0, controls): the guess the NLP simulates forward.
// Optional: S check() const, the problem's own constants (a model's
//   parameters); a value-initialised S means valid, any other value names
//   what is not, and ShootingNlp::check() then returns kBadModel.
template <class P>
concept OcpProblem =
    requires {
      requires P::kNx >= 1 && P::kNu >= 1 && P::kNp >= 0 && P::kN >= 1;
      requires P::kNg >= 0 && P::kNc >= 0 && P::kSubsteps >= 1;
      requires P::kInitialState == InitialState::kFixed || P::kInitialState == InitialState::kFree;
      requires P::kIntegrator == Integrator::kRk4 || P::kIntegrator == Integrator::kDiscrete;
      { P::kSeeded } -> std::convertible_to<std::array<bool, P::kNx + P::kNu>>;
      { P::kBoundedStates } -> std::convertible_to<std::array<bool, P::kNx>>;
      { P::kCoupling[0] } -> std::convertible_to<CouplingTerm>;
      { P::Status::kOk };
      { P::Status::kNonFinite };
    } && detail::StepFor<P, double> && detail::StepFor<P, ConceptJet> &&
    detail::StageFunctionsFor<P, double> && detail::StageFunctionsFor<P, ConceptJet>;

// The runtime data of a problem instance: the grid, the bounds, the
// parameters and the boundary values. Infinite bounds mean "none".
template <class P>
struct OcpData {
  using StateVec = Eigen::Matrix<double, P::kNx, 1>;
  using ControlVec = Eigen::Matrix<double, P::kNu, 1>;
  using PathVec = Eigen::Matrix<double, P::kNg, 1>;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  double dt = 0.0;                             // interval length, s
  Values<double, P::kNp> parameters{};          // p
  StateVec x0 = StateVec::Zero();               // the fixed initial state (kFixed)
  std::array<StateVec, P::kN + 1> x_lower, x_upper;
  std::array<ControlVec, P::kN> u_lower, u_upper;
  std::array<PathVec, P::kN> g_lower, g_upper;
  Eigen::Matrix<double, P::kNc, 1> coupling_rhs = Eigen::Matrix<double, P::kNc, 1>::Zero();

  OcpData() {
    x_lower.fill(StateVec::Constant(-kInf));
    x_upper.fill(StateVec::Constant(kInf));
    u_lower.fill(ControlVec::Constant(-kInf));
    u_upper.fill(ControlVec::Constant(kInf));
    g_lower.fill(PathVec::Constant(-kInf));
    g_upper.fill(PathVec::Constant(kInf));
  }
};

// Why an OcpData is refused (ShootingNlp::check).
enum class OcpDataStatus : unsigned char {
  kOk,
  kBadStep,           // dt not finite and positive
  kBadParameter,      // a parameter or x0 not finite
  kBadBound,          // NaN bound, lower > upper, or lower = +inf / upper = -inf
  kUnmaskedBound,     // a finite bound at nodes 1..N on a state outside kBoundedStates
  kBadCoupling,       // coupling right-hand side not finite
  kBadModel,          // the problem's own check() refused its constants (problem().check() says which)
};

constexpr const char* to_string(OcpDataStatus s) {
  switch (s) {
    case OcpDataStatus::kOk: return "ok";
    case OcpDataStatus::kBadStep: return "bad_step";
    case OcpDataStatus::kBadParameter: return "bad_parameter";
    case OcpDataStatus::kBadBound: return "bad_bound";
    case OcpDataStatus::kUnmaskedBound: return "unmasked_bound";
    case OcpDataStatus::kBadCoupling: return "bad_coupling";
    case OcpDataStatus::kBadModel: return "bad_model";
  }
  return "unknown";
}

}  // namespace sailopt
