// SPDX-License-Identifier: BSD-2-Clause
// One stage of an OcpProblem: the step map F (RK4 or the user's discrete
// map), its cost and path constraints, in any scalar type, and their exact
// first and second derivatives by forward AD (core/jet.hpp).
//
// Inputs of a stage are v = (x, u), kIn = kNx + kNu entries. The seeded
// inputs (P::kSeeded) are curved; the others enter every stage function
// affinely with constant coefficients, so their Hessian rows are zero. One
// jet pass covers all inputs: gradients over every input, Hessians over the
// seeded ones only (Jet's kCurved), which come first in the jet. Values,
// derivatives and jets are in the problem's scalar (ProblemScalar<P>).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <type_traits>

#include "sailopt/core/jet.hpp"
#include "sailopt/ocp/integrator.hpp"
#include "sailopt/ocp/problem.hpp"

namespace sailopt {

template <OcpProblem P>
struct StageLayout {
  static constexpr int kIn = P::kNx + P::kNu;
  static constexpr int count(bool seeded) {
    int n = 0;
    for (bool b : P::kSeeded) n += b == seeded ? 1 : 0;
    return n;
  }
  static constexpr int kSeeds = count(true);
  static constexpr int kLinear = kIn - kSeeds;
  // Input indices of the seeded inputs, in order.
  static constexpr std::array<int, kSeeds> seeded() { return indices<kSeeds>(true); }
  // Every input index, the seeded ones first: the order of a stage's jet.
  static constexpr std::array<int, kIn> ordered() {
    std::array<int, kIn> r{};
    const auto s = indices<kSeeds>(true);
    const auto l = indices<kLinear>(false);
    for (int a = 0; a < kSeeds; ++a) r[a] = s[a];
    for (int a = 0; a < kLinear; ++a) r[kSeeds + a] = l[a];
    return r;
  }
  // The same for the terminal stage, whose inputs are x only.
  static constexpr int count_terminal(bool seeded) {
    int n = 0;
    for (int k = 0; k < P::kNx; ++k) n += P::kSeeded[k] == seeded ? 1 : 0;
    return n;
  }
  static constexpr int kTerminalSeeds = count_terminal(true);
  static constexpr int kTerminalLinear = P::kNx - kTerminalSeeds;

 private:
  template <int kCount>
  static constexpr std::array<int, kCount> indices(bool seeded) {
    std::array<int, kCount> r{};
    int n = 0;
    for (int k = 0; k < kIn; ++k)
      if (P::kSeeded[k] == seeded) r[n++] = k;
    return r;
  }
};

namespace detail {
template <class T>
bool all_finite(const T* v, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(value_of(v[k]))) return false;
  return true;
}
}  // namespace detail

// x_next = F(x, u): RK4 on the problem's dynamics, or its discrete map.
template <OcpProblem P, class T>
[[nodiscard]] typename P::Status step(const P& problem, const StageOf<P>& stage, const Values<T, P::kNx>& x,
                                      const Values<T, P::kNu>& u, Values<T, P::kNx>& x_next) {
  using Status = typename P::Status;
  Status s;
  if constexpr (P::kIntegrator == Integrator::kDiscrete) {
    s = problem.discrete_step(stage, x, u, x_next);
  } else {
    const auto f = [&](const Values<T, P::kNx>& xs, Values<T, P::kNx>& xdot) {
      return problem.dynamics(stage, xs, u, xdot);
    };
    s = rk4<P::kSubsteps>(f, x, stage.dt, x_next);
  }
  if (s != Status::kOk) return s;
  return detail::all_finite(x_next.data(), P::kNx) ? Status::kOk : Status::kNonFinite;
}

// Everything one stage i < N produces, in scalar type T.
template <OcpProblem P, class T>
struct StageValues {
  Values<T, P::kNx> next;
  T cost;
  Values<T, P::kNg> g;
};

template <OcpProblem P, class T>
[[nodiscard]] typename P::Status evaluate_stage(const P& problem, const StageOf<P>& stage,
                                                const Values<T, P::kNx>& x, const Values<T, P::kNu>& u,
                                                StageValues<P, T>& out) {
  using Status = typename P::Status;
  if (!detail::all_finite(x.data(), P::kNx) || !detail::all_finite(u.data(), P::kNu)) return Status::kNonFinite;
  if (const Status s = step(problem, stage, x, u, out.next); s != Status::kOk) return s;
  out.cost = problem.stage_cost(stage, x, u);
  problem.path_constraints(stage, x, u, out.g);
  const bool finite = std::isfinite(value_of(out.cost)) && detail::all_finite(out.g.data(), P::kNg);
  return finite ? Status::kOk : Status::kNonFinite;
}

