// SPDX-License-Identifier: BSD-2-Clause
// The SQP's QP subproblem of a ShootingNlp, condensed (HPIPM's "cond" step,
// with compile-time sizes): it knows the problem only through its sizes,
// masks and stage derivatives.
//
// The linearised continuity constraints dx_{i+1} = A_i dx_i + B_i du_i + c_i
// eliminate the state steps: the QP is posed in w = (dx_0 if x_0 is free,
// du_0 .. du_{N-1}, xi). xi is Powell's elastic relaxation: every linearised
// constraint is scaled by (1 - xi), so w = 0, xi = 1 is always feasible.
// With dx_i = Z_i w + e_i (forward: Z_0 = [I 0] or 0, e_0 = 0,
//   Z_{i+1} = [A_i B_i] W_i - c_i e_xi',  e_{i+1} = A_i e_i + c_i,
// W_i = [Z_i; U_i], U_i the unit rows of du_i) the QP is
//   H = sum_i W_i' H_i W_i + Z_N' H_N Z_N,  g = sum_i W_i' (H_i E_i + l_i') + ...
// with E_i = (e_i, 0); rows: the coupling rows (equalities), then the masked
// state bounds at nodes 1..N and the path constraints (inequalities).
// Why condensing: N kNu + kNx QP variables instead of (kNx + kNu) N + kNx,
// and the dense QP (core/qp.hpp) never sees the OCP structure.
// The continuity multipliers are recovered by the backward recursion of the
// full-space stationarity conditions in x_{i+1}.
// The QP: the dense one of core/qp.hpp; in a scalar below double, with the
// coupling rows eliminated first (core/null_space_qp.hpp), because the
// SQP's convexification of the whole space by rho A'A, with these rows'
// norms, exceeds float's precision where the Hessian on their null space
// does not (that header says how far).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <limits>
#include <type_traits>

#include "sailopt/core/bfgs.hpp"
#include "sailopt/core/nlp.hpp"
#include "sailopt/core/null_space_qp.hpp"
#include "sailopt/core/probe.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"

namespace sailopt {

// The components of a free x_0 that a coupling row fixes alone (its one
// term, at x_0): the QP leaves no freedom along them, so curvature there is
// arbitrary, and both subproblems (this one, structured_subproblem.hpp) make
// it 1 to keep the Hessian positive definite (the positions of the sailboat
// enter the dynamics linearly (4), so nothing else curves them).
template <class P>
constexpr std::array<bool, P::kNx> start_components_fixed_alone() {
  std::array<bool, P::kNx> fixed{};
  if constexpr (P::kInitialState == InitialState::kFree) {
    for (int r = 0; r < P::kNc; ++r) {
      int terms = 0, component = -1;
      for (const CouplingTerm& t : P::kCoupling) {
        if (t.row != r) continue;
        ++terms;
        component = t.at_end ? -1 : t.component;
      }
      if (terms == 1 && component >= 0) fixed[component] = true;
    }
  }
  return fixed;
}

// Probe: a profiling build's counter of each step (core/probe.hpp), also
// handed to the QP solver.
template <class Nlp, class Probe = NoProbe>
class CondensedSubproblem {
  using P = typename Nlp::Problem;
  using Scope = typename Probe::Scope;

