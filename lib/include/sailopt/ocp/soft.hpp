// SPDX-License-Identifier: BSD-2-Clause
// Soft constraints: a problem P with some of its path rows and state bounds
// relaxed by slacks under an exact (l1) penalty and an optional l2 one,
// as a problem of its own, Softened<P, Spec>, that every part of the OCP
// layer (ShootingNlp, the condensing, the SQP, the controller) solves as
// it solves P.
//
//   soft path row j (gl <= g_j <= gu):    gl - s <= g_j <= gu + s
//   soft state bound k at node i + 1:     xl - s <= F(x_i, u_i)_k <= xu + s
//   cost of stage i:                      l_i + sum_c (w1_c s_c + w2_c s_c^2 / 2)
//   slacks:                               s_c >= 0 in the constraint's stage
//                                         range, s_c = 0 outside it (hard there)
//
// Why a wrapper that adds slack controls and rows, and not slacks inside the
// shooting NLP and the QP: a slack is then an input of the stage like any
// control, so the NLP, the AD, the condensing, the SQP's KKT test, the
// controller's plan shift and warm start and the independent check all
// see it with no code of their own, and the sizes
// stay compile-time (kNu grows by one per soft constraint, kNg by the rows
// below). The cost is a slack per soft constraint and stage in the QP;
// acados' slacks, QP variables beside the stage's, would be cheaper only in
// a QP solver that exploits them.
// Why state bounds are softened on F(x_i, u_i), the state of node i + 1
// (a row of stage i), and not on x_{i+1} at stage i + 1: node N has no
// stage and no control, and its bounds are softened like the others. The
// row is x_{i+1}'s own once the continuity holds (and in every QP, whose
// linearised continuity is exact); it costs one more evaluation of F per
// stage in problems that soften a state bound.
// Why one slack per soft constraint, both sides: only one side can be
// violated at a time, so one slack with the two rows is the exact penalty of
// the two-sided constraint; a one-sided declaration needs one row.
// Exactness (Nocedal & Wright, theorem 17.3): where the hard problem has a
// local solution with multipliers below w1_c (per constraint and stage), it
// is a local solution of the soft one with zero slacks. With w1 too small
// the slack is used where the hard constraint would bind.
//
// Layout of the softened problem (what data() and a solution hold):
//   controls   (u of P, then one slack per entry of Spec::kSoft, in order)
//   rows       (the kNg rows of P, the soft ones with their slack: for kBoth
//              the upper side, gu + s; then, per entry of Spec::kSoft in
//              order, its further rows: kBoth path rows their lower side
//              (gl - s), soft state bounds their one or two sides)
//   bounds     as P's, except a soft state bound in its range (moved to its
//              rows) and the slacks' own (0 <= s, s = 0 outside the range).
// Softened::defaults builds that data from P's defaults; row() and slack()
// give the indices.
#pragma once

#include <Eigen/Core>
#include <array>
#include <concepts>
#include <limits>

#include "sailopt/ocp/problem.hpp"
#include "sailopt/ocp/stage.hpp"

namespace sailopt {

enum class SoftKind : unsigned char {
  kPathRow,  // path row `index` of P
  kState,    // the bounds of state component `index` of P
};
enum class SoftSide : unsigned char {
  kLower,  // only the lower bound is soft (an obstacle row g >= r^2)
  kUpper,  // only the upper bound
  kBoth,   // both, one slack for the two (a channel |py| <= W/2)
};

// One soft constraint: what is softened, which side, where, and its weights.
// first..last: the stages of a path row (0..N-1) or the nodes of a state
// bound (1..N) where it is soft; outside them it stays hard.
struct SoftConstraint {
  SoftKind kind;
  int index;
  SoftSide side;
  double l1;         // exact penalty per unit of slack and stage (the cost's unit per the row's)
  double l2 = 0.0;   // quadratic penalty w2 s^2 / 2 (0: none, the slack enters linearly)
  int first = 0;
  int last = std::numeric_limits<int>::max();
};

namespace detail {
constexpr int extra_rows(const SoftConstraint& c) {
  const int sides = c.side == SoftSide::kBoth ? 2 : 1;
  return c.kind == SoftKind::kState ? sides : sides - 1;
}
}  // namespace detail

// Spec: a type with static constexpr std::array<SoftConstraint, K> kSoft.
template <class P, class Spec>
struct Softened : P {
  using Scalar = ProblemScalar<P>;
  static constexpr auto kSoft = Spec::kSoft;
  static constexpr int kSlacks = static_cast<int>(kSoft.size());
  static constexpr int kNu = P::kNu + kSlacks;
  static constexpr int kNg = [] {
    int n = P::kNg;
    for (const SoftConstraint& c : kSoft) n += detail::extra_rows(c);
    return n;
  }();
  static constexpr bool kSoftensStates = [] {
    for (const SoftConstraint& c : kSoft)
      if (c.kind == SoftKind::kState) return true;
    return false;
  }();
  // A slack with an l2 weight is curved, one without enters linearly.
  static constexpr std::array<bool, P::kNx + kNu> kSeeded = [] {
    std::array<bool, P::kNx + kNu> s{};
    for (int k = 0; k < P::kNx + P::kNu; ++k) s[k] = P::kSeeded[k];
    for (int c = 0; c < kSlacks; ++c) s[P::kNx + P::kNu + c] = kSoft[c].l2 != 0.0;
    return s;
  }();
  static_assert(kSlacks > 0, "Softened: Spec::kSoft declares no soft constraint");
  static_assert([] {
    for (const SoftConstraint& c : kSoft) {
      const int size = c.kind == SoftKind::kPathRow ? P::kNg : P::kNx;
      if (c.index < 0 || c.index >= size || !(c.l1 >= 0.0) || !(c.l2 >= 0.0) || c.first > c.last) return false;
    }
    return true;
  }(), "Softened: a soft constraint names no row or state of P, or has a negative weight or an empty range");

