// SPDX-License-Identifier: BSD-2-Clause
// The SQP's QP subproblem of a ShootingNlp with its stage structure kept:
// a primal-dual interior point whose Newton systems are solved by a
// Riccati recursion (as HPIPM's ocp_qp_ipm), O(N (nx + nu)^3) time and
// O(N (nx + nu)^2) memory per QP, against the condensed path's (condensing.hpp)
// O(N^2) memory and about O(N^3) time.
//
// The QP, in the stage variables v_i = (dx_i, du_i), dx_N and Powell's
// elastic variable xi (condensing.hpp: every linearised row scaled by 1 - xi):
//   min  sum_i 1/2 v_i'Q_i v_i + q_i'v_i + 1/2 dx_N'Q_N dx_N + q_N'dx_N + 1/2 h xi^2 + g xi
//        (+ xi times the cross vectors and dx_N'Q_N0 dx_0, which the convexification adds)
//   s.t. dx_{i+1} = A_i v_i + b_i + f_i xi,  dx_0 fixed, or free within bounds,
//        C_0 dx_0 + C_N dx_N + c_r (1 - xi) = 0  (the coupling rows),
//        bounds on du_i and the masked dx_i (nodes 1..N), path rows
//        gl <= D_i v_i + d_i xi <= gu, 0 <= xi <= xi_upper.
// On the manifold of the dynamics this is the condensed QP exactly: the
// same objective, rows and bounds, so the SQP's convexification (rho over
// the coupling rows and the working set's rows, delta over dx_0, du and
// xi) means the same here, and Hessian positive definiteness of the
// condensed QP is the Riccati recursion's pivots being positive and the
// reduced Hessian in (dx_0, xi) being positive definite (its test, before
// any iteration).
//
// The border. The Riccati recursion solves the LQ problem from a given
// dx_0; the Newton system's other unknowns, t = (dx_0 if free, xi, the
// coupling rows' multipliers nu), enter it linearly: its solution is
// T_0 + sum_j t_j T_j, one LQ solution T_j per unknown (a unit dx_0, the
// xi column's offsets f and cross vectors, a unit nu's gradient C_N'e_r at
// x_N), and their own equations (stationarity in dx_0 and xi, the coupling
// rows) are then a dense system of size nx + 1 + nc in t (Schur complement
// of the stages). With a fixed x_0 and no coupling rows it is xi's scalar
// equation. The stationarity in dx_0 along an LQ solution is the gradient
// of its value function, P_0 dx_0 + p_0 (the envelope theorem).
//
// Why an interior point, not a Riccati-based active set or dual Newton:
//  - cost per iteration: one Riccati factorisation of the stage blocks
//    plus their barrier terms, O(N (nx + nu)^3), and three solves; an
//    active-set change of a state bound turns the stage-wise recursion into
//    a constrained one (rank changes, propagated state constraints), which
//    has no O(N) update.
//  - worst-case iterations: Mehrotra's predictor-corrector needs 10 to 30
//    whatever the number of active constraints; a primal active set needs
//    one iteration per change of the working set, up to the number of
//    constraints (it grows with N), and a dual Newton method may need many
//    more line-search steps on degenerate problems.
//  - warm start in the controller: an interior point gains little from a
//    previous working set (the controller's shifted set is accepted and
//    ignored), so a warm RTI step costs a whole IPM; the condensed active
//    set's warm start is the better choice at short horizons (docs/structured-qp.md).
//  - certification: the result is checked as the dense QP's (qp.hpp): an
//    independent KKT check of the returned point on the given QP, each
//    residual relative to the magnitude of its terms at most certify_tol;
//    a point that fails it is kNumericalFailure, never kOptimal. A
//    non-elastic QP whose interior point makes no progress on its primal
//    residual is reported kInfeasible without a Farkas certificate (the
//    SQP's answer to it is the elastic QP, which is always feasible).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sailopt/core/probe.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/stage.hpp"

namespace sailopt {

// The structured QP's data (header comment), with the condensed QP's row
// and bound numbering for the working set: state rows kB (i - 1) + m of
// node i, path rows kStateRows + kNg i + j, bounds k of a free dx_0,
// kZ0 + kNu i + k of du_i and kXi of xi.
// The stage blocks are read from the linearisation the QP is built from
// (the subproblem's stage derivatives: [A_i B_i], D_i and the Hessian
// blocks), not copied: the QP holds per stage what the convexification adds
// to them (Q_i's diagonal and the active path rows' weights), its own
// gradients, offsets and bounds. Its Hessian blocks Q(i) are formed where
// they are read.
template <class P, class S = double>
struct StructuredQpData {
  using Scalar = S;
  static constexpr int kN = P::kN, kNx = P::kNx, kNu = P::kNu, kNg = P::kNg, kNc = P::kNc, kStride = kNx + kNu;
  static constexpr int kSeeds = StageLayout<P>::kSeeds;
  static constexpr bool kFreeStart = P::kInitialState == InitialState::kFree;
  static constexpr int kZ0 = kFreeStart ? kNx : 0;
  static constexpr int kB = [] {
    int n = 0;
    for (bool b : P::kBoundedStates) n += b ? 1 : 0;
    return n;
  }();
  static constexpr int kEq = kNc;  // the coupling rows (the SQP's equality rows)
  static constexpr int kXi = kZ0 + kNu * kN, kQpVars = kXi + 1, kStateRows = kB * kN, kQpIneq = kStateRows + kNg * kN;
  using StageMat = Eigen::Matrix<Scalar, kStride, kStride>;
  using StageVec = Eigen::Matrix<Scalar, kStride, 1>;
  using StateMat = Eigen::Matrix<Scalar, kNx, kNx>;
  using StateVec = Eigen::Matrix<Scalar, kNx, 1>;
  using ControlVec = Eigen::Matrix<Scalar, kNu, 1>;
  using PathVec = Eigen::Matrix<Scalar, kNg, 1>;
  using CouplingMat = Eigen::Matrix<Scalar, kNc, kNx>;
  using CouplingVec = Eigen::Matrix<Scalar, kNc, 1>;
  using WorkingSet = QpWorkingSet<kQpVars, kQpIneq>;
  using MaskedVec = Eigen::Matrix<Scalar, kB, 1>;  // the masked components of a state

  // The linearisation, set by the subproblem's assemble: read by the solve
  // that follows, before the next linearisation.
  const std::array<StageDerivatives<P>, kN>* stages = nullptr;
  std::array<StageVec, kN> Q_diagonal;  // added to the diagonal of the stage's Hessian block
  std::array<PathVec, kN> path_weight;  // rho on the active path rows: rho D_i'e_j e_j'D_i added to Q_i
  StateMat Q0_coupling = StateMat::Zero();  // rho C0'C0, added to Q_0's dx_0 block (free dx_0)
  StateVec q_xi0 = StateVec::Zero();        // -rho C0'c_r, added to stage 0's xi cross vector (free dx_0)
  std::array<StageVec, kN> q;
  std::array<StateVec, kN> b;  // the offsets f_i of xi are -b_i
  StateMat QN;
  StateMat QN_x0 = StateMat::Zero();  // the objective's dx_N'QN_x0 dx_0 (free dx_0)
  StateVec qN, qN_xi;
  Scalar h_xi = 1, g_xi = 0, xi_upper = 0;
  StateVec x0 = StateVec::Zero();  // a fixed dx_0
  StateVec x0l, x0u;               // a free dx_0's bounds
  CouplingMat C0 = CouplingMat::Zero(), CN = CouplingMat::Zero();  // C0 zero with a fixed dx_0
  CouplingVec cr = CouplingVec::Zero();
  std::array<ControlVec, kN> ul, uu;
  std::array<MaskedVec, kN + 1> xl, xu;  // the masked components of nodes 1..N
  std::array<PathVec, kN> d_xi, gl, gu;

