// SPDX-License-Identifier: BSD-2-Clause
// Direct multiple shooting (paper section III-A) of an OcpProblem, as a
// dense NLP (core/nlp.hpp) with stage-wise access for the condensing.
//
// Decision vector x = (x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N),
// (kNx + kNu) N + kNx entries.
//   equalities    continuity F(x_i, u_i) - x_{i+1} = 0  (kNx N rows), then
//                 the coupling rows C0 x_0 + CN x_N - r = 0  (kNc rows)
//   inequalities  gl_i <= g_i(x_i, u_i) <= gu_i            (kNg N rows)
//   bounds        the state and control bounds; a fixed x_0 is x0 <= x_0 <= x0
//   objective     sum_i l_i(x_i, u_i) + l_N(x_N)
// in the problem's scalar (ProblemScalar<P>: the SQP, its QP and the
// controller follow it through NlpScalar).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "sailopt/ocp/problem.hpp"
#include "sailopt/ocp/stage.hpp"

namespace sailopt {

template <class P>
class ShootingNlp {
  static_assert(check_problem<P>());

 public:
  using Problem = P;
  using Scalar = ProblemScalar<P>;
  using EvalStatus = typename P::Status;
  static constexpr int kN = P::kN, kNx = P::kNx, kNu = P::kNu, kNg = P::kNg, kNc = P::kNc;
  static constexpr int kStride = kNx + kNu;  // one (x_i, u_i) block
  static constexpr int kVars = kStride * kN + kNx;
  static constexpr int kContinuity = kNx * kN;
  static constexpr int kEq = kContinuity + kNc;
  static constexpr int kIneq = kNg * kN;
  static constexpr int kCons = kEq + kIneq;

  using Vector = Eigen::Matrix<Scalar, kVars, 1>;
  using ConVector = Eigen::Matrix<Scalar, kCons, 1>;
  using IneqVector = Eigen::Matrix<Scalar, kIneq, 1>;
  using Jacobian = Eigen::Matrix<Scalar, kCons, kVars>;
  using Hessian = Eigen::Matrix<Scalar, kVars, kVars>;
  using StateVec = Eigen::Matrix<Scalar, kNx, 1>;
  using ControlVec = Eigen::Matrix<Scalar, kNu, 1>;
  using PathVec = Eigen::Matrix<Scalar, kNg, 1>;
  using StageInput = Eigen::Matrix<Scalar, kStride, 1>;
  using Data = OcpData<P>;

  static constexpr int state_index(int i, int k) { return kStride * i + k; }
  static constexpr int control_index(int i, int k) { return kStride * i + kNx + k; }
  // The one unpacking of x into stages: x_i, u_i, and the stage input (x_i, u_i).
  template <class V>
  static auto state(V& x, int i) { return x.template segment<kNx>(kStride * i); }
  template <class V>
  static auto control(V& x, int i) { return x.template segment<kNu>(kStride * i + kNx); }
  template <class V>
  static auto stage_input(V& x, int i) { return x.template segment<kStride>(kStride * i); }

  explicit ShootingNlp(const P& problem = P{}) : problem_(problem) { problem_.defaults(data_); }

  const P& problem() const { return problem_; }
  const Data& data() const { return data_; }
  Data& data() { return data_; }  // the controller's measured x0 and parameters go here
  Scalar dt() const { return data_.dt; }
  // Stage i's evaluation point: data().dt and data().parameters (i = N: the terminal cost).
  StageOf<P> stage(int i) const { return {i, data_.dt, data_.parameters}; }
  EvalStatus last_eval_status() const { return eval_status_; }

  [[nodiscard]] OcpDataStatus check() const;

  void bounds(Vector& lower, Vector& upper) const {
    for (int i = 0; i <= kN; ++i) {
      state(lower, i) = data_.x_lower[i];
      state(upper, i) = data_.x_upper[i];
      if (i < kN) {
        control(lower, i) = data_.u_lower[i];
        control(upper, i) = data_.u_upper[i];
      }
    }
    if constexpr (P::kInitialState == InitialState::kFixed) {
      state(lower, 0) = data_.x0;
      state(upper, 0) = data_.x0;
    }
  }
  void inequality_bounds(IneqVector& lower, IneqVector& upper) const {
    for (int i = 0; i < kN; ++i) {
      lower.template segment<kNg>(kNg * i) = data_.g_lower[i];
      upper.template segment<kNg>(kNg * i) = data_.g_upper[i];
    }
  }