// Values and exact derivatives of a stage i < N over its inputs v = (x, u).
template <OcpProblem P>
struct StageDerivatives {
  using Scalar = ProblemScalar<P>;
  static constexpr int kIn = StageLayout<P>::kIn;
  Eigen::Matrix<Scalar, P::kNx, 1> next;          // F(v)
  Eigen::Matrix<Scalar, P::kNx, kIn> jacobian;    // dF/dv = [A B]
  Scalar cost;                                    // l_i(v)
  Eigen::Matrix<Scalar, kIn, 1> cost_gradient;    // dl_i/dv
  Eigen::Matrix<Scalar, P::kNg, 1> g;             // g_i(v)
  Eigen::Matrix<Scalar, P::kNg, kIn> g_jacobian;  // dg_i/dv
  // cost_weight l_i'' + sum_k w_k F_k'' + sum_j mu_j g_j'' over the seeded
  // inputs (StageLayout::seeded(); the other rows and columns are zero), zero
  // unless requested
  Eigen::Matrix<Scalar, StageLayout<P>::kSeeds, StageLayout<P>::kSeeds> hessian;
};

// The Hessian of a stage over all its inputs (zero outside the seeded ones).
template <OcpProblem P>
Eigen::Matrix<ProblemScalar<P>, StageLayout<P>::kIn, StageLayout<P>::kIn> dense_hessian(const StageDerivatives<P>& d) {
  constexpr int kIn = StageLayout<P>::kIn;
  using M = Eigen::Matrix<ProblemScalar<P>, kIn, kIn>;
  M h = M::Zero();
  const auto seeded = StageLayout<P>::seeded();
  for (int a = 0; a < StageLayout<P>::kSeeds; ++a)
    for (int b = 0; b < StageLayout<P>::kSeeds; ++b) h(seeded[a], seeded[b]) = d.hessian(a, b);
  return h;
}

// The terminal stage: l_N over x_N.
template <OcpProblem P>
struct TerminalDerivatives {
  using Scalar = ProblemScalar<P>;
  Scalar cost;
  Eigen::Matrix<Scalar, P::kNx, 1> gradient;
  Eigen::Matrix<Scalar, P::kNx, P::kNx> hessian;  // cost_weight l_N''
};

namespace detail {
// Jets over kDim of the inputs `which`, the other inputs held as constants.
template <class J, std::size_t kIn, std::size_t kDim>
void seed(const typename J::Value* v, const std::array<int, kDim>& which, std::array<J, kIn>& out) {
  for (std::size_t k = 0; k < kIn; ++k) out[k].set_constant(v[k]);
  for (std::size_t a = 0; a < kDim; ++a) out[which[a]].g[static_cast<int>(a)] = 1;  // J::variable in place
}
// The same for a stage's inputs v = (x, u), written straight into x and u.
template <class J, std::size_t kDim, std::size_t kNx, std::size_t kNu>
void seed(const typename J::Value* v, const std::array<int, kDim>& which, std::array<J, kNx>& x,
          std::array<J, kNu>& u) {
  const auto input = [&x, &u](std::size_t k) -> J& { return k < kNx ? x[k] : u[k - kNx]; };
  for (std::size_t k = 0; k < kNx + kNu; ++k) input(k).set_constant(v[k]);
  for (std::size_t a = 0; a < kDim; ++a) input(static_cast<std::size_t>(which[a])).g[static_cast<int>(a)] = 1;
}
// m = cost_weight l'' + sum_k w_k F_k'' + sum_j mu_j g_j'', summed in that
// order over the jets' packed upper triangles, then written to both triangles.
template <class J, class Values, class W, class Mu, class Matrix>
void weighted_hessian(const Values& s, typename J::Value cost_weight, const W& w, const Mu& mu, Matrix& m) {
  using S = typename J::Value;
  std::array<S, J::kPacked> sum{};
  const auto add = [&sum](const J& jet, S weight) {
    if (weight == S(0)) return;
    for (int k = 0; k < J::kPacked; ++k) sum[k] += weight * jet.hp[k];
  };
  add(s.cost, cost_weight);
  for (int k = 0; k < w.size(); ++k) add(s.next[k], w[k]);
  for (int j = 0; j < mu.size(); ++j) add(s.g[j], mu[j]);
  int k = 0;
  for (int a = 0; a < m.rows(); ++a)
    for (int b = a; b < m.cols(); ++b, ++k) m(a, b) = m(b, a) = sum[k];
}
template <class J, std::size_t kDim, class Row>
void put_gradient(const J& jet, const std::array<int, kDim>& which, Row&& row) {
  for (std::size_t a = 0; a < kDim; ++a) row[which[a]] = jet.g[static_cast<int>(a)];
}
}  // namespace detail