  const Eigen::Matrix<Scalar, kNx, kStride>& A(int i) const { return (*stages)[i].jacobian; }
  const Eigen::Matrix<Scalar, kNg, kStride>& D(int i) const { return (*stages)[i].g_jacobian; }
  StateVec f(int i) const { return -b[i]; }
  // The Hessian block of stage i: the linearisation's, with what the
  // convexification added.
  StageMat Q(int i) const {
    StageMat m;
    if constexpr (kSeeds == kStride) m = (*stages)[i].hessian;  // every input seeded: the block itself
    else m = dense_hessian((*stages)[i]);
    m.diagonal() += Q_diagonal[i];
    if constexpr (kNg > 0) m.noalias() += D(i).transpose() * path_weight[i].asDiagonal() * D(i);
    if constexpr (kFreeStart && kNc > 0) {
      if (i == 0) m.template topLeftCorner<kNx, kNx>() += Q0_coupling;
    }
    return m;
  }
  // Q(i) v, without forming Q(i).
  StageVec Q_times(int i, const StageVec& v) const {
    const auto& h = (*stages)[i].hessian;
    StageVec r = Q_diagonal[i].cwiseProduct(v);
    if constexpr (kSeeds == kStride) {
      r.noalias() += h * v;
    } else {
      constexpr auto seeded = StageLayout<P>::seeded();
      for (int a = 0; a < kSeeds; ++a) {
        for (int b = 0; b < kSeeds; ++b) r[seeded[a]] += h(a, b) * v[seeded[b]];
      }
    }
    if constexpr (kNg > 0) r.noalias() += D(i).transpose() * path_weight[i].cwiseProduct(D(i) * v);
    if constexpr (kFreeStart && kNc > 0) {
      if (i == 0) r.template head<kNx>() += Q0_coupling * v.template head<kNx>();
    }
    return r;
  }
  // The Hessian's cross terms of xi and v_i (the convexification's).
  StageVec q_xi(int i) const {
    StageVec v = StageVec::Zero();
    if constexpr (kNg > 0) v.noalias() = D(i).transpose() * path_weight[i].cwiseProduct(d_xi[i]);
    if constexpr (kFreeStart && kNc > 0) {
      if (i == 0) v.template head<kNx>() += q_xi0;
    }
    return v;
  }

  // The SQP's convexification (sqp.hpp, augment) in these variables: delta
  // on dx_0 (free), du and xi (the condensed QP's variables), rho (r'z -
  // target)^2 / 2 over the coupling rows and the working set's rows and
  // bounds; negative values undo it.
  void augment(Scalar rho, Scalar delta, const WorkingSet& ws) {
    h_xi += delta;
    for (int i = 0; i < kN; ++i) Q_diagonal[i].template tail<kNu>().array() += delta;
    if constexpr (kFreeStart) Q_diagonal[0].template head<kNx>().array() += delta;
    if (rho == 0) return;
    const auto target = [&](signed char side, Scalar lo, Scalar hi) { return side < 0 ? lo : hi; };
    if constexpr (kFreeStart) {
      for (int k = 0; k < kNx; ++k) {
        const signed char side = ws.bounds[k];
        const Scalar t = target(side, x0l[k], x0u[k]);
        if (side == 0 || !std::isfinite(t)) continue;
        Q_diagonal[0][k] += rho;
        q[0][k] -= rho * t;
      }
    }
    for (int i = 0; i < kN; ++i) {
      for (int k = 0; k < kNu; ++k) {
        const signed char side = ws.bounds[kZ0 + kNu * i + k];
        const Scalar t = target(side, ul[i][k], uu[i][k]);
        if (side == 0 || !std::isfinite(t)) continue;
        Q_diagonal[i][kNx + k] += rho;
        q[i][kNx + k] -= rho * t;
      }
      if constexpr (kNg > 0) augment_path_rows(i, rho, ws);
    }
    for (int node = 1; node <= kN; ++node) {
      int m = 0;
      for (int k = 0; k < kNx; ++k) {
        if (!P::kBoundedStates[k]) continue;
        const signed char side = ws.rows[kB * (node - 1) + m];
        const Scalar t = target(side, xl[node][m], xu[node][m]);
        ++m;
        if (side == 0 || !std::isfinite(t)) continue;
        if (node == kN) {
          QN(k, k) += rho;
          qN[k] -= rho * t;
        } else {
          Q_diagonal[node][k] += rho;
          q[node][k] -= rho * t;
        }
      }
    }
    if constexpr (kNc > 0) augment_coupling_rows(rho);
    const signed char side = ws.bounds[kXi];
    if (side != 0) {
      h_xi += rho;
      g_xi -= rho * (side < 0 ? Scalar(0) : xi_upper);
    }
  }
  // augment's path rows of stage i (each with its xi column).
  void augment_path_rows(int i, Scalar rho, const WorkingSet& ws) {
    for (int j = 0; j < kNg; ++j) {
      const signed char side = ws.rows[kStateRows + kNg * i + j];
      const Scalar t = side < 0 ? gl[i][j] : gu[i][j];
      if (side == 0 || !std::isfinite(t)) continue;
      const StageVec row = D(i).row(j).transpose();
      path_weight[i][j] += rho;
      h_xi += rho * d_xi[i][j] * d_xi[i][j];
      q[i] -= (rho * t) * row;
      g_xi -= rho * t * d_xi[i][j];
    }
  }
  // augment's coupling rows: rho/2 |C0 dx_0 + CN dx_N - c_r xi + c_r|^2,
  // whose dx_0-dx_N part is the cross term QN_x0.
  void augment_coupling_rows(Scalar rho) {
    QN.noalias() += rho * CN.transpose() * CN;
    qN.noalias() += rho * CN.transpose() * cr;
    qN_xi.noalias() -= rho * CN.transpose() * cr;
    h_xi += rho * cr.squaredNorm();
    g_xi -= rho * cr.squaredNorm();
    if constexpr (kFreeStart) {
      Q0_coupling.noalias() += rho * C0.transpose() * C0;
      q[0].template head<kNx>().noalias() += rho * C0.transpose() * cr;
      q_xi0.noalias() -= rho * C0.transpose() * cr;
      QN_x0.noalias() += rho * CN.transpose() * C0;
    }
  }
  // The convexification's scales (sqp.hpp, convexification_scales) as the
  // condensed QP's: its Hessian's largest diagonal entry (the largest entry
  // where it is positive semidefinite) and the sum of its equality and
  // inequality rows' largest squared norms, by recursions over the stages
  // instead of forming it. du_i's column is (0, e) at stage i and then the
  // free response, so its diagonal is R_i + B_i' S_{i+1} B_i with
  // S_i = Qxx_i + Ax_i' S_{i+1} Ax_i, S_N = Q_N, and a free dx_0's is S_0's;
  // xi's column is the response z to the offsets f.
  Scalar hessian_scale() const {
    StateMat s = QN;
    Scalar scale = 0;
    for (int i = kN - 1; i >= 0; --i) {
      const auto ax = A(i).template leftCols<kNx>();
      const auto bu = A(i).template rightCols<kNu>();
      const StageMat qi = Q(i);
      const Eigen::Matrix<Scalar, kNu, kNu> uu = qi.template bottomRightCorner<kNu, kNu>() + bu.transpose() * s * bu;
      scale = std::max(scale, uu.diagonal().cwiseAbs().maxCoeff());
      s = (qi.template topLeftCorner<kNx, kNx>() + ax.transpose() * s * ax).eval();
    }
    if constexpr (kFreeStart) scale = std::max(scale, s.diagonal().cwiseAbs().maxCoeff());
    StateVec z = StateVec::Zero();
    Scalar xi = h_xi;
    for (int i = 0; i < kN; ++i) {
      xi += z.dot(Q(i).template topLeftCorner<kNx, kNx>() * z);
      z = (A(i).template leftCols<kNx>() * z + f(i)).eval();
    }
    xi += z.dot(QN * z);
    return std::max(scale, std::abs(xi));
  }
  // The rows on dx_i = Z_i w + e_i: |Z_i row k|^2 = G_i(k, k) + z_i(k)^2 with
  // the Gramian of dx_0's and the controls' columns G_{i+1} = Ax G_i Ax' + B B'
  // (G_0 = I for a free dx_0, else 0) and xi's column z; a path row adds
  // its control part and its xi column; a coupling row C0 dx_0 + CN dx_N its
  // dx_0 part through Phi_N = Ax_{N-1} .. Ax_0.
  Scalar row_scale() const {
    StateMat g = StateMat::Zero();
    if constexpr (kFreeStart) g.setIdentity();
    StateMat phi = StateMat::Identity();
    StateVec z = StateVec::Zero();
    Scalar scale = 0;
    for (int i = 0; i <= kN; ++i) {
      for (int k = 0; k < kNx && i > 0; ++k) {
        if (P::kBoundedStates[k]) scale = std::max(scale, g(k, k) + z[k] * z[k]);
      }
      if (i == kN) break;
      const auto ax = A(i).template leftCols<kNx>();
      const auto bu = A(i).template rightCols<kNu>();
      if constexpr (kNg > 0) {
        const auto dx = D(i).template leftCols<kNx>();
        const PathVec through = dx * z + d_xi[i];
        const PathVec norms = (dx * g * dx.transpose()).diagonal() +
                              D(i).template rightCols<kNu>().rowwise().squaredNorm() + through.cwiseAbs2();
        scale = std::max(scale, norms.maxCoeff());
      }
      g = (ax * g * ax.transpose() + bu * bu.transpose()).eval();
      z = (ax * z + f(i)).eval();
      if constexpr (kFreeStart && kNc > 0) phi = (ax * phi).eval();
    }
    if constexpr (kNc > 0) {
      const CouplingVec through = CN * z - cr;
      CouplingVec norms = (CN * g * CN.transpose()).diagonal() + through.cwiseAbs2();
      if constexpr (kFreeStart) {
        norms += (2 * (CN * phi).cwiseProduct(C0)).rowwise().sum() + C0.rowwise().squaredNorm();
      }
      scale += norms.maxCoeff();
    }
    return scale;
  }
  // The real-time iteration's regularisation: delta on du only.
  void regularise_controls(Scalar delta) {
    for (StageVec& d : Q_diagonal) d.template tail<kNu>().array() += delta;
  }
};

// The interior point on StructuredQpData (header comment). The workspace
// (the Riccati factors, the border's LQ solutions, the slacks and
// multipliers) is this object: O(N (nx + nu)^2).
template <class P, class S = double>
class RiccatiQp {
 public:
  using Data = StructuredQpData<P, S>;
  using Scalar = S;
  static constexpr int kN = Data::kN, kNx = Data::kNx, kNu = Data::kNu, kNg = Data::kNg, kNc = Data::kNc;
  static constexpr int kStride = Data::kStride, kB = Data::kB, kR = kNu + kB + kNg, kZ0 = Data::kZ0;
  static constexpr bool kFreeStart = Data::kFreeStart;
  // The border's unknowns (header comment): dx_0 (free), xi, nu.
  static constexpr int kBorderXi = kZ0, kBorderNu = kZ0 + 1, kBorder = kZ0 + 1 + kNc;
  using StageVec = typename Data::StageVec;
  using StateVec = typename Data::StateVec;
  using StateMat = typename Data::StateMat;
  using ControlVec = typename Data::ControlVec;
  using CouplingVec = typename Data::CouplingVec;
  using RowVec = Eigen::Matrix<Scalar, kR, 1>;
  using TerminalRowVec = Eigen::Matrix<Scalar, kB, 1>;
  using StartVec = Eigen::Matrix<Scalar, kZ0, 1>;
  using BorderVec = Eigen::Matrix<Scalar, kBorder, 1>;
  using BorderMat = Eigen::Matrix<Scalar, kBorder, kBorder>;
  using WorkingSet = typename Data::WorkingSet;
  using Settings = BasicQpSettings<Scalar>;