  [[nodiscard]] bool evaluate(const Vector& x, Scalar& objective, ConVector& c) {
    objective = 0;
    for (int i = 0; i < kN; ++i) {
      StageValues<P, Scalar> s;
      if (!evaluate_stage_at(x, i, s)) return false;
      objective += s.cost;
      for (int k = 0; k < kNx; ++k) c[kNx * i + k] = s.next[k] - x[state_index(i + 1, k)];
      for (int j = 0; j < kNg; ++j) c[kEq + kNg * i + j] = s.g[j];
    }
    Values<Scalar, kNx> xn;
    for (int k = 0; k < kNx; ++k) xn[k] = x[state_index(kN, k)];
    const Scalar terminal = problem_.terminal_cost(stage(kN), xn);
    if (!record(std::isfinite(terminal) ? EvalStatus::kOk : EvalStatus::kNonFinite)) return false;
    objective += terminal;
    coupling_residual(x, c);
    return true;
  }

  // The magnitude of each row (nlp.hpp): a continuity row F(x_i, u_i) -
  // x_{i+1} is the difference of two values of size |x_{i+1}| (a position
  // hundreds of metres out), bounded by |x_{i+1}| + |c|; a path or coupling
  // row, its own value.
  void constraint_magnitudes(const Vector& x, const ConVector& c, ConVector& m) const {
    m = c.cwiseAbs();
    for (int i = 0; i < kN; ++i)
      for (int k = 0; k < kNx; ++k) m[kNx * i + k] += std::abs(x[state_index(i + 1, k)]);
  }

  // Stage i < N at x: F, l_i, g_i, their Jacobians, and with kHessian the
  // Hessian of l_i + w'F + mu'g (the stage's part of the Lagrangian).
  template <bool kHessian>
  [[nodiscard]] bool stage_derivatives_at(int i, const Vector& x, const StateVec& w, const PathVec& mu,
                                          StageDerivatives<P>& d) {
    const StageInput v = stage_input(x, i);
    return record(stage_derivatives<kHessian>(problem_, stage(i), v, Scalar(1), w, mu, d));
  }
  template <bool kHessian>
  [[nodiscard]] bool terminal_derivatives_at(const Vector& x, TerminalDerivatives<P>& d) {
    const StateVec xn = state(x, kN);
    return record(terminal_derivatives<kHessian>(problem_, stage(kN), xn, Scalar(1), d));
  }

  // Dense derivatives, for generic algorithms, Ipopt and tests.
  [[nodiscard]] bool gradients(const Vector& x, Vector& grad, Jacobian& jac) {
    grad.setZero();
    jac.setZero();
    StageDerivatives<P> d;
    const StateVec none = StateVec::Zero();
    for (int i = 0; i < kN; ++i) {
      if (!stage_derivatives_at<false>(i, x, none, PathVec::Zero(), d)) return false;
      stage_input(grad, i) += d.cost_gradient;
      jac.template block<kNx, kStride>(kNx * i, kStride * i) = d.jacobian;
      jac.template block<kNx, kNx>(kNx * i, kStride * (i + 1)).diagonal().array() -= Scalar(1);
      if constexpr (kNg > 0) jac.template block<kNg, kStride>(kEq + kNg * i, kStride * i) = d.g_jacobian;
    }
    TerminalDerivatives<P> t;
    if (!terminal_derivatives_at<false>(x, t)) return false;
    state(grad, kN) += t.gradient;
    for (const CouplingTerm& term : P::kCoupling) {
      jac(kContinuity + term.row, state_index(term.at_end ? kN : 0, term.component)) += Scalar(term.coefficient);
    }
    return true;
  }

  // obj_factor Hess(f) + sum_j y_j Hess(c_j); the coupling rows are linear.
  [[nodiscard]] bool lagrangian_hessian(const Vector& x, Scalar obj_factor, const ConVector& y, Hessian& hess) {
    hess.setZero();
    StageDerivatives<P> d;
    for (int i = 0; i < kN; ++i) {
      const StateVec w = y.template segment<kNx>(kNx * i);
      const PathVec mu = y.template segment<kNg>(kEq + kNg * i);
      const StageInput v = stage_input(x, i);
      if (!record(stage_derivatives<true>(problem_, stage(i), v, obj_factor, w, mu, d)))
        return false;
      hess.template block<kStride, kStride>(kStride * i, kStride * i) = dense_hessian(d);
    }
    TerminalDerivatives<P> t;
    const StateVec xn = state(x, kN);
    if (!record(terminal_derivatives<true>(problem_, stage(kN), xn, obj_factor, t))) return false;
    hess.template block<kNx, kNx>(kStride * kN, kStride * kN) = t.hessian;
    return true;
  }