 public:
  using Scalar = NlpScalar<Nlp>;
  static constexpr int kN = Nlp::kN, kNx = Nlp::kNx, kNu = Nlp::kNu, kNg = Nlp::kNg, kNc = Nlp::kNc;
  static constexpr int kStride = Nlp::kStride, kVars = Nlp::kVars, kCons = Nlp::kCons, kEq = Nlp::kEq;
  static constexpr bool kFreeStart = P::kInitialState == InitialState::kFree;
  static constexpr int kZ0 = kFreeStart ? kNx : 0;  // QP columns of dx_0
  static constexpr int kXi = kZ0 + kNu * kN;        // QP column of xi
  static constexpr int kQpVars = kXi + 1;
  static constexpr int kBoundedPerNode = [] {
    int n = 0;
    for (bool b : P::kBoundedStates) n += b ? 1 : 0;
    return n;
  }();
  static constexpr int kStateRows = kBoundedPerNode * kN;  // nodes 1..N
  static constexpr int kQpIneq = kStateRows + kNg * kN;
  using Vector = Eigen::Matrix<Scalar, kVars, 1>;
  using ConVector = Eigen::Matrix<Scalar, kCons, 1>;
  static constexpr bool kNullSpaceQp = kNc > 0 && !std::is_same_v<Scalar, double>;  // header comment
  // Definite: the SQP convexifies.
  using Qp = std::conditional_t<kNullSpaceQp, NullSpaceQpSolver<kQpVars, kNc, kQpIneq, Probe, QpHessian::kDefinite, Scalar>,
                                QpSolver<kQpVars, kNc, kQpIneq, Probe, QpHessian::kDefinite, Scalar>>;
  using QpData = QpProblem<kQpVars, kNc, kQpIneq, Scalar>;
  using QpOut = QpResult<kQpVars, kNc, kQpIneq, Scalar>;
  using StateVec = Eigen::Matrix<Scalar, kNx, 1>;
  using StageVec = Eigen::Matrix<Scalar, kStride, 1>;
  using Sensitivity = Eigen::Matrix<Scalar, kNx, kQpVars>;        // d dx_i / dw
  using StageSensitivity = Eigen::Matrix<Scalar, kStride, kQpVars>;  // d (dx_i, du_i) / dw
  static constexpr int kSeeds = StageLayout<P>::kSeeds;
  using SeededVec = Eigen::Matrix<Scalar, kSeeds, 1>;
  using SeededHessian = Eigen::Matrix<Scalar, kSeeds, kSeeds>;

  [[nodiscard]] bool linearise(Nlp& nlp, const Vector& x, const ConVector& y, HessianMode mode) {
    const bool exact = mode == HessianMode::kExact;
    for (int i = 0; i < kN; ++i) {
      const StateVec w = y.template segment<kNx>(kNx * i);
      const Eigen::Matrix<Scalar, kNg, 1> mu = y.template segment<kNg>(kEq + kNg * i);
      if (exact) {
        if (!nlp.template stage_derivatives_at<true>(i, x, w, mu, stage_[i])) return false;
        continue;
      }
      const SeededHessian kept = stage_[i].hessian;
      if (!nlp.template stage_derivatives_at<false>(i, x, w, mu, stage_[i])) return false;
      stage_[i].hessian = kept;
    }
    const Eigen::Matrix<Scalar, kNx, kNx> kept = terminal_.hessian;
    if (!(exact ? nlp.template terminal_derivatives_at<true>(x, terminal_)
                : nlp.template terminal_derivatives_at<false>(x, terminal_)))
      return false;
    if (!exact) terminal_.hessian = kept;
    return true;
  }
  void reset_quasi_newton() {
    for (StageDerivatives<P>& s : stage_) s.hessian.setIdentity();
    terminal_.hessian.setIdentity();
  }
  // The Lagrangian is separable over the stages: one curvature pair per
  // block, over its seeded inputs (it is affine in the others).
  void bfgs_update(const Vector& s, const Vector& dy) {
    for (int i = 0; i < kN; ++i) {
      damped_bfgs_update<kSeeds>(stage_[i].hessian, seeded_part(Nlp::stage_input(s, i)),
                                 seeded_part(Nlp::stage_input(dy, i)));
    }
    damped_bfgs_update<kNx>(terminal_.hessian, Nlp::state(s, kN), Nlp::state(dy, kN));
  }

  // A convex model of the exact Hessian (the real-time iteration's): each
  // block H_i = V diag(lambda) V' becomes V diag(max(|lambda|, floor)) V',
  // floor = relative_floor * max|lambda| + absolute_floor (eigenvalues
  // mirrored, as acados' "mirror" regularisation, and kept off zero). A sum
  // of W_i' H_i W_i over positive definite blocks is positive semidefinite,
  // so the condensed H needs no convexity test; where the exact blocks are
  // positive definite they are kept (up to the floor), and Newton's step with them.
  // False if an eigensolver fails (a non-finite block).
  [[nodiscard]] bool convexify_blocks(Scalar relative_floor, Scalar absolute_floor) {
    bool ok = true;
    for (StageDerivatives<P>& s : stage_) ok = mirror(s.hessian, relative_floor, absolute_floor) && ok;
    return mirror(terminal_.hessian, relative_floor, absolute_floor) && ok;
  }