  struct Result {
    QpStatus status = QpStatus::kNumericalFailure;
    int iterations = 0;
    std::array<StageVec, kN> v;       // (dx_i, du_i)
    StateVec xN;
    Scalar xi = 0;
    std::array<StateVec, kN> lambda;  // of dx_{i+1} = A_i v_i + ...
    CouplingVec nu;                   // of the coupling rows
    std::array<RowVec, kN> y;         // rows of stage i: du_i, masked dx_i, path; < 0 at the lower side
    TerminalRowVec yN;
    StartVec y_start;                 // a free dx_0's bounds
    Scalar y_xi = 0;
    WorkingSet working_set;
    BasicQpKkt<Scalar> kkt{};
    Scalar objective = 0;
  };

  // The warm start is accepted for the dense QP's interface and not used.
  [[nodiscard]] const Result& solve(const Data& qp, const Settings& settings = {},
                                    const WorkingSet* /*warm_start*/ = nullptr);

 private:
  // Both sides of a block of rows lo <= r <= hi: slacks s and multipliers
  // l of the finite sides (an infinite side keeps s = 1, l = 0), the
  // Newton direction and the complementarity target of each.
  template <int kRows>
  struct Sides {
    using Vec = Eigen::Matrix<Scalar, kRows, 1>;
    Vec lo, hi, sl, su, ll, lu, dsl, dsu, dll, dlu, rcl, rcu, rpl, rpu;
    // The start at row values r: no direction yet (the workspace is the
    // solver object, uninitialised where it lives on the stack).
    void init(const Vec& r) {
      dsl.setZero();
      dsu.setZero();
      dll.setZero();
      dlu.setZero();
      for (int j = 0; j < kRows; ++j) {
        const bool fl = std::isfinite(lo[j]), fu = std::isfinite(hi[j]);
        sl[j] = fl ? std::max(r[j] - lo[j], Scalar(1)) : Scalar(1);
        su[j] = fu ? std::max(hi[j] - r[j], Scalar(1)) : Scalar(1);
        ll[j] = fl ? Scalar(1) : Scalar(0);
        lu[j] = fu ? Scalar(1) : Scalar(0);
      }
    }
    Vec y() const { return lu - ll; }
    // The primal residuals at r (0 on infinite sides); their largest.
    Scalar residual(const Vec& r) {
      for (int j = 0; j < kRows; ++j) {
        rpl[j] = std::isfinite(lo[j]) ? r[j] - lo[j] - sl[j] : Scalar(0);
        rpu[j] = std::isfinite(hi[j]) ? hi[j] - r[j] - su[j] : Scalar(0);
      }
      if constexpr (kRows > 0) return std::max(rpl.cwiseAbs().maxCoeff(), rpu.cwiseAbs().maxCoeff());
      return 0;
    }
    Vec sigma() const { return ll.cwiseQuotient(sl) + lu.cwiseQuotient(su); }
    // rc = target - s l - (ds dl of the predictor when corrected).
    void targets(Scalar mu, bool corrector) {
      for (int j = 0; j < kRows; ++j) {
        rcl[j] = ll[j] > 0 ? mu - sl[j] * ll[j] - (corrector ? dsl[j] * dll[j] : Scalar(0)) : Scalar(0);
        rcu[j] = lu[j] > 0 ? mu - su[j] * lu[j] - (corrector ? dsu[j] * dlu[j] : Scalar(0)) : Scalar(0);
      }
    }
    // The eliminated part of dy = sigma dr + w.
    Vec w() const {
      return (rcu - lu.cwiseProduct(rpu)).cwiseQuotient(su) - (rcl - ll.cwiseProduct(rpl)).cwiseQuotient(sl);
    }
    void directions(const Vec& dr) {
      for (int j = 0; j < kRows; ++j) {
        dsl[j] = ll[j] > 0 ? dr[j] + rpl[j] : Scalar(0);
        dsu[j] = lu[j] > 0 ? -dr[j] + rpu[j] : Scalar(0);
        dll[j] = ll[j] > 0 ? (rcl[j] - ll[j] * dsl[j]) / sl[j] : Scalar(0);
        dlu[j] = lu[j] > 0 ? (rcu[j] - lu[j] * dsu[j]) / su[j] : Scalar(0);
      }
    }
    // The largest steps in (0, 1] keeping s, l >= (1 - tau) of themselves.
    void max_steps(Scalar tau, Scalar& ap, Scalar& ad) const {
      const auto cap = [tau](Scalar x, Scalar dx, Scalar& a) {
        if (dx < 0) a = std::min(a, -tau * x / dx);
      };
      for (int j = 0; j < kRows; ++j) {
        if (ll[j] > 0) cap(sl[j], dsl[j], ap), cap(ll[j], dll[j], ad);
        if (lu[j] > 0) cap(su[j], dsu[j], ap), cap(lu[j], dlu[j], ad);
      }
    }
    // Sum of s l over the finite sides after steps ap, ad; their count.
    Scalar gap(Scalar ap, Scalar ad, int& count) const {
      Scalar g = 0;
      for (int j = 0; j < kRows; ++j) {
        if (ll[j] > 0) g += (sl[j] + ap * dsl[j]) * (ll[j] + ad * dll[j]), ++count;
        if (lu[j] > 0) g += (su[j] + ap * dsu[j]) * (lu[j] + ad * dlu[j]), ++count;
      }
      return g;
    }
    void step(Scalar ap, Scalar ad) {
      for (int j = 0; j < kRows; ++j) {
        if (ll[j] > 0) sl[j] += ap * dsl[j], ll[j] += ad * dll[j];
        if (lu[j] > 0) su[j] += ap * dsu[j], lu[j] += ad * dlu[j];
      }
    }
    // |y| times the distance to the side of y, and the bound violation, at r.
    void check(const Vec& r, Scalar& feasibility, Scalar& complementarity) const {
      const Vec yv = y();
      for (int j = 0; j < kRows; ++j) {
        feasibility = std::max({feasibility, lo[j] - r[j], r[j] - hi[j]});
        const Scalar slack = yv[j] < 0 ? r[j] - lo[j] : hi[j] - r[j];
        if (yv[j] != 0) complementarity = std::max(complementarity, std::abs(yv[j]) * std::abs(slack));
      }
    }
    // -1 / +1 where the lower / upper side's multiplier exceeds its slack.
    signed char side(int j) const {
      if (ll[j] > sl[j]) return -1;
      return lu[j] > su[j] ? 1 : 0;
    }
  };

