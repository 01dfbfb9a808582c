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
#include <tuple>

#include "sailopt/core/jet.hpp"
#include "sailopt/core/nlp.hpp"

namespace sailopt {

template <class P>
struct OcpData;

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

// The scalar a problem computes in: its member type Scalar (OcpDefaults'
// fourth parameter), double if it has none, as for an NLP. The whole OCP
// layer (data, derivatives, QP, SQP, controller) runs in it: on a
// single-precision FPU one double operand anywhere is a library call.
template <class P>
using ProblemScalar = NlpScalar<P>;

// Where a stage function is evaluated: the one home of the grid and the
// parameters (OcpData), so that a run-time change of data().dt or of the
// parameters reaches the dynamics, the costs and the rows alike. Both are in
// the problem's scalar, so a float model computes in float.
template <int kNp, std::floating_point Scalar = double>
struct Stage {
  int index;                     // i = 0..N-1, or N for the terminal cost
  Scalar dt;                     // the interval length, s (OcpData::dt)
  const Values<Scalar, kNp>& p;  // the runtime parameters (OcpData::parameters)
};
template <class P>
using StageOf = Stage<P::kNp, ProblemScalar<P>>;

// The default model status: evaluation succeeded, or produced a non-finite value.
enum class DefaultStatus : unsigned char { kOk, kNonFinite };

constexpr const char* to_string(DefaultStatus s) { return s == DefaultStatus::kOk ? "ok" : "non_finite"; }

// The members most problems leave trivial, as a base a model derives from:
//   struct Cart : sailopt::OcpDefaults<2, 1, 20> { ... };
// declares kNx = 2 states, kNu = 1 control and kN = 20 intervals (and the
// scalar, double unless a fourth argument says float), and
// defaults to no parameters, no path rows, no coupling rows, one RK4 substep,
// a fixed (measured) x_0, every input seeded, no bounded states and the
// status DefaultStatus. A model redeclares any of them (its own hides the
// base's) and writes dynamics (or discrete_step), stage_cost,
// terminal_cost, defaults and initial_guess; path_constraints when kNg > 0.
template <int kStates, int kControls, int kIntervals, std::floating_point ScalarType = double>
struct OcpDefaults {
  using Scalar = ScalarType;
  static constexpr int kNx = kStates, kNu = kControls, kN = kIntervals;
  static constexpr int kNp = 0, kNg = 0, kNc = 0, kSubsteps = 1;
  static constexpr InitialState kInitialState = InitialState::kFixed;
  static constexpr Integrator kIntegrator = Integrator::kRk4;
  static constexpr std::array<bool, kNx + kNu> kSeeded = [] {
    std::array<bool, kNx + kNu> all{};
    all.fill(true);
    return all;
  }();
  static constexpr std::array<bool, kNx> kBoundedStates{};
  static constexpr std::array<CouplingTerm, 0> kCoupling{};
  using Status = DefaultStatus;