  // grad f + J'y at the linearisation point.
  void lagrangian_gradient(const ConVector& y, Vector& out) const {
    out.setZero();
    for (int i = 0; i < kN; ++i) {
      const StageDerivatives<P>& s = stage_[i];
      const StateVec lambda = y.template segment<kNx>(kNx * i);
      Nlp::stage_input(out, i) += s.cost_gradient + s.jacobian.transpose() * lambda +
                                  s.g_jacobian.transpose() * y.template segment<kNg>(kEq + kNg * i);
      Nlp::state(out, i + 1) -= lambda;
    }
    Nlp::state(out, kN) += terminal_.gradient;
    for (const CouplingTerm& t : P::kCoupling) {
      out[Nlp::state_index(t.at_end ? kN : 0, t.component)] += Scalar(t.coefficient) * y[Nlp::kContinuity + t.row];
    }
  }
  Scalar objective_slope(const Vector& d) const {
    Scalar s = terminal_.gradient.dot(Nlp::state(d, kN));
    for (int i = 0; i < kN; ++i) s += stage_[i].cost_gradient.dot(Nlp::stage_input(d, i));
    return s;
  }
  void jacobian_times(const Vector& d, ConVector& out) const {
    for (int i = 0; i < kN; ++i) {
      const StageVec dv = Nlp::stage_input(d, i);
      out.template segment<kNx>(kNx * i) = stage_[i].jacobian * dv - Nlp::state(d, i + 1);
      out.template segment<kNg>(kEq + kNg * i) = stage_[i].g_jacobian * dv;
    }
    out.template segment<kNc>(Nlp::kContinuity).setZero();
    for (const CouplingTerm& t : P::kCoupling) {
      out[Nlp::kContinuity + t.row] += Scalar(t.coefficient) * d[Nlp::state_index(t.at_end ? kN : 0, t.component)];
    }
  }

  // The condensed QP at x with constraint values c (see the header comment).
  void assemble(const Nlp& nlp, const Vector& x, const ConVector& c, const Vector& xl,
                const Vector& xu, Scalar elastic_weight, QpData& qp) const {
    {
      [[maybe_unused]] const Scope probe(ProbePoint::kCondenseCurvature);
      qp.H.setZero();
      qp.g.setZero();
    }
    Sensitivity z = Sensitivity::Zero();
    if constexpr (kFreeStart) z.template leftCols<kNx>().setIdentity();
    StateVec e = StateVec::Zero();
    for (int i = 0; i < kN; ++i) {
      if (i > 0) set_state_rows(i, z, e, x, xl, xu, qp);
      // W_i is zero beyond the columns of dx_0, du_0..du_i, and xi: W_i's
      // copies and products run over those (the same sums, the rest zero).
      const int active = kZ0 + kNu * (i + 1);
      StageSensitivity wi = StageSensitivity::Zero();
      StageVec ei = StageVec::Zero();
      {
        [[maybe_unused]] const Scope probe(ProbePoint::kCondenseSensitivity);
        wi.template topRows<kNx>().leftCols(active) = z.leftCols(active);
        wi.template topRows<kNx>().col(kXi) = z.col(kXi);
        for (int k = 0; k < kNu; ++k) wi(kNx + k, kZ0 + kNu * i + k) = Scalar(1);
        ei.template head<kNx>() = e;
      }
      add_curvature(stage_[i].hessian, seeded_rows(wi), seeded_part(ei), active, qp);
      {
        [[maybe_unused]] const Scope probe(ProbePoint::kCondenseCurvature);
        qp.g.noalias() += wi.transpose() * stage_[i].cost_gradient;
      }
      set_path_rows(nlp, i, wi, ei, active, c, qp);
      [[maybe_unused]] const Scope probe(ProbePoint::kCondenseSensitivity);
      const StateVec ci = c.template segment<kNx>(kNx * i);
      z.leftCols(active).noalias() = stage_[i].jacobian.lazyProduct(wi.leftCols(active));
      z.col(kXi).noalias() = stage_[i].jacobian.lazyProduct(wi.col(kXi));
      z.col(kXi) -= ci;
      e = stage_[i].jacobian * ei + ci;
    }
    set_state_rows(kN, z, e, x, xl, xu, qp);
    add_curvature(terminal_.hessian, z, e, kXi, qp);
    {
      [[maybe_unused]] const Scope probe(ProbePoint::kCondenseCurvature);
      qp.g.noalias() += z.transpose() * terminal_.gradient;
      for (int k = 1; k < kQpVars; ++k) {  // the upper triangle by symmetry
        for (int j = 0; j < k; ++j) qp.H(j, k) = qp.H(k, j);
      }
    }
    set_coupling_rows(z, e, c, qp);
    if constexpr (!kFreeStart && kNg > 0) leave_out_constant_rows(stage_[0], qp);
    qp.g[kXi] += elastic_weight;
    qp.H(kXi, kXi) += elastic_weight > 0 ? elastic_weight : Scalar(1);
    set_bounds(x, xl, xu, elastic_weight, qp);
  }