  // A trajectory of the equality-constrained LQ problem, and the gradient
  // of its value in dx_0 (P_0 dx_0 + p_0).
  struct Trajectory {
    std::array<StageVec, kN> v;
    StateVec xN;
    std::array<StateVec, kN> lambda;
    StateVec x0_grad;
  };

  // Row values of stage i, of the terminal rows and of xi.
  RowVec stage_rows(int i, const StageVec& v, Scalar xi) const {
    RowVec r;
    r.template head<kNu>() = v.template tail<kNu>();
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (P::kBoundedStates[k]) r[kNu + m++] = v[k];
    }
    if constexpr (kNg > 0) r.template tail<kNg>() = qp_->D(i) * v + qp_->d_xi[i] * xi;
    return r;
  }
  TerminalRowVec terminal_rows(const StateVec& x) const {
    TerminalRowVec r;
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (P::kBoundedStates[k]) r[m++] = x[k];
    }
    return r;
  }
  static StartVec start_rows(const StageVec& v0) { return v0.template head<kZ0>(); }
  // M_i' y (stage rows' transpose times y) and M_i' diag(s) M_i added to h.
  StageVec stage_rows_transpose(int i, const RowVec& y) const {
    StageVec g = StageVec::Zero();
    g.template tail<kNu>() = y.template head<kNu>();
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (P::kBoundedStates[k]) g[k] += y[kNu + m++];
    }
    if constexpr (kNg > 0) g.noalias() += qp_->D(i).transpose() * y.template tail<kNg>();
    return g;
  }
  StateVec terminal_rows_transpose(const TerminalRowVec& y) const {
    StateVec g = StateVec::Zero();
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (P::kBoundedStates[k]) g[k] += y[m++];
    }
    return g;
  }
  void add_stage_barrier(int i, const RowVec& s, typename Data::StageMat& h) const {
    for (int k = 0; k < kNu; ++k) h(kNx + k, kNx + k) += s[k];
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (P::kBoundedStates[k]) h(k, k) += s[kNu + m++];
    }
    if constexpr (kNg > 0) {
      h.noalias() += qp_->D(i).transpose() * s.template tail<kNg>().asDiagonal() * qp_->D(i);
    }
    if constexpr (kFreeStart) {
      if (i == 0) h.diagonal().template head<kZ0>() += start_.sigma();
    }
  }
  // The xi column of stage i's rows.
  RowVec stage_xi_column(int i) const {
    RowVec m = RowVec::Zero();
    if constexpr (kNg > 0) m.template tail<kNg>() = qp_->d_xi[i];
    return m;
  }

  // Cholesky L L' of the leading n x n block in place (lower), every pivot
  // above pivot_tol times its diagonal entry (qp.hpp's convexity test).
  template <int kSize>
  static bool cholesky(Eigen::Matrix<Scalar, kSize, kSize>& a, Scalar pivot_tol, int n = kSize) {
    for (int j = 0; j < n; ++j) {
      const Scalar d = a(j, j) - a.row(j).head(j).squaredNorm();
      if (!(a(j, j) > 0.0) || !(d > pivot_tol * a(j, j)) || !std::isfinite(d)) return false;
      a(j, j) = std::sqrt(d);
      for (int i = j + 1; i < n; ++i) a(i, j) = (a(i, j) - a.row(i).head(j).dot(a.row(j).head(j))) / a(j, j);
    }
    return true;
  }

  // rhs = (L L')^-1 rhs, by substitution (Eigen's triangular solver is a
  // blocked one for large matrices: most of the recursion's time at kNu = 1).
  template <int kCols>
  static void cholesky_solve(const Eigen::Matrix<Scalar, kNu, kNu>& l, Eigen::Matrix<Scalar, kNu, kCols>& rhs) {
    for (int c = 0; c < kCols; ++c) {
      for (int i = 0; i < kNu; ++i) {
        Scalar s = rhs(i, c);
        for (int k = 0; k < i; ++k) s -= l(i, k) * rhs(k, c);
        rhs(i, c) = s / l(i, i);
      }
      for (int i = kNu - 1; i >= 0; --i) {
        Scalar s = rhs(i, c);
        for (int k = i + 1; k < kNu; ++k) s -= l(k, i) * rhs(k, c);
        rhs(i, c) = s / l(i, i);
      }
    }
  }

  // The Riccati factorisation of the LQ problem with Hessians Q_i + M_i'
  // sigma_i M_i and Q_N + M_N' sigma_N M_N (sigma = 0: the QP's own). False
  // at a pivot below the tolerance.
  bool factor(bool barrier, Scalar pivot_tol) {
    P_[kN] = qp_->QN;
    if (barrier) {
      const TerminalRowVec s = terminal_.sigma();
      int m = 0;
      for (int k = 0; k < kNx; ++k) {
        if (P::kBoundedStates[k]) P_[kN](k, k) += s[m++];
      }
    }
    for (int i = kN - 1; i >= 0; --i) {
      typename Data::StageMat g = qp_->Q(i);
      if (barrier) add_stage_barrier(i, stage_[i].sigma(), g);
      const auto& a = qp_->A(i);
      g.noalias() += a.transpose() * (P_[i + 1] * a);
      L_[i] = g.template bottomRightCorner<kNu, kNu>();
      if (!cholesky(L_[i], pivot_tol)) return false;
      Eigen::Matrix<Scalar, kNu, kNx> k = g.template bottomLeftCorner<kNu, kNx>();
      cholesky_solve(L_[i], k);
      K_[i] = -k;
      P_[i] = g.template topLeftCorner<kNx, kNx>();
      P_[i].noalias() += g.template topRightCorner<kNx, kNu>() * K_[i];
      P_[i] = (Scalar(0.5) * (P_[i] + P_[i].transpose())).eval();
    }
    return true;
  }

  // The LQ problem's solution for gradients (grad(i), grad_N) and dynamics
  // offsets e(i) from dx_0 = x0, with the last factorisation; grad and e are
  // formed per stage where they are read (e twice: backward and forward).
  template <class Grad, class Offset>
  void solve_lq(const Grad& grad, const StateVec& grad_n, const Offset& e, const StateVec& x0, Trajectory& t) {
    p_[kN] = grad_n;
    for (int i = kN - 1; i >= 0; --i) {
      const auto& a = qp_->A(i);
      const StageVec g = grad(i) + a.transpose() * (P_[i + 1] * e(i) + p_[i + 1]);
      ControlVec k = g.template tail<kNu>();
      cholesky_solve(L_[i], k);
      k_[i] = -k;
      p_[i] = g.template head<kNx>() + K_[i].transpose() * g.template tail<kNu>();
    }
    StateVec x = x0;
    for (int i = 0; i < kN; ++i) {
      t.v[i].template head<kNx>() = x;
      t.v[i].template tail<kNu>() = K_[i] * x + k_[i];
      x = qp_->A(i) * t.v[i] + e(i);
      t.lambda[i] = P_[i + 1] * x + p_[i + 1];
    }
    t.xN = x;
    t.x0_grad = P_[0] * x0 + p_[0];
  }
  // The border's LQ solution T_j for a unit t_j (header comment): xi's
  // cross vectors and offsets f; a unit dx_0, seen at x_N through the cross
  // term QN_x0; a unit nu_r's gradients C0'e_r at dx_0 (its value gradient)
  // and CN'e_r at x_N.
  void border_column(int j, Trajectory& out) {
    const auto zero_state = [](int) { return StateVec::Zero(); };
    if (j == kBorderXi) return solve_lq([&](int i) { return cross(i); }, cross_n_, [&](int i) { return qp_->f(i); },
                                        StateVec::Zero(), out);
    StateVec x0 = StateVec::Zero(), g0 = StateVec::Zero(), gn = StateVec::Zero();
    if constexpr (kFreeStart) {
      if (j < kZ0) {
        x0[j] = 1;
        gn = qp_->QN_x0.col(j);
      }
    }
    if constexpr (kNc > 0) {
      if (j >= kBorderNu) {
        gn = qp_->CN.row(j - kBorderNu).transpose();
        if constexpr (kFreeStart) g0 = qp_->C0.row(j - kBorderNu).transpose();
      }
    }
    const auto grad = [&](int i) {
      StageVec v = StageVec::Zero();
      if (i == 0) v.template head<kNx>() = g0;
      return v;
    };
    solve_lq(grad, gn, zero_state, x0, out);
  }
  // d/dxi of the LQ value along a trajectory: sum k_i'v_i + k_N'x_N + f_i'lambda_i.
  Scalar xi_slope(const Trajectory& t) const {
    Scalar s = cross_n_.dot(t.xN);
    for (int i = 0; i < kN; ++i) s += cross(i).dot(t.v[i]) + qp_->f(i).dot(t.lambda[i]);
    return s;
  }
  // The cross vector of xi and v_i (Hessian, and barrier after a
  // factorisation with it).
  StageVec cross(int i) const {
    StageVec c = qp_->q_xi(i);
    if constexpr (kNg > 0) {  // xi's column of the rows is the path rows'
      if (cross_barrier_) c += stage_rows_transpose(i, stage_[i].sigma().cwiseProduct(stage_xi_column(i)));
    }
    return c;
  }
  // xi's cross vector at x_N and curvature (Hessian and barrier).
  void xi_terms(bool barrier) {
    cross_barrier_ = barrier;
    xi_curvature_ = qp_->h_xi;
    cross_n_ = qp_->qN_xi;
    if (!barrier) return;
    for (int i = 0; i < kN && kNg > 0; ++i) {
      const RowVec m = stage_xi_column(i);
      xi_curvature_ += m.dot(stage_[i].sigma().cwiseProduct(m));
    }
    if (xi_free_) xi_curvature_ += xi_side_.sigma()[0];
  }
  // The border's equations along an LQ solution (header comment): dx_0's
  // stationarity, xi's (its LQ part) and the coupling rows (their dx part).
  BorderVec border_rows(const Trajectory& t) const {
    BorderVec r;
    if constexpr (kFreeStart) r.template head<kZ0>() = t.x0_grad + qp_->QN_x0.transpose() * t.xN;
    r[kBorderXi] = xi_free_ ? xi_slope(t) : Scalar(0);
    if constexpr (kNc > 0) {
      r.template tail<kNc>() = qp_->CN * t.xN;
      if constexpr (kFreeStart) r.template tail<kNc>() += qp_->C0 * t.v[0].template head<kNx>();
    }
    return r;
  }
  bool border_active(int j) const { return j != kBorderXi || xi_free_; }
  // The border's LQ solutions T_j and its matrix after a factorisation;
  // with barrier false, the convexity test of its (dx_0, xi) block. False
  // where that test fails or the matrix is singular.
  bool factor_border(bool barrier, Scalar pivot_tol);

  // The KKT residuals at the current point (stationarity of every block,
  // dynamics and coupling rows, the rows); the largest of each and the terms' magnitude.
  struct Residuals {
    Scalar dual = 0, dynamics = 0, primal = 0, scale = 1;
  };
  Residuals residuals();
  // One Newton direction (predictor or corrector) into dir_.
  void newton_direction();
  Scalar complementarity_mean(Scalar ap, Scalar ad, int& count) const;
  void take_step(Scalar ap, Scalar ad);
  QpStatus certify(const Settings& settings);

  const Data* qp_ = nullptr;
  bool xi_free_ = false;
  std::array<StateMat, kN + 1> P_;
  std::array<StateVec, kN + 1> p_;
  std::array<Eigen::Matrix<Scalar, kNu, kNx>, kN> K_;
  std::array<Eigen::Matrix<Scalar, kNu, kNu>, kN> L_;
  std::array<ControlVec, kN> k_;
  std::array<StageVec, kN> rd_;
  std::array<StateVec, kN> re_;
  StateVec cross_n_, rd_n_;
  CouplingVec rc_;  // the coupling rows' residual
  Scalar xi_curvature_ = 0, rd_xi_ = 0;
  bool cross_barrier_ = false;  // cross() with the barrier terms
  std::array<Trajectory, kBorder> border_;  // d(solution)/dt_j of the Newton system
  Eigen::PartialPivLU<BorderMat> border_lu_;
  Trajectory dir_;  // the Newton direction
  Scalar dxi_ = 0;
  CouplingVec dnu_;
  std::array<Sides<kR>, kN> stage_;
  Sides<kB> terminal_;
  Sides<kZ0> start_;
  Sides<1> xi_side_;
  Result result_;
};