  // The problem's guess of x_0 (data().x0 if fixed) and of the controls,
  // the later states by forward simulation; or its whole trajectory
  // (initial_trajectory), checked to evaluate at every stage.
  [[nodiscard]] bool initial_guess(Vector& x) {
    x.setZero();
    std::array<ControlVec, kN> u{};
    if constexpr (detail::GuessesTrajectory<P>) {
      std::array<StateVec, kN + 1> states;
      states.fill(data_.x0);
      problem_.initial_trajectory(states, u);
      if constexpr (P::kInitialState == InitialState::kFixed) states[0] = data_.x0;
      for (int i = 0; i <= kN; ++i) state(x, i) = states[i];
      for (int i = 0; i < kN; ++i) control(x, i) = u[i];
      StageValues<P, Scalar> s;
      for (int i = 0; i < kN; ++i)
        if (!evaluate_stage_at(x, i, s)) return false;
      return true;
    } else {
      StateVec x0 = data_.x0;
      problem_.initial_guess(x0, u);
      if constexpr (P::kInitialState == InitialState::kFixed) x0 = data_.x0;
      state(x, 0) = x0;
      for (int i = 0; i < kN; ++i) control(x, i) = u[i];
      return simulate(x);
    }
  }
  // x_{i+1} = F(x_i, u_i) from x_0 and the controls in x.
  [[nodiscard]] bool simulate(Vector& x) {
    for (int i = 0; i < kN; ++i) {
      StageValues<P, Scalar> s;
      if (!evaluate_stage_at(x, i, s)) return false;
      for (int k = 0; k < kNx; ++k) x[state_index(i + 1, k)] = s.next[k];
    }
    return true;
  }

  // Structural nonzeros for sparse solvers: the Jacobian's rows and columns
  // (dense stage blocks, -I, coupling terms) and the lower triangle of the
  // Lagrangian's Hessian (the stage blocks, the seeded states of x_N).
  static constexpr int kSeeds = StageLayout<P>::kSeeds;
  static constexpr int kTerminalSeeds = StageLayout<P>::kTerminalSeeds;
  static constexpr int kJacobianNonzeros =
      kN * (kNx * kStride + kNx + kNg * kStride) + static_cast<int>(P::kCoupling.size());
  // The stage blocks are declared whole (lower triangle): with only the
  // seeded pairs Ipopt's factorisation takes another path on close-hauled
  // and ends at another KKT point (measured); the extra entries are zeros.
  static constexpr int kHessianNonzeros =
      kN * kStride * (kStride + 1) / 2 + kTerminalSeeds * (kTerminalSeeds + 1) / 2;
  static void jacobian_structure(int* rows, int* cols);
  static void hessian_structure(int* rows, int* cols);
  // The same derivatives as gradients() and lagrangian_hessian(), as values
  // in the order of jacobian_structure() and hessian_structure(): what a
  // sparse solver needs, without the dense matrices (whose size grows with
  // N^2 and soon exceeds any stack).
  [[nodiscard]] bool sparse_gradients(const Vector& x, Vector& grad, Scalar* jacobian_values);
  [[nodiscard]] bool sparse_hessian(const Vector& x, Scalar obj_factor, const ConVector& y, Scalar* hessian_values);

 private:
  bool evaluate_stage_at(const Vector& x, int i, StageValues<P, Scalar>& s) {
    Values<Scalar, kNx> xi;
    Values<Scalar, kNu> ui;
    for (int k = 0; k < kNx; ++k) xi[k] = x[state_index(i, k)];
    for (int k = 0; k < kNu; ++k) ui[k] = x[control_index(i, k)];
    return record(evaluate_stage(problem_, stage(i), xi, ui, s));
  }
  void coupling_residual(const Vector& x, ConVector& c) const {
    c.template segment<kNc>(kContinuity) = -data_.coupling_rhs;
    for (const CouplingTerm& t : P::kCoupling) {
      c[kContinuity + t.row] += Scalar(t.coefficient) * x[state_index(t.at_end ? kN : 0, t.component)];
    }
  }
  bool record(EvalStatus s) {
    eval_status_ = s;
    return s == EvalStatus::kOk;
  }