  // A fixed x_0 moved by dx_0 after assemble (the real-time iteration's
  // feedback, no new linearisation or condensing): the linearised dynamics
  // start from e_0 = dx_0, so e_i gains G_i dx_0 (G_0 = I, G_{i+1} = A_i G_i)
  // and the QP's vectors change linearly: the rows' bounds by the rows on
  // G_i dx_0, and g by sum_i W_i' H_i (G_i dx_0, 0) + Z_N' H_N G_N dx_0,
  // summed backwards (lambda_N = H_N G_N dx_0, lambda_i = q_i^x + A_i' lambda_{i+1},
  // g_du_i += q_i^u + B_i' lambda_{i+1}). O(N kNx kStride), no kQpVars^2 term.
  // The constraint values for recover are c + jacobian_times(dx_0).
  void move_initial_state(const StateVec& dx0, QpData& qp) const
    requires(!kFreeStart)
  {
    std::array<StateVec, kN + 1> de;
    de[0] = dx0;
    for (int i = 0; i < kN; ++i) {
      de[i + 1] = stage_[i].jacobian.template leftCols<kNx>() * de[i];
      shift_rows(i, de, qp);
    }
    StateVec lambda = terminal_.hessian * de[kN];
    for (int i = kN - 1; i >= 0; --i) {
      StageVec e = StageVec::Zero();
      e.template head<kNx>() = de[i];
      const SeededVec he = stage_[i].hessian * seeded_part(e);
      StageVec q = stage_[i].jacobian.transpose() * lambda;
      const auto seeded = StageLayout<P>::seeded();
      for (int a = 0; a < kSeeds; ++a) q[seeded[a]] += he[a];
      qp.g.template segment<kNu>(kZ0 + kNu * i) += q.template tail<kNu>();
      lambda = q.template head<kNx>();
    }
    if constexpr (kNc > 0) {
      for (const CouplingTerm& t : P::kCoupling) {
        if (t.at_end) qp.b[t.row] -= Scalar(t.coefficient) * de[kN][t.component];
      }
    }
  }