template <class P, class S>
bool RiccatiQp<P, S>::factor_border(bool barrier, Scalar pivot_tol) {
  xi_terms(barrier);
  BorderMat m = BorderMat::Identity();
  for (int j = 0; j < kBorder; ++j) {
    if (!border_active(j)) continue;
    border_column(j, border_[j]);
    m.col(j) = border_rows(border_[j]);
  }
  if (xi_free_) m(kBorderXi, kBorderXi) += xi_curvature_;
  if constexpr (kNc > 0) {
    if (xi_free_) {
      m.row(kBorderXi).template tail<kNc>() -= qp_->cr.transpose();
      m.col(kBorderXi).template tail<kNc>() -= qp_->cr;
    }
  }
  if (!barrier) {  // the condensed Hessian's Schur complement in (dx_0, xi)
    Eigen::Matrix<Scalar, kZ0 + 1, kZ0 + 1> h = m.template topLeftCorner<kZ0 + 1, kZ0 + 1>();
    const int n = kZ0 + (xi_free_ ? 1 : 0);
    if (n > 0 && !cholesky(h, pivot_tol, n)) return false;
  }
  if (!m.allFinite()) return false;
  border_lu_.compute(m);
  return true;
}

template <class P, class S>
auto RiccatiQp<P, S>::residuals() -> Residuals {
  Residuals res;
  Result& z = result_;
  Scalar xi_grad = qp_->h_xi * z.xi + qp_->g_xi + qp_->qN_xi.dot(z.xN);
  if constexpr (kNc > 0) xi_grad -= qp_->cr.dot(z.nu);
  for (int i = 0; i < kN; ++i) {
    const RowVec y = stage_[i].y();
    const StageVec hv = qp_->Q_times(i, z.v[i]), at = qp_->A(i).transpose() * z.lambda[i];
    const StageVec my = stage_rows_transpose(i, y), q_xi = qp_->q_xi(i);
    rd_[i] = hv + qp_->q[i] + z.xi * q_xi + at + my;
    if (i > 0) rd_[i].template head<kNx>() -= z.lambda[i - 1];
    if (i == 0) {
      if constexpr (kFreeStart) {
        const StateVec start = start_.y() + qp_->C0.transpose() * z.nu + qp_->QN_x0.transpose() * z.xN;
        rd_[0].template head<kNx>() += start;
        res.scale = std::max(res.scale, start.cwiseAbs().maxCoeff());
      } else {
        rd_[0].template head<kNx>().setZero();  // dx_0 is fixed
      }
    }
    res.scale = std::max({res.scale, hv.cwiseAbs().maxCoeff(), qp_->q[i].cwiseAbs().maxCoeff(),
                          at.cwiseAbs().maxCoeff(), my.cwiseAbs().maxCoeff()});
    res.dual = std::max(res.dual, rd_[i].cwiseAbs().maxCoeff());
    const StateVec next = i + 1 < kN ? StateVec(z.v[i + 1].template head<kNx>()) : z.xN;
    re_[i] = qp_->A(i) * z.v[i] + qp_->b[i] + qp_->f(i) * z.xi - next;
    res.dynamics = std::max(res.dynamics, re_[i].cwiseAbs().maxCoeff());
    res.primal = std::max(res.primal, stage_[i].residual(stage_rows(i, z.v[i], z.xi)));
    xi_grad += q_xi.dot(z.v[i]) + qp_->f(i).dot(z.lambda[i]) + stage_xi_column(i).dot(y);
  }
  const StateVec hx = qp_->QN * z.xN;
  rd_n_ = hx + qp_->qN + z.xi * qp_->qN_xi - z.lambda[kN - 1] + terminal_rows_transpose(terminal_.y());
  if constexpr (kFreeStart) rd_n_ += qp_->QN_x0 * z.v[0].template head<kNx>();
  if constexpr (kNc > 0) {
    const StateVec cn = qp_->CN.transpose() * z.nu;
    rd_n_ += cn;
    const CouplingVec at_end = qp_->CN * z.xN;
    rc_ = at_end - qp_->cr * z.xi + qp_->cr;
    if constexpr (kFreeStart) rc_ += qp_->C0 * z.v[0].template head<kNx>();
    res.dynamics = std::max(res.dynamics, rc_.cwiseAbs().maxCoeff());
    res.scale = std::max({res.scale, cn.cwiseAbs().maxCoeff(), at_end.cwiseAbs().maxCoeff(),
                          qp_->cr.cwiseAbs().maxCoeff()});
  }
  res.dual = std::max(res.dual, rd_n_.cwiseAbs().maxCoeff());
  res.scale = std::max({res.scale, hx.cwiseAbs().maxCoeff(), qp_->qN.cwiseAbs().maxCoeff(),
                        z.lambda[kN - 1].cwiseAbs().maxCoeff()});
  res.primal = std::max(res.primal, terminal_.residual(terminal_rows(z.xN)));
  res.primal = std::max(res.primal, start_.residual(start_rows(z.v[0])));
  if (xi_free_) {
    const Eigen::Matrix<Scalar, 1, 1> r{z.xi};
    res.primal = std::max(res.primal, xi_side_.residual(r));
    rd_xi_ = xi_grad + xi_side_.y()[0];
    res.dual = std::max(res.dual, std::abs(rd_xi_));
  }
  return res;
}