  template <class S, class X, class U, class G>
  void path_constraints(const S&, const X&, const U&, G&) const {
    static_assert(std::tuple_size_v<G> == 0, "OcpProblem: kNg > 0 needs path_constraints(stage, x, u, g)");
  }
};

// A jet type to check the concepts with: models must be generic in T.
template <class P>
using ConceptJet = Jet<2, true, 2, ProblemScalar<P>>;

namespace detail {
template <class P, class T>
concept StageFunctionsFor =
    requires(const P& p, const StageOf<P>& s, const Values<T, P::kNx>& x, const Values<T, P::kNu>& u,
             Values<T, P::kNg>& g) {
      { p.stage_cost(s, x, u) } -> std::convertible_to<T>;
      { p.terminal_cost(s, x) } -> std::convertible_to<T>;
      { p.path_constraints(s, x, u, g) } -> std::same_as<void>;
    };
template <class P, class T>
concept StepFor = requires(const P& p, const StageOf<P>& s, const Values<T, P::kNx>& x,
                           const Values<T, P::kNu>& u, Values<T, P::kNx>& out) {
  requires(P::kIntegrator == Integrator::kRk4 && requires {
            { p.dynamics(s, x, u, out) } -> std::same_as<typename P::Status>;
          }) || (P::kIntegrator == Integrator::kDiscrete && requires {
            { p.discrete_step(s, x, u, out) } -> std::same_as<typename P::Status>;
          });
};
template <class P>
concept HasSizes = requires {
  requires P::kNx >= 1 && P::kNu >= 1 && P::kNp >= 0 && P::kN >= 1;
  requires P::kNg >= 0 && P::kNc >= 0 && P::kSubsteps >= 1;
};
template <class P>
concept HasChoices = requires {
  requires P::kInitialState == InitialState::kFixed || P::kInitialState == InitialState::kFree;
  requires P::kIntegrator == Integrator::kRk4 || P::kIntegrator == Integrator::kDiscrete;
};
template <class P>
concept HasMasks = requires {
  { P::kSeeded } -> std::convertible_to<std::array<bool, P::kNx + P::kNu>>;
  { P::kBoundedStates } -> std::convertible_to<std::array<bool, P::kNx>>;
  { P::kCoupling[0] } -> std::convertible_to<CouplingTerm>;
};
template <class P>
concept HasStatus = requires {
  { P::Status::kOk };
  { P::Status::kNonFinite };
};
template <class P>
concept GuessesTrajectory = requires(const P& p, std::array<Eigen::Matrix<ProblemScalar<P>, P::kNx, 1>, P::kN + 1>& x,
                                     std::array<Eigen::Matrix<ProblemScalar<P>, P::kNu, 1>, P::kN>& u) {
  p.initial_trajectory(x, u);
};
template <class P>
concept HasGuesses = requires(const P& p, OcpData<P>& d) {
  p.defaults(d);
} && (GuessesTrajectory<P> || requires(const P& p, Eigen::Matrix<ProblemScalar<P>, P::kNx, 1>& x0,
                                       std::array<Eigen::Matrix<ProblemScalar<P>, P::kNu, 1>, P::kN>& u) {
  p.initial_guess(x0, u);
});
}  // namespace detail

// What a user's problem type provides (OcpDefaults supplies the trivial ones):
//   static constexpr int kNx, kNu, kNp, kN, kNg, kNc, kSubsteps;
//   static constexpr InitialState kInitialState;  Integrator kIntegrator;
//   static constexpr std::array<bool, kNx + kNu> kSeeded: the inputs (x, u)
//     in which some stage function is nonlinear. The others must enter F,
//     l_i and g_i affinely with constant coefficients (positions in the
//     sailboat): they get first derivatives only, which makes AD cheaper.
//     check_derivatives (ocp/derivative_check.hpp) tells a wrong mask.
//   static constexpr std::array<bool, kNx> kBoundedStates: the components
//     that may carry bounds at nodes 1..N (each becomes a QP row per node).
//   static constexpr std::array<CouplingTerm, K> kCoupling (free x_0).
//   enum class Status { kOk, ..., kNonFinite, ... }: the model's status.
// Every function takes the Stage s (its index, s.dt, the parameters s.p):
//   Status dynamics(s, x, u, xdot) or Status discrete_step(s, x, u, next);
//   T stage_cost(s, x, u); T terminal_cost(s, x)  (s.index = N);
//   void path_constraints(s, x, u, g)  (g has kNg entries; with x_0 fixed
//     a stage-0 row with no derivative in u_0 is a constant of the QP and
//     left out of it, its value still in the feasibility residual; rows
//     and state bounds may be made soft, ocp/soft.hpp);
//   void defaults(OcpData<P>&): dt, bounds, parameters, x0, coupling rhs;
//   void initial_guess(x0, controls): the guess the NLP simulates forward,
//     or void initial_trajectory(states, controls): a guess of every node's
//     state (x_0..x_N, x_0 replaced by data().x0 if fixed) and the controls,
//     taken as it is (multiple shooting's lifting: a path around an
//     obstacle need not be a simulated one).
// Optional: S check() const, the problem's own constants (a model's
//   parameters); a value-initialised S means valid, any other value names
//   what is not, and ShootingNlp::check() then returns kBadModel.
template <class P>
concept OcpProblem = detail::HasSizes<P> && detail::HasChoices<P> && detail::HasMasks<P> &&
                     detail::HasStatus<P> && detail::StepFor<P, ProblemScalar<P>> && detail::StepFor<P, ConceptJet<P>> &&
                     detail::StageFunctionsFor<P, ProblemScalar<P>> && detail::StageFunctionsFor<P, ConceptJet<P>> &&
                     detail::HasGuesses<P>;

// The same requirements one by one, each with a message that names it:
// ShootingNlp asserts this first, so a model missing a member is told which.
template <class P>
constexpr bool check_problem() {
  static_assert(detail::HasSizes<P>,
                "OcpProblem: needs static constexpr int kNx >= 1, kNu >= 1, kN >= 1, kNp >= 0, kNg >= 0, "
                "kNc >= 0, kSubsteps >= 1 (derive from sailopt::OcpDefaults<kNx, kNu, kN> for the trivial ones)");
  static_assert(detail::HasChoices<P>, "OcpProblem: needs kInitialState (InitialState) and kIntegrator (Integrator)");
  static_assert(detail::HasMasks<P>,
                "OcpProblem: needs std::array<bool, kNx + kNu> kSeeded, std::array<bool, kNx> kBoundedStates "
                "and std::array<CouplingTerm, K> kCoupling");
  static_assert(detail::HasStatus<P>, "OcpProblem: needs an enum Status with kOk and kNonFinite");
  static_assert(detail::StepFor<P, ProblemScalar<P>> && detail::StepFor<P, ConceptJet<P>>,
                "OcpProblem: needs template <class T> Status dynamics(const Stage<kNp, Scalar>&, const Values<T, kNx>& x, "
                "const Values<T, kNu>& u, Values<T, kNx>& xdot) const (kRk4), or discrete_step with the same "
                "arguments (kDiscrete), for any scalar T");
  static_assert(detail::StageFunctionsFor<P, ProblemScalar<P>> && detail::StageFunctionsFor<P, ConceptJet<P>>,
                "OcpProblem: needs template <class T> T stage_cost(const Stage<kNp, Scalar>&, x, u) const, "
                "T terminal_cost(const Stage<kNp>&, x) const and void path_constraints(const Stage<kNp>&, x, u, "
                "Values<T, kNg>& g) const, for any scalar T");
  static_assert(detail::HasGuesses<P>,
                "OcpProblem: needs void defaults(OcpData<P>&) const and void initial_guess(StateVec& x0, "
                "std::array<ControlVec, kN>& u) const (or initial_trajectory(std::array<StateVec, kN + 1>&, "
                "std::array<ControlVec, kN>&))");
  return OcpProblem<P>;
}

// The runtime data of a problem instance, in its scalar: the grid, the
// bounds, the parameters and the boundary values. Infinite bounds mean "none".
template <class P>
struct OcpData {
  using Scalar = ProblemScalar<P>;
  using StateVec = Eigen::Matrix<Scalar, P::kNx, 1>;
  using ControlVec = Eigen::Matrix<Scalar, P::kNu, 1>;
  using PathVec = Eigen::Matrix<Scalar, P::kNg, 1>;
  static constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();

  Scalar dt = 0;                                // interval length, s
  Values<Scalar, P::kNp> parameters{};          // p
  StateVec x0 = StateVec::Zero();               // the fixed initial state (kFixed)
  std::array<StateVec, P::kN + 1> x_lower, x_upper;
  std::array<ControlVec, P::kN> u_lower, u_upper;
  std::array<PathVec, P::kN> g_lower, g_upper;
  Eigen::Matrix<Scalar, P::kNc, 1> coupling_rhs = Eigen::Matrix<Scalar, P::kNc, 1>::Zero();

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