  // The full-space step and multipliers from the QP's solution.
  void recover(const ConVector& c, const QpOut& r, Vector& d, ConVector& y, Vector& y_bound,
               Scalar& xi) const {
    xi = r.x[kXi];
    d.setZero();
    y.setZero();
    y_bound.setZero();
    if constexpr (kFreeStart) {
      Nlp::state(d, 0) = r.x.template head<kNx>();
      Nlp::state(y_bound, 0) = r.y_bound.template head<kNx>();
    }
    for (int i = 0; i < kN; ++i) {
      Nlp::control(d, i) = r.x.template segment<kNu>(kZ0 + kNu * i);
      Nlp::control(y_bound, i) = r.y_bound.template segment<kNu>(kZ0 + kNu * i);
      Nlp::state(d, i + 1) = stage_[i].jacobian * Nlp::stage_input(d, i) +
                             (Scalar(1) - xi) * c.template segment<kNx>(kNx * i);
      y.template segment<kNg>(kEq + kNg * i) = r.y_ineq.template segment<kNg>(kStateRows + kNg * i);
      int m = 0;
      for (int k = 0; k < kNx; ++k) {
        if (!P::kBoundedStates[k]) continue;
        y_bound[Nlp::state_index(i + 1, k)] = r.y_ineq[kBoundedPerNode * i + m++];
      }
    }
    y.template segment<kNc>(Nlp::kContinuity) = r.y_eq;
    recover_continuity_multipliers(d, y, y_bound);
  }

 protected:  // StructuredSubproblem shares the stage blocks and the multiplier recovery
  // The lower triangle of qp.H += W' H W, and qp.g += W' H E, where W is
  // zero outside its first `active` columns and the xi column.
  template <int kRows>
  static void add_curvature(const Eigen::Matrix<Scalar, kRows, kRows>& h,
                            const Eigen::Matrix<Scalar, kRows, kQpVars>& w,
                            const Eigen::Matrix<Scalar, kRows, 1>& e, int active, QpData& qp) {
    [[maybe_unused]] const Scope probe(ProbePoint::kCondenseCurvature);
    const auto column = [active](int m) { return m < active ? m : kXi; };
    Eigen::Matrix<Scalar, kRows, kQpVars> hw;
    for (int m = 0; m <= active; ++m) hw.col(column(m)).noalias() = h * w.col(column(m));
    for (int mb = 0; mb <= active; ++mb) {
      const int b = column(mb);
      for (int ma = mb; ma <= active; ++ma) qp.H(column(ma), b) += w.col(column(ma)).dot(hw.col(b));
    }
    const Eigen::Matrix<Scalar, kRows, 1> he = h * e;
    for (int m = 0; m <= active; ++m) qp.g[column(m)] += w.col(column(m)).dot(he);
  }
  // convexify_blocks' projection of one symmetric block (a 6 x 6 here:
  // Eigen's fixed-size tridiagonal QR, no heap).
  template <int kRows>
  static bool mirror(Eigen::Matrix<Scalar, kRows, kRows>& h, Scalar relative_floor, Scalar absolute_floor) {
    if (!h.allFinite()) return false;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, kRows, kRows>> eig(h);
    if (eig.info() != Eigen::Success) return false;
    const Eigen::Matrix<Scalar, kRows, 1> lambda = eig.eigenvalues().cwiseAbs();
    const Scalar floor = relative_floor * lambda.maxCoeff() + absolute_floor;
    const Eigen::Matrix<Scalar, kRows, kRows>& v = eig.eigenvectors();
    h.noalias() = v.lazyProduct(lambda.cwiseMax(floor).asDiagonal() * v.transpose());
    return true;
  }
  // The seeded inputs' rows of a stage-input vector or matrix.
  template <class M>
  static Eigen::Matrix<Scalar, kSeeds, M::ColsAtCompileTime> seeded_rows(const M& m) {
    Eigen::Matrix<Scalar, kSeeds, M::ColsAtCompileTime> r;
    const auto seeded = StageLayout<P>::seeded();
    for (int a = 0; a < kSeeds; ++a) r.row(a) = m.row(seeded[a]);
    return r;
  }
  static SeededVec seeded_part(const StageVec& v) { return seeded_rows(v); }

  // The masked state bounds at node i >= 1 as rows on dx_i = Z_i w + e_i.
  void set_state_rows(int i, const Sensitivity& z, const StateVec& e, const Vector& x,
                      const Vector& xl, const Vector& xu, QpData& qp) const {
    [[maybe_unused]] const Scope probe(ProbePoint::kCondenseRows);
    if constexpr (kBoundedPerNode > 0) {  // else C may have no rows to name
      int row = kBoundedPerNode * (i - 1);
      for (int k = 0; k < kNx; ++k) {
        if (!P::kBoundedStates[k]) continue;
        const int full = Nlp::state_index(i, k);
        qp.C.row(row) = z.row(k);
        qp.cl[row] = xl[full] - x[full] - e[k];
        qp.cu[row] = xu[full] - x[full] - e[k];
        ++row;
      }
    }
  }