// The Newton system of the barrier KKT conditions reduces, with
// dy = sigma dr + w per row, to the LQ problem in (dv, dx_N) with
// Hessians Q + M' sigma M, gradients rd + M' w and offsets re, bordered by
// (dx_0, dxi, dnu) (header comment): T_0 from dx_0 = 0, then the border's
// system, then the sum.
template <class P, class S>
void RiccatiQp<P, S>::newton_direction() {
  Scalar xi_grad = rd_xi_;
  for (int i = 0; i < kN; ++i) xi_grad += stage_xi_column(i).dot(stage_[i].w());
  const auto grad = [&](int i) {
    StageVec g = rd_[i] + stage_rows_transpose(i, stage_[i].w());
    if constexpr (kFreeStart) {
      if (i == 0) g.template head<kNx>() += start_.w();
    }
    return g;
  };
  const auto offset = [&](int i) { return re_[i]; };
  const StateVec grad_n = rd_n_ + terminal_rows_transpose(terminal_.w());
  solve_lq(grad, grad_n, offset, StateVec::Zero(), dir_);  // T_0
  BorderVec rhs = border_rows(dir_);
  if (xi_free_) rhs[kBorderXi] += xi_grad + xi_side_.w()[0];
  if constexpr (kNc > 0) rhs.template tail<kNc>() += rc_;
  const BorderVec t = -border_lu_.solve(rhs);
  for (int j = 0; j < kBorder; ++j) {  // T_0 + sum t_j T_j
    if (!border_active(j)) continue;
    for (int i = 0; i < kN; ++i) {
      dir_.v[i] += t[j] * border_[j].v[i];
      dir_.lambda[i] += t[j] * border_[j].lambda[i];
    }
    dir_.xN += t[j] * border_[j].xN;
  }
  dxi_ = xi_free_ ? t[kBorderXi] : Scalar(0);
  dnu_ = t.template tail<kNc>();
  if (xi_free_) xi_side_.directions(Eigen::Matrix<Scalar, 1, 1>{dxi_});
  for (int i = 0; i < kN; ++i) stage_[i].directions(stage_rows(i, dir_.v[i], dxi_));
  terminal_.directions(terminal_rows(dir_.xN));
  start_.directions(start_rows(dir_.v[0]));
}

template <class P, class S>
auto RiccatiQp<P, S>::complementarity_mean(Scalar ap, Scalar ad, int& count) const -> Scalar {
  count = 0;
  Scalar g = terminal_.gap(ap, ad, count) + start_.gap(ap, ad, count) + (xi_free_ ? xi_side_.gap(ap, ad, count) : 0);
  for (const Sides<kR>& s : stage_) g += s.gap(ap, ad, count);
  return count > 0 ? g / count : Scalar(0);
}