  // P's controls, in the scalar of the softened problem's controls.
  template <class Controls>
  using OwnControls =
      std::array<Eigen::Matrix<typename Controls::value_type::Scalar, P::kNu, 1>, P::kN>;

  Softened() = default;
  explicit Softened(const P& problem) : P(problem) {}

  // Slack c's control index, and the first further row of soft constraint c.
  static constexpr int slack(int c) { return P::kNu + c; }
  static constexpr int row(int c) {
    int n = P::kNg;
    for (int k = 0; k < c; ++k) n += detail::extra_rows(kSoft[k]);
    return n;
  }

  template <class S, class X, class U, class Xdot>
    requires(P::kIntegrator == Integrator::kRk4)
  typename P::Status dynamics(const S& s, const X& x, const U& u, Xdot& xdot) const {
    return P::dynamics(s, x, inner(u), xdot);
  }
  template <class S, class X, class U, class Next>
    requires(P::kIntegrator == Integrator::kDiscrete)
  typename P::Status discrete_step(const S& s, const X& x, const U& u, Next& next) const {
    return P::discrete_step(s, x, inner(u), next);
  }
  template <class S, class X, class U>
  auto stage_cost(const S& s, const X& x, const U& u) const {
    auto cost = P::stage_cost(s, x, inner(u));
    for (int c = 0; c < kSlacks; ++c) {
      const auto& sc = u[slack(c)];
      cost += static_cast<Scalar>(kSoft[c].l1) * sc;
      if (kSoft[c].l2 != 0.0) cost += static_cast<Scalar>(0.5 * kSoft[c].l2) * (sc * sc);
    }
    return cost;
  }
  template <class S, class X, class U, class G>
  void path_constraints(const S& s, const X& x, const U& u, G& g) const {
    using T = typename G::value_type;
    const auto v = inner(u);
    Values<T, P::kNg> own{};
    if constexpr (P::kNg > 0) P::path_constraints(s, x, v, own);
    for (int j = 0; j < P::kNg; ++j) g[j] = own[j];
    Values<T, P::kNx> next{};
    if constexpr (kSoftensStates) {
      if (step(static_cast<const P&>(*this), s, x, v, next) != P::Status::kOk)
        next.fill(T(std::numeric_limits<Scalar>::quiet_NaN()));
    }
    for (int c = 0; c < kSlacks; ++c) {
      const SoftConstraint& k = kSoft[c];
      const T& sc = u[slack(c)];
      int r = row(c);
      if (k.kind == SoftKind::kPathRow) {
        // The row itself carries one side: +s on a lower bound, -s on an upper.
        if (k.side == SoftSide::kLower) g[k.index] += sc;
        else g[k.index] -= sc;
        if (k.side == SoftSide::kBoth) g[r] = own[k.index] + sc;
        continue;
      }
      if (k.side != SoftSide::kLower) g[r++] = next[k.index] - sc;
      if (k.side != SoftSide::kUpper) g[r] = next[k.index] + sc;
    }
  }