  // gl <= g_i + D_i (W_i w + E_i) + xi shift <= gu; W_i zero beyond its
  // first `active` columns and xi.
  void set_path_rows(const Nlp& nlp, int i, const StageSensitivity& wi, const StageVec& ei, int active,
                     const ConVector& c, QpData& qp) const {
    [[maybe_unused]] const Scope probe(ProbePoint::kCondenseRows);
    if constexpr (kNg > 0) {
      const auto& s = stage_[i];
      const Eigen::Matrix<Scalar, kNg, 1> offset = s.g_jacobian * ei;
      const auto& lo = nlp.data().g_lower[i];
      const auto& up = nlp.data().g_upper[i];
      for (int j = 0; j < kNg; ++j) {
        const int row = kStateRows + kNg * i + j;
        const Scalar gj = c[kEq + kNg * i + j];
        qp.C.row(row).setZero();  // whole: zeroing only the rest put the MPC image over its flash budget
        qp.C.row(row).leftCols(active) = s.g_jacobian.row(j).lazyProduct(wi.leftCols(active));
        qp.C(row, kXi) = s.g_jacobian.row(j).dot(wi.col(kXi)) + violation_shift(gj, lo[j], up[j]);
        qp.cl[row] = lo[j] - gj - offset[j];
        qp.cu[row] = up[j] - gj - offset[j];
      }
    }
  }

  // With x_0 fixed, a stage-0 row with no coefficient on du_0 (its QP row is
  // its derivative in u_0, dg_0/du_0, as dx_0 = 0) depends on the measured
  // x_0 alone: no step changes it, and a measurement that violates it by any
  // amount (1e-7 inside an obstacle) would make the QP infeasible. It is left
  // out of the QP, as acados leaves such rows out at stage 0; its value stays
  // in c, so the SQP's feasibility residual still reports it.
  static void leave_out_constant_rows(const StageDerivatives<P>& s, QpData& qp) {
    for (int j = 0; j < kNg; ++j) {
      if (!(s.g_jacobian.row(j).template tail<kNu>().array() == Scalar(0)).all()) continue;
      const int row = kStateRows + j;
      qp.C(row, kXi) = Scalar(0);
      qp.cl[row] = -std::numeric_limits<Scalar>::infinity();
      qp.cu[row] = std::numeric_limits<Scalar>::infinity();
    }
  }

  // move_initial_state's rows: the state bounds at node i + 1 and the path
  // rows of stage i see the offsets de[i + 1] and (de[i], 0).
  void shift_rows(int i, const std::array<StateVec, kN + 1>& de, QpData& qp) const {
    int row = kBoundedPerNode * i;
    for (int k = 0; k < kNx; ++k) {
      if (!P::kBoundedStates[k]) continue;
      qp.cl[row] -= de[i + 1][k];
      qp.cu[row] -= de[i + 1][k];
      ++row;
    }
    if constexpr (kNg > 0) {
      const Eigen::Matrix<Scalar, kNg, 1> shift = stage_[i].g_jacobian.template leftCols<kNx>() * de[i];
      for (int j = 0; j < kNg; ++j) {
        qp.cl[kStateRows + kNg * i + j] -= shift[j];
        qp.cu[kStateRows + kNg * i + j] -= shift[j];
      }
    }
  }