template <class P, class S>
void RiccatiQp<P, S>::take_step(Scalar ap, Scalar ad) {
  Result& z = result_;
  for (int i = 0; i < kN; ++i) {
    z.v[i].template tail<kNu>() += ap * dir_.v[i].template tail<kNu>();
    if (i > 0 || kFreeStart) z.v[i].template head<kNx>() += ap * dir_.v[i].template head<kNx>();
    z.lambda[i] += ad * dir_.lambda[i];
    stage_[i].step(ap, ad);
  }
  z.xN += ap * dir_.xN;
  z.xi += ap * dxi_;
  z.nu += ad * dnu_;
  terminal_.step(ap, ad);
  start_.step(ap, ad);
  if (xi_free_) xi_side_.step(ap, ad);
}

template <class P, class S>
auto RiccatiQp<P, S>::solve(const Data& qp, const Settings& settings, const WorkingSet*) -> const Result& {
  qp_ = &qp;
  Result& z = result_;
  z.iterations = 0;
  z.working_set.clear();
  xi_free_ = qp.xi_upper > 0;
  // The start: dx_0 = x0 (fixed) or 0, every other variable 0, the costates 0.
  for (int i = 0; i < kN; ++i) {
    z.v[i].setZero();
    z.lambda[i].setZero();
  }
  if constexpr (!kFreeStart) z.v[0].template head<kNx>() = qp.x0;
  z.xN.setZero();
  z.xi = 0;
  z.nu.setZero();
  constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  for (int i = 0; i < kN; ++i) {
    Sides<kR>& s = stage_[i];
    s.lo.template head<kNu>() = qp.ul[i];
    s.hi.template head<kNu>() = qp.uu[i];
    int m = 0;
    for (int k = 0; k < kNx; ++k) {
      if (!P::kBoundedStates[k]) continue;
      s.lo[kNu + m] = i > 0 ? qp.xl[i][m] : -kInf;
      s.hi[kNu + m] = i > 0 ? qp.xu[i][m] : kInf;
      ++m;
    }
    if constexpr (kNg > 0) {
      s.lo.template tail<kNg>() = qp.gl[i];
      s.hi.template tail<kNg>() = qp.gu[i];
    }
    s.init(stage_rows(i, z.v[i], 0));
  }
  terminal_.lo = qp.xl[kN];
  terminal_.hi = qp.xu[kN];
  terminal_.init(TerminalRowVec::Zero());
  start_.lo = qp.x0l.template head<kZ0>();
  start_.hi = qp.x0u.template head<kZ0>();
  start_.init(StartVec::Zero());
  xi_side_.lo[0] = 0;
  xi_side_.hi[0] = qp.xi_upper;
  xi_side_.init(Eigen::Matrix<Scalar, 1, 1>::Zero());

  // The convexity test on the QP's own Hessian (no barrier terms).
  const Scalar pivot_tol = settings.hessian_pivot_tol;
  if (!factor(false, pivot_tol) || !factor_border(false, pivot_tol)) return z.status = QpStatus::kNonConvex, z;

  const int max_iterations = settings.max_iterations > 0 ? settings.max_iterations : 100;
  // The stop: each residual a hundredth of the certificate's, and the mean
  // complementarity that absolutely (the SQP's own complementarity test
  // sees it as |y| slack on the rows that end inactive).
  const Scalar stop = Scalar(1e-2) * settings.certify_tol;
  Scalar best_primal = kInf, last_dual = kInf, ap = 0, ad = 0;
  int stalled = 0, short_steps = 0;
  for (;; ++z.iterations) {
    Residuals res = residuals();
    // A step that lost the stationarity reached (a degenerate active set,
    // dependent rows or bounds, makes the Newton systems singular as the
    // barrier's weights grow): the point before it, if the check passes it.
    if (res.dual > 10 * last_dual && last_dual <= settings.certify_tol * res.scale) {
      take_step(-ap, -ad);
      if (certify(settings) == QpStatus::kOptimal) return z.status = QpStatus::kOptimal, z;
      take_step(ap, ad);
      res = residuals();
    }
    last_dual = res.dual;
    int count = 0;
    const Scalar mu = complementarity_mean(0, 0, count);
    if (!std::isfinite(res.dual + res.dynamics + res.primal + mu)) return z.status = QpStatus::kNumericalFailure, z;
    const Scalar primal = std::max(res.dynamics, res.primal);
    if (res.dual <= stop * res.scale && primal <= stop * res.scale && mu <= stop) {
      z.status = certify(settings);
      return z;
    }
    // No progress on a primal residual above the stop over many
    // iterations: infeasible (header comment); an elastic QP is feasible.
    stalled = primal < Scalar(0.5) * best_primal || primal <= stop * res.scale ? 0 : stalled + 1;
    best_primal = std::min(best_primal, primal);
    if (stalled >= 10 && !xi_free_) return z.status = QpStatus::kInfeasible, z;
    // Out of iterations, or the steps too short to change the point: what
    // is reached is judged by the check (kIterationLimit if it fails).
    if (z.iterations >= max_iterations || short_steps >= 3) {
      z.status = certify(settings);
      if (z.status != QpStatus::kOptimal) z.status = QpStatus::kIterationLimit;
      return z;
    }

    // The barrier terms' spread (up to 1 / mu) can cost the factorisation
    // its last pivots: the point reached is then what the check judges.
    if (!factor(true, 0) || !factor_border(true, 0)) return z.status = certify(settings), z;
    // Mehrotra's predictor-corrector.
    const auto all_targets = [&](Scalar target, bool corrector) {
      for (Sides<kR>& s : stage_) s.targets(target, corrector);
      terminal_.targets(target, corrector);
      start_.targets(target, corrector);
      xi_side_.targets(target, corrector);
    };
    const auto steps = [&](Scalar tau, Scalar& ap, Scalar& ad) {
      ap = ad = 1;
      for (const Sides<kR>& s : stage_) s.max_steps(tau, ap, ad);
      terminal_.max_steps(tau, ap, ad);
      start_.max_steps(tau, ap, ad);
      if (xi_free_) xi_side_.max_steps(tau, ap, ad);
    };
    all_targets(0, false);
    newton_direction();
    steps(1, ap, ad);
    const Scalar mu_affine = complementarity_mean(ap, ad, count);
    const Scalar sigma = mu > 0 ? std::pow(mu_affine / mu, 3) : Scalar(0);
    all_targets(sigma * mu, true);
    newton_direction();
    steps(std::max(Scalar(0.99), 1 - mu), ap, ad);
    short_steps = std::max(ap, ad) < Scalar(1e-8) ? short_steps + 1 : 0;
    take_step(ap, ad);
  }
}

// The independent check (header comment): the KKT residuals at the
// returned point, from the data, each relative to its terms' magnitude.
template <class P, class S>
QpStatus RiccatiQp<P, S>::certify(const Settings& settings) {
  Result& z = result_;
  const Residuals res = residuals();
  Scalar feasibility = res.dynamics, complementarity = 0;
  Scalar objective = Scalar(0.5) * qp_->h_xi * z.xi * z.xi + qp_->g_xi * z.xi +
                     z.xN.dot(Scalar(0.5) * (qp_->QN * z.xN) + qp_->qN + z.xi * qp_->qN_xi);
  if constexpr (kFreeStart) objective += z.xN.dot(qp_->QN_x0 * z.v[0].template head<kNx>());
  for (int i = 0; i < kN; ++i) {
    stage_[i].check(stage_rows(i, z.v[i], z.xi), feasibility, complementarity);
    z.y[i] = stage_[i].y();
    objective += z.v[i].dot(Scalar(0.5) * qp_->Q_times(i, z.v[i]) + qp_->q[i] + z.xi * qp_->q_xi(i));
    for (int k = 0; k < kNu; ++k) z.working_set.bounds[kZ0 + kNu * i + k] = stage_[i].side(k);
    for (int m = 0; m < kB && i > 0; ++m) z.working_set.rows[kB * (i - 1) + m] = stage_[i].side(kNu + m);
    for (int j = 0; j < kNg; ++j) z.working_set.rows[Data::kStateRows + kNg * i + j] = stage_[i].side(kNu + kB + j);
  }
  terminal_.check(terminal_rows(z.xN), feasibility, complementarity);
  z.yN = terminal_.y();
  for (int m = 0; m < kB; ++m) z.working_set.rows[kB * (kN - 1) + m] = terminal_.side(m);
  start_.check(start_rows(z.v[0]), feasibility, complementarity);
  z.y_start = start_.y();
  for (int k = 0; k < kZ0; ++k) z.working_set.bounds[k] = start_.side(k);
  z.y_xi = 0;
  if (xi_free_) {
    xi_side_.check(Eigen::Matrix<Scalar, 1, 1>{z.xi}, feasibility, complementarity);
    z.y_xi = xi_side_.y()[0];
    z.working_set.bounds[Data::kXi] = xi_side_.side(0);
  } else {
    feasibility = std::max(feasibility, std::abs(z.xi));
  }
  z.kkt = {res.dual, feasibility, complementarity};
  z.objective = objective;
  const Scalar tol = settings.certify_tol * res.scale;
  return res.dual <= tol && feasibility <= tol && complementarity <= tol ? QpStatus::kOptimal
                                                                         : QpStatus::kNumericalFailure;
}