  // P's data, with each soft constraint's bounds moved to its rows, and the
  // slacks' bounds.
  template <class Data>
  void defaults(Data& d) const {
    OcpData<P> own;
    P::defaults(own);
    d.dt = own.dt;
    d.parameters = own.parameters;
    d.x0 = own.x0;
    d.coupling_rhs = own.coupling_rhs;
    d.x_lower = own.x_lower;
    d.x_upper = own.x_upper;
    for (int i = 0; i < P::kN; ++i) {
      d.u_lower[i].template head<P::kNu>() = own.u_lower[i];
      d.u_upper[i].template head<P::kNu>() = own.u_upper[i];
      d.g_lower[i].template head<P::kNg>() = own.g_lower[i];
      d.g_upper[i].template head<P::kNg>() = own.g_upper[i];
      for (int c = 0; c < kSlacks; ++c) soften(c, i, own, d);
    }
  }

  // P's guesses, with zero slacks.
  template <class StateVec, class Controls>
    requires(!detail::GuessesTrajectory<P>)
  void initial_guess(StateVec& x0, Controls& u) const {
    OwnControls<Controls> own{};
    P::initial_guess(x0, own);
    widen(own, u);
  }
  template <class States, class Controls>
    requires detail::GuessesTrajectory<P>
  void initial_trajectory(States& x, Controls& u) const {
    OwnControls<Controls> own{};
    P::initial_trajectory(x, own);
    widen(own, u);
  }
  // The controller's second start (ocp/controller.hpp), if P offers one.
  template <class StateVec, class Params, class Controls>
    requires requires(const P& p, const StateVec& x0, const Params& par, OwnControls<Controls>& own) {
      { p.alternative_guess(x0, par, own) } -> std::same_as<bool>;
    }
  bool alternative_guess(const StateVec& x0, const Params& par, Controls& u) const {
    OwnControls<Controls> own{};
    if (!P::alternative_guess(x0, par, own)) return false;
    widen(own, u);
    return true;
  }

 private:

  template <class U>
  static auto inner(const U& u) {
    Values<typename U::value_type, P::kNu> v;
    for (int k = 0; k < P::kNu; ++k) v[k] = u[k];
    return v;
  }
  template <class Own, class Controls>
  static void widen(const Own& own, Controls& u) {
    for (int i = 0; i < P::kN; ++i) {
      u[i].setZero();
      u[i].template head<P::kNu>() = own[i];
    }
  }
  // Stage i of soft constraint c: its slack's bounds, and its rows' bounds
  // (a state bound's those of node i + 1, taken off the node where soft).
  template <class Own, class Data>
  static void soften(int c, int i, const Own& own, Data& d) {
    constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
    const SoftConstraint& k = kSoft[c];
    const int where = k.kind == SoftKind::kState ? i + 1 : i;
    const bool soft = where >= k.first && where <= k.last;
    d.u_lower[i][slack(c)] = Scalar(0);
    d.u_upper[i][slack(c)] = soft ? kInf : 0.0;
    const bool lower = k.side != SoftSide::kUpper, upper = k.side != SoftSide::kLower;
    int r = row(c);
    if (k.kind == SoftKind::kPathRow) {
      if (k.side == SoftSide::kBoth) {
        d.g_lower[i][r] = own.g_lower[i][k.index];
        d.g_lower[i][k.index] = -kInf;
      }
      return;
    }
    const Scalar lo = own.x_lower[where][k.index], up = own.x_upper[where][k.index];
    if (upper) {
      d.g_upper[i][r++] = soft ? up : kInf;
      if (soft) d.x_upper[where][k.index] = kInf;
    }
    if (lower) {
      d.g_lower[i][r] = soft ? lo : -kInf;
      if (soft) d.x_lower[where][k.index] = -kInf;
    }
  }
};

// Which soft constraints a primal point uses: the slacks above `threshold`,
// the largest, and where (its constraint and stage; a state bound's node
// is stage + 1).
struct SlackUse {
  int count = 0;
  double largest = 0.0;
  int constraint = -1;
  int stage = -1;
};

template <class Nlp>
SlackUse slack_use(const typename Nlp::Vector& x, double threshold) {
  using W = typename Nlp::Problem;
  SlackUse use;
  for (int i = 0; i < Nlp::kN; ++i) {
    for (int c = 0; c < W::kSlacks; ++c) {
      const double s = x[Nlp::control_index(i, W::slack(c))];
      if (s <= threshold) continue;
      ++use.count;
      if (s <= use.largest) continue;
      use.largest = s;
      use.constraint = c;
      use.stage = i;
    }
  }
  return use;
}

}  // namespace sailopt