  // c_r + C0 dx_0 + CN dx_N = xi c_r, with unit curvature along the
  // components of dx_0 a row fixes alone (start_components_fixed_alone).
  void set_coupling_rows(const Sensitivity& zn, const StateVec& en, const ConVector& c, QpData& qp) const {
    [[maybe_unused]] const Scope probe(ProbePoint::kCondenseRows);
    if constexpr (kNc > 0) {
      qp.A.setZero();
      Eigen::Matrix<Scalar, kNc, 1> offset = Eigen::Matrix<Scalar, kNc, 1>::Zero();
      for (const CouplingTerm& t : P::kCoupling) {
        if (t.at_end) {
          qp.A.row(t.row) += Scalar(t.coefficient) * zn.row(t.component);
          offset[t.row] += Scalar(t.coefficient) * en[t.component];
        } else if constexpr (kFreeStart) {
          qp.A(t.row, t.component) += Scalar(t.coefficient);
        }
      }
      for (int r = 0; r < kNc; ++r) {
        const Scalar cr = c[Nlp::kContinuity + r];
        qp.A(r, kXi) -= cr;
        qp.b[r] = -cr - offset[r];
      }
      constexpr auto fixed = start_components_fixed_alone<P>();
      for (int k = 0; k < kNx; ++k) {
        if (fixed[k]) qp.H(k, k) += Scalar(1);
      }
    }
  }

  static void set_bounds(const Vector& x, const Vector& xl, const Vector& xu, Scalar elastic_weight,
                         QpData& qp) {
    [[maybe_unused]] const Scope probe(ProbePoint::kCondenseRows);
    if constexpr (kFreeStart) {
      qp.xl.template head<kNx>() = Nlp::state(xl, 0) - Nlp::state(x, 0);
      qp.xu.template head<kNx>() = Nlp::state(xu, 0) - Nlp::state(x, 0);
    }
    for (int i = 0; i < kN; ++i) {
      qp.xl.template segment<kNu>(kZ0 + kNu * i) = Nlp::control(xl, i) - Nlp::control(x, i);
      qp.xu.template segment<kNu>(kZ0 + kNu * i) = Nlp::control(xu, i) - Nlp::control(x, i);
    }
    qp.xl[kXi] = Scalar(0);
    qp.xu[kXi] = elastic_weight > 0 ? Scalar(1) : Scalar(0);
  }

  // Stationarity in x_{i+1} of the full-space QP gives, from i = N-1 down,
  //   lambda_i = (H_{i+1} dv_{i+1} + grad_{i+1} + [A B]_{i+1}' lambda_{i+1}
  //               + D_{i+1}' mu_{i+1})_x + y_bound_{i+1} + coupling terms,
  // and, for a fixed x_0, the bound multiplier of x_0 from stationarity in x_0.
  void recover_continuity_multipliers(const Vector& d, ConVector& y, Vector& y_bound) const {
    Vector rest = y_bound;
    for (const CouplingTerm& t : P::kCoupling) {
      rest[Nlp::state_index(t.at_end ? kN : 0, t.component)] += Scalar(t.coefficient) * y[Nlp::kContinuity + t.row];
    }
    StateVec lambda = Nlp::state(rest, kN) + terminal_.hessian * Nlp::state(d, kN) + terminal_.gradient;
    y.template segment<kNx>(kNx * (kN - 1)) = lambda;
    for (int i = kN - 1; i >= 0; --i) {
      const StateVec through = stage_gradient(i, d, y, lambda).template head<kNx>();
      if (i == 0) {
        if constexpr (!kFreeStart) Nlp::state(y_bound, 0) = -(through + Nlp::state(rest, 0));
        break;
      }
      lambda = Nlp::state(rest, i) + through;
      y.template segment<kNx>(kNx * (i - 1)) = lambda;
    }
  }
  // H_i dv_i + grad_i + [A B]_i' lambda_i + D_i' mu_i.
  StageVec stage_gradient(int i, const Vector& d, const ConVector& y, const StateVec& lambda) const {
    const StageDerivatives<P>& s = stage_[i];
    StageVec r = s.cost_gradient + s.jacobian.transpose() * lambda +
                 s.g_jacobian.transpose() * y.template segment<kNg>(kEq + kNg * i);
    const SeededVec hd = s.hessian * seeded_part(Nlp::stage_input(d, i));
    const auto seeded = StageLayout<P>::seeded();
    for (int a = 0; a < kSeeds; ++a) r[seeded[a]] += hd[a];
    return r;
  }

  std::array<StageDerivatives<P>, kN> stage_{};
  TerminalDerivatives<P> terminal_{};
};

}  // namespace sailopt