// The subproblem: CondensedSubproblem's linearisation, quasi-Newton and
// multiplier recovery, with the structured QP in place of the condensed one.
template <class Nlp, class Probe = NoProbe>
class StructuredSubproblem : public CondensedSubproblem<Nlp, Probe> {
  using Base = CondensedSubproblem<Nlp, Probe>;
  using P = typename Nlp::Problem;

 public:
  using Scalar = NlpScalar<Nlp>;
  using Qp = RiccatiQp<P, Scalar>;
  using QpData = typename Qp::Data;
  using QpOut = typename Qp::Result;
  using Vector = typename Base::Vector;
  using ConVector = typename Base::ConVector;
  using StateVec = typename Base::StateVec;
  static constexpr int kN = Base::kN, kNx = Base::kNx, kNu = Base::kNu, kNg = Base::kNg, kNc = Base::kNc;
  static constexpr int kEq = Base::kEq;
  static constexpr bool kFreeStart = Base::kFreeStart;

  // The structured QP at x with constraint values c (header comment).
  void assemble(const Nlp& nlp, const Vector& x, const ConVector& c, const Vector& xl, const Vector& xu,
                Scalar elastic_weight, QpData& qp) const {
    qp.stages = &this->stage_;
    qp.Q0_coupling.setZero();
    qp.q_xi0.setZero();
    for (int i = 0; i < kN; ++i) {
      qp.Q_diagonal[i].setZero();
      qp.path_weight[i].setZero();
      qp.q[i] = this->stage_[i].cost_gradient;
      qp.b[i] = c.template segment<kNx>(kNx * i);
      qp.ul[i] = Nlp::control(xl, i) - Nlp::control(x, i);
      qp.uu[i] = Nlp::control(xu, i) - Nlp::control(x, i);
      int m = 0;
      for (int k = 0; k < kNx; ++k) {
        if (!P::kBoundedStates[k]) continue;
        qp.xl[i + 1][m] = xl[Nlp::state_index(i + 1, k)] - x[Nlp::state_index(i + 1, k)];
        qp.xu[i + 1][m++] = xu[Nlp::state_index(i + 1, k)] - x[Nlp::state_index(i + 1, k)];
      }
      if constexpr (kNg > 0) {
        for (int j = 0; j < kNg; ++j) {
          const Scalar gj = c[kEq + kNg * i + j], lo = nlp.data().g_lower[i][j], up = nlp.data().g_upper[i][j];
          qp.d_xi[i][j] = violation_shift(gj, lo, up);
          qp.gl[i][j] = lo - gj;
          qp.gu[i][j] = up - gj;
        }
      }
    }
    qp.QN = this->terminal_.hessian;
    qp.qN = this->terminal_.gradient;
    qp.qN_xi.setZero();
    qp.QN_x0.setZero();
    qp.h_xi = elastic_weight > 0 ? elastic_weight : Scalar(1);
    qp.g_xi = elastic_weight;
    qp.xi_upper = elastic_weight > 0 ? Scalar(1) : Scalar(0);
    qp.x0.setZero();
    qp.x0l = Nlp::state(xl, 0) - Nlp::state(x, 0);
    qp.x0u = Nlp::state(xu, 0) - Nlp::state(x, 0);
    if constexpr (kNc > 0) assemble_coupling_rows(c, qp);
    if constexpr (!kFreeStart && kNg > 0) leave_out_constant_rows(qp);
  }

  // A fixed x_0 moved by dx_0 after assemble (the real-time iteration's
  // feedback): the QP's fixed dx_0.
  void move_initial_state(const StateVec& dx0, QpData& qp) const
    requires(!kFreeStart)
  {
    qp.x0 += dx0;
  }

  // The full-space step and multipliers from the QP's solution, as
  // CondensedSubproblem::recover (the state steps by the linearised
  // dynamics, the costates by the backward recursion).
  void recover(const ConVector& c, const QpOut& r, Vector& d, ConVector& y, Vector& y_bound, Scalar& xi) const {
    xi = r.xi;
    d.setZero();
    y.setZero();
    y_bound.setZero();
    if constexpr (kFreeStart) {
      Nlp::state(d, 0) = r.v[0].template head<kNx>();
      Nlp::state(y_bound, 0) = r.y_start;
    }
    for (int i = 0; i < kN; ++i) {
      Nlp::control(d, i) = r.v[i].template tail<kNu>();
      Nlp::control(y_bound, i) = r.y[i].template head<kNu>();
      Nlp::state(d, i + 1) =
          this->stage_[i].jacobian * Nlp::stage_input(d, i) + (1 - xi) * c.template segment<kNx>(kNx * i);
      if constexpr (kNg > 0) y.template segment<kNg>(kEq + kNg * i) = r.y[i].template tail<kNg>();
    }
    for (int node = 1; node <= kN; ++node) {
      int m = 0;
      for (int k = 0; k < kNx; ++k) {
        if (!P::kBoundedStates[k]) continue;
        y_bound[Nlp::state_index(node, k)] = node < kN ? r.y[node][kNu + m] : r.yN[m];
        ++m;
      }
    }
    y.template segment<kNc>(Nlp::kContinuity) = r.nu;
    this->recover_continuity_multipliers(d, y, y_bound);
  }

 private:
  // A stage-0 row on a fixed x_0 alone, left out as by CondensedSubproblem::
  // leave_out_constant_rows (no step changes it).
  void leave_out_constant_rows(QpData& qp) const {
    for (int j = 0; j < kNg; ++j) {
      if (!(qp.D(0).row(j).template tail<kNu>().array() == Scalar(0)).all()) continue;
      qp.d_xi[0][j] = Scalar(0);
      qp.gl[0][j] = -std::numeric_limits<Scalar>::infinity();
      qp.gu[0][j] = std::numeric_limits<Scalar>::infinity();
    }
  }
  // c_r + C0 dx_0 + CN dx_N = xi c_r, as CondensedSubproblem::set_coupling_rows
  // (a fixed dx_0 is no variable there: C0 stays zero), with its unit
  // curvature (start_components_fixed_alone).
  void assemble_coupling_rows(const ConVector& c, QpData& qp) const {
    qp.C0.setZero();
    qp.CN.setZero();
    qp.cr = c.template segment<kNc>(Nlp::kContinuity);
    for (const CouplingTerm& t : P::kCoupling) {
      if (t.at_end) {
        qp.CN(t.row, t.component) += t.coefficient;
      } else if constexpr (kFreeStart) {
        qp.C0(t.row, t.component) += t.coefficient;
      }
    }
    constexpr auto fixed = start_components_fixed_alone<P>();
    for (int k = 0; k < kNx; ++k) {
      if (fixed[k]) qp.Q_diagonal[0][k] += 1;
    }
  }
};

}  // namespace sailopt