  P problem_;
  Data data_;
  EvalStatus eval_status_ = EvalStatus::kOk;
};

template <class P>
OcpDataStatus ShootingNlp<P>::check() const {
  if constexpr (requires { problem_.check(); }) {
    if (problem_.check() != decltype(problem_.check()){}) return OcpDataStatus::kBadModel;
  }
  const Data& d = data_;
  if (!(std::isfinite(d.dt) && d.dt > 0)) return OcpDataStatus::kBadStep;
  for (const Scalar p : d.parameters)
    if (!std::isfinite(p)) return OcpDataStatus::kBadParameter;
  if (!d.x0.allFinite()) return OcpDataStatus::kBadParameter;
  if (!d.coupling_rhs.allFinite()) return OcpDataStatus::kBadCoupling;
  const auto bad = [](const auto& lo, const auto& up) {
    for (int k = 0; k < lo.size(); ++k) {
      const Scalar l = lo[k], u = up[k];
      if (std::isnan(l) || std::isnan(u) || l > u || l == Data::kInf || u == -Data::kInf) return true;
    }
    return false;
  };
  for (int i = 0; i <= kN; ++i) {
    if (bad(d.x_lower[i], d.x_upper[i])) return OcpDataStatus::kBadBound;
    if (i < kN && (bad(d.u_lower[i], d.u_upper[i]) || bad(d.g_lower[i], d.g_upper[i])))
      return OcpDataStatus::kBadBound;
    for (int k = 0; k < kNx && i > 0; ++k) {
      const bool bounded = std::isfinite(d.x_lower[i][k]) || std::isfinite(d.x_upper[i][k]);
      if (bounded && !P::kBoundedStates[k]) return OcpDataStatus::kUnmaskedBound;
    }
  }
  return OcpDataStatus::kOk;
}

template <class P>
void ShootingNlp<P>::jacobian_structure(int* rows, int* cols) {
  int n = 0;
  const auto put = [&](int r, int c) {
    rows[n] = r;
    cols[n] = c;
    ++n;
  };
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < kNx; ++k) {
      for (int j = 0; j < kStride; ++j) put(kNx * i + k, kStride * i + j);
      put(kNx * i + k, state_index(i + 1, k));
    }
    for (int g = 0; g < kNg; ++g)
      for (int j = 0; j < kStride; ++j) put(kEq + kNg * i + g, kStride * i + j);
  }
  for (const CouplingTerm& t : P::kCoupling) put(kContinuity + t.row, state_index(t.at_end ? kN : 0, t.component));
}

template <class P>
void ShootingNlp<P>::hessian_structure(int* rows, int* cols) {
  int n = 0;
  const auto put = [&](int r, int c) {
    rows[n] = r;
    cols[n] = c;
    ++n;
  };
  for (int i = 0; i < kN; ++i)  // each stage block's lower triangle
    for (int a = 0; a < kStride; ++a)
      for (int b = 0; b <= a; ++b) put(kStride * i + a, kStride * i + b);
  const auto seeded = StageLayout<P>::seeded();  // x_N: the seeded states' pairs
  for (int a = 0; a < kTerminalSeeds; ++a)
    for (int b = 0; b <= a; ++b) put(kStride * kN + seeded[a], kStride * kN + seeded[b]);
}

template <class P>
bool ShootingNlp<P>::sparse_gradients(const Vector& x, Vector& grad, Scalar* values) {
  grad.setZero();
  StageDerivatives<P> d;
  const StateVec none = StateVec::Zero();
  int n = 0;
  for (int i = 0; i < kN; ++i) {  // jacobian_structure's order
    if (!stage_derivatives_at<false>(i, x, none, PathVec::Zero(), d)) return false;
    stage_input(grad, i) += d.cost_gradient;
    for (int k = 0; k < kNx; ++k) {
      for (int j = 0; j < kStride; ++j) values[n++] = d.jacobian(k, j);
      values[n++] = Scalar(-1);
    }
    for (int g = 0; g < kNg; ++g)
      for (int j = 0; j < kStride; ++j) values[n++] = d.g_jacobian(g, j);
  }
  TerminalDerivatives<P> t;
  if (!terminal_derivatives_at<false>(x, t)) return false;
  state(grad, kN) += t.gradient;
  for (const CouplingTerm& term : P::kCoupling) values[n++] = Scalar(term.coefficient);
  return true;
}

template <class P>
bool ShootingNlp<P>::sparse_hessian(const Vector& x, Scalar obj_factor, const ConVector& y, Scalar* values) {
  StageDerivatives<P> d;
  int n = 0;
  for (int i = 0; i < kN; ++i) {  // hessian_structure's order
    const StateVec w = y.template segment<kNx>(kNx * i);
    const PathVec mu = y.template segment<kNg>(kEq + kNg * i);
    const StageInput v = stage_input(x, i);
    if (!record(stage_derivatives<true>(problem_, stage(i), v, obj_factor, w, mu, d))) return false;
    const auto h = dense_hessian(d);
    for (int a = 0; a < kStride; ++a)
      for (int b = 0; b <= a; ++b) values[n++] = h(a, b);
  }
  TerminalDerivatives<P> t;
  const StateVec xn = state(x, kN);
  if (!record(terminal_derivatives<true>(problem_, stage(kN), xn, obj_factor, t))) return false;
  const auto seeded = StageLayout<P>::seeded();
  for (int a = 0; a < kTerminalSeeds; ++a)
    for (int b = 0; b <= a; ++b) values[n++] = t.hessian(seeded[a], seeded[b]);
  return true;
}

}  // namespace sailopt