namespace detail {
// One jet pass over the inputs `which`: the values of F, l_i and g_i, and
// their derivative columns for those inputs; the jets stay in `s`.
template <class J, std::size_t kDim, OcpProblem P>
[[nodiscard]] typename P::Status jet_pass(const P& problem, const StageOf<P>& stage, const typename J::Value* v,
                                          const std::array<int, kDim>& which, StageValues<P, J>& s,
                                          StageDerivatives<P>& out) {
  Values<J, P::kNx> x;
  Values<J, P::kNu> u;
  seed(v, which, x, u);
  if (const auto st = evaluate_stage(problem, stage, x, u, s); st != P::Status::kOk) return st;
  out.cost = s.cost.v;
  put_gradient(s.cost, which, out.cost_gradient);
  for (int k = 0; k < P::kNx; ++k) {
    out.next[k] = s.next[k].v;
    put_gradient(s.next[k], which, out.jacobian.row(k));
  }
  if constexpr (P::kNg > 0) {
    for (int j = 0; j < P::kNg; ++j) {
      out.g[j] = s.g[j].v;
      put_gradient(s.g[j], which, out.g_jacobian.row(j));
    }
  }
  return P::Status::kOk;
}
}  // namespace detail

// F, l_i, g_i and their Jacobians at v; with kHessian also the Hessian of
// cost_weight l_i + w'F + mu'g (over the seeded inputs: zero elsewhere).
template <bool kHessian, OcpProblem P>
[[nodiscard]] typename P::Status stage_derivatives(const P& problem, const StageOf<P>& stage,
                                                   const Eigen::Matrix<ProblemScalar<P>, StageLayout<P>::kIn, 1>& v,
                                                   std::type_identity_t<ProblemScalar<P>> cost_weight,
                                                   const Eigen::Matrix<ProblemScalar<P>, P::kNx, 1>& w,
                                                   const Eigen::Matrix<ProblemScalar<P>, P::kNg, 1>& mu,
                                                   StageDerivatives<P>& out) {
  using L = StageLayout<P>;
  using Status = typename P::Status;
  using S = ProblemScalar<P>;
  // One jet pass over all inputs, the seeded ones first: the jets' Hessians
  // cover those (the others enter affinely), their gradients every input,
  // so the pass writes every derivative column.
  constexpr bool kCurved = kHessian && L::kSeeds > 0;
  using J = Jet<L::kIn, kCurved, kCurved ? L::kSeeds : L::kIn, S>;
  if constexpr (!kCurved) out.hessian.setZero();
  StageValues<P, J> s;
  const Status st = detail::jet_pass(problem, stage, v.data(), L::ordered(), s, out);
  if (st != Status::kOk) return st;
  if constexpr (kCurved) detail::weighted_hessian<J>(s, cost_weight, w, mu, out.hessian);
  return Status::kOk;
}

// l_N, its gradient and (kHessian) cost_weight times its Hessian at x_N.
template <bool kHessian, OcpProblem P>
[[nodiscard]] typename P::Status terminal_derivatives(const P& problem, const StageOf<P>& stage,
                                                      const Eigen::Matrix<ProblemScalar<P>, P::kNx, 1>& x,
                                                      std::type_identity_t<ProblemScalar<P>> cost_weight,
                                                      TerminalDerivatives<P>& out) {
  using L = StageLayout<P>;
  using Status = typename P::Status;
  out.gradient.setZero();
  out.hessian.setZero();
  const auto indices = [](bool seeded) {
    std::array<int, P::kNx> r{};
    int n = 0;
    for (int k = 0; k < P::kNx; ++k)
      if (P::kSeeded[k] == seeded) r[n++] = k;
    return r;
  };
  const auto pass = [&]<int kDim, bool kSo>(const std::array<int, P::kNx>& all) {
    std::array<int, kDim> which{};
    for (int a = 0; a < kDim; ++a) which[a] = all[a];
    using J = Jet<kDim, kSo, kDim, ProblemScalar<P>>;
    Values<J, P::kNx> xj;
    detail::seed(x.data(), which, xj);
    const J l = problem.terminal_cost(stage, xj);
    if (!std::isfinite(l.v)) return false;
    out.cost = l.v;
    detail::put_gradient(l, which, out.gradient);
    if constexpr (kSo) {
      for (int a = 0; a < kDim; ++a)
        for (int b = 0; b < kDim; ++b) out.hessian(which[a], which[b]) += cost_weight * l.h(a, b);
    }
    return true;
  };
  if constexpr (L::kTerminalSeeds > 0) {
    if (!pass.template operator()<L::kTerminalSeeds, kHessian>(indices(true))) return Status::kNonFinite;
  }
  if constexpr (L::kTerminalLinear > 0) {
    if (!pass.template operator()<L::kTerminalLinear, false>(indices(false))) return Status::kNonFinite;
  }
  return Status::kOk;
}

}  // namespace sailopt
