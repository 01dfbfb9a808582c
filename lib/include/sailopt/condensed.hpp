// The SQP's QP subproblem for the multiple-shooting NLPs, condensed.
//
// The linearised continuity constraints dz_{i+1} = A_i dz_i + B_i dq_i + c_i
// (A_i, B_i from the step Jacobian, c_i the defect) are used to eliminate the
// state steps dz_1..dz_N: the QP is posed in y = (dz_0, dq_0..dq_{N-1}, xi),
// 5 + 2N + 1 variables instead of 7N + 5, with the boundary rows (initial
// value, periodicity) as equalities and the bounds on gamma_1..gamma_N as
// general inequality rows. xi is the elastic relaxation: every linearised
// constraint is scaled by (1 - xi), so y = 0, xi = 1 is always feasible.
//
// The Lagrangian's Hessian is block-diagonal over the (z_i, q_i) blocks, so
// the condensed Hessian is sum_i W_i' H_i W_i with W_i = d(dz_i, dq_i)/dy.
// The continuity multipliers are recovered by the backward recursion of the
// full-space stationarity conditions in z_{i+1}.
#pragma once

#include <Eigen/Core>
#include <array>

#include "sailopt/bfgs.hpp"
#include "sailopt/ocp.hpp"
#include "sailopt/qp.hpp"
#include "sailopt/settings.hpp"

namespace sailopt {

template <class Ocp>
class CondensedSubproblem {
 public:
  static constexpr int kN = Ocp::kN, kStride = Ocp::kStride;
  static constexpr int kVars = Ocp::kVars, kCons = Ocp::kCons, kBoundary = Ocp::kBoundary;
  static constexpr int kXi = kStateDim + kControlDim * kN;  // index of xi in y
  static constexpr int kQpVars = kXi + 1, kQpIneq = kN;
  using Vector = Eigen::Matrix<double, kVars, 1>;
  using ConVector = Eigen::Matrix<double, kCons, 1>;
  using Qp = QpSolver<kQpVars, kBoundary, kN>;
  using QpData = QpProblem<kQpVars, kBoundary, kN>;
  using QpOut = QpResult<kQpVars, kBoundary, kN>;
  using Block = Eigen::Matrix<double, kStride, kStride>;
  using Sensitivity = Eigen::Matrix<double, kStateDim, kQpVars>;  // d dz_i / dy

  [[nodiscard]] bool linearise(Ocp& ocp, const Vector& x, const ConVector& y, HessianMode mode) {
    StepDerivatives d;
    for (int i = 0; i < kN; ++i) {
      const StateVector w = y.template segment<kStateDim>(kStateDim * i);
      const bool ok = mode == HessianMode::kExact ? ocp.template interval_derivatives<true>(i, x, w, d)
                                                  : ocp.template interval_derivatives<false>(i, x, w, d);
      if (!ok) return false;
      jac_[i] = d.jacobian;
      if (mode == HessianMode::kExact) hess_[i] = d.hessian;
    }
    return true;
  }
  void reset_quasi_newton() {
    for (Block& h : hess_) {
      h.setIdentity();
      h(kPx, kPx) = h(kPy, kPy) = 0.0;
    }
  }
  // The Lagrangian is separable over the blocks, so each block has its own
  // curvature pair (s_i, dy_i). It is linear in the positions (4), so only
  // the 5 x 5 part over the other inputs is approximated; the rest stays 0.
  void bfgs_update(const Vector& s, const Vector& dy) {
    for (int i = 0; i < kN; ++i) {
      Eigen::Matrix<double, 5, 5> b;
      Eigen::Matrix<double, 5, 1> si, yi;
      for (int r = 0; r < 5; ++r) {
        si[r] = s[kStride * i + detail::kSeeded[r]];
        yi[r] = dy[kStride * i + detail::kSeeded[r]];
        for (int c = 0; c < 5; ++c) b(r, c) = hess_[i](detail::kSeeded[r], detail::kSeeded[c]);
      }
      damped_bfgs_update<5>(b, si, yi);
      for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 5; ++c) hess_[i](detail::kSeeded[r], detail::kSeeded[c]) = b(r, c);
      }
    }
  }

  // grad f + J'y: continuity rows F(z_i, q_i) - z_{i+1}, then the boundary rows.
  void lagrangian_gradient(const ConVector& y, Vector& out) const {
    out.setZero();
    out[Ocp::objective_index()] = -1.0;
    for (int i = 0; i < kN; ++i) {
      const StateVector yi = y.template segment<kStateDim>(kStateDim * i);
      out.template segment<kStride>(kStride * i) += jac_[i].transpose() * yi;
      out.template segment<kStateDim>(kStride * (i + 1)) -= yi;
    }
    const auto rows = Ocp::boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      out[rows[r].a] += rows[r].sign_a * y[Ocp::kContinuity + r];
      if (rows[r].b >= 0) out[rows[r].b] += rows[r].sign_b * y[Ocp::kContinuity + r];
    }
  }
  double objective_slope(const Vector& d) const { return -d[Ocp::objective_index()]; }
  void jacobian_times(const Vector& d, ConVector& out) const {
    for (int i = 0; i < kN; ++i) {
      out.template segment<kStateDim>(kStateDim * i) =
          jac_[i] * d.template segment<kStride>(kStride * i) - d.template segment<kStateDim>(kStride * (i + 1));
    }
    const auto rows = Ocp::boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      out[Ocp::kContinuity + r] = rows[r].sign_a * d[rows[r].a] + (rows[r].b >= 0 ? rows[r].sign_b * d[rows[r].b] : 0.0);
    }
  }

  void assemble(const Ocp&, const Vector& x, const ConVector& c, const Vector& xl,
                const Vector& xu, double elastic_weight, QpData& qp) const {
    qp.H.setZero();
    qp.g.setZero();
    // dz_i = Z y + e (e: the step at y = 0), forward over the intervals.
    Sensitivity z = Sensitivity::Zero();
    z.template leftCols<kStateDim>().setIdentity();
    StateVector e = StateVector::Zero();
    Sensitivity z0 = z;
    StateVector e0 = e;
    Eigen::Matrix<double, kStride, kQpVars> w;  // d(dz_i, dq_i)/dy
    for (int i = 0; i < kN; ++i) {
      w.setZero();
      w.template topRows<kStateDim>() = z;
      w.template block<kControlDim, kControlDim>(kStateDim, kStateDim + kControlDim * i).setIdentity();
      const Eigen::Matrix<double, kStride, kQpVars> hw = hess_[i] * w;
      qp.H.noalias() += w.transpose() * hw;
      qp.g.noalias() += hw.transpose().template leftCols<kStateDim>() * e;
      // gamma_i bound as a row (the i = 0 bound is a bound on dz_0)
      if (i > 0) set_gamma_row(i - 1, z, e, x, xl, xu, qp);
      const StateVector ci = c.template segment<kStateDim>(kStateDim * i);
      const auto a = jac_[i].template leftCols<kStateDim>();
      const auto b = jac_[i].template rightCols<kControlDim>();
      Sensitivity next = a * z;
      next.template middleCols<kControlDim>(kStateDim + kControlDim * i) += b;
      next.col(kXi) -= ci;
      z = next;
      e = a * e + ci;
    }
    set_gamma_row(kN - 1, z, e, x, xl, xu, qp);
    // The objective -x[k] with k in z_N.
    constexpr int k = Ocp::objective_index() - kStride * kN;
    qp.g -= z.row(k).transpose();
    qp.g[kXi] += elastic_weight;
    // The initial-value rows fix dp_0 and nothing else is curved along it (p
    // enters the dynamics linearly, (4)); curvature there is arbitrary, so
    // make it 1 to keep H positive definite. Likewise for xi.
    qp.H(kPx, kPx) += 1.0;
    qp.H(kPy, kPy) += 1.0;
    qp.H(kXi, kXi) += elastic_weight > 0 ? elastic_weight : 1.0;
    // Boundary rows on z_0 (= y) and z_N (= z y + e), relaxed by xi.
    const auto rows = Ocp::boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      qp.A.row(r).setZero();
      double offset = 0.0;
      add_term(rows[r].a, rows[r].sign_a, z0, e0, z, e, qp.A, r, offset);
      if (rows[r].b >= 0) add_term(rows[r].b, rows[r].sign_b, z0, e0, z, e, qp.A, r, offset);
      const double cr = c[Ocp::kContinuity + r];
      qp.A(r, kXi) -= cr;
      qp.b[r] = -cr - offset;
    }
    // Bounds on dz_0, dq_i and xi.
    for (int j = 0; j < kStateDim; ++j) {
      qp.xl[j] = xl[j] - x[j];
      qp.xu[j] = xu[j] - x[j];
    }
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kControlDim; ++j) {
        const int full = Ocp::control_index(i, j), red = kStateDim + kControlDim * i + j;
        qp.xl[red] = xl[full] - x[full];
        qp.xu[red] = xu[full] - x[full];
      }
    }
    qp.xl[kXi] = 0.0;
    qp.xu[kXi] = elastic_weight > 0 ? 1.0 : 0.0;
  }

  // Expand the QP solution to the full-space step and multipliers.
  void recover(const Vector& x, const ConVector& c, const QpOut& r, Vector& d, ConVector& y,
               Vector& y_bound, double& xi) const {
    (void)x;
    xi = r.x[kXi];
    d.setZero();
    y_bound.setZero();
    d.template head<kStateDim>() = r.x.template head<kStateDim>();
    y_bound.template head<kStateDim>() = r.y_bound.template head<kStateDim>();
    for (int i = 0; i < kN; ++i) {
      const int q = kStateDim + kControlDim * i;
      d.template segment<kControlDim>(Ocp::control_index(i, 0)) = r.x.template segment<kControlDim>(q);
      y_bound.template segment<kControlDim>(Ocp::control_index(i, 0)) =
          r.y_bound.template segment<kControlDim>(q);
      d.template segment<kStateDim>(kStride * (i + 1)) =
          jac_[i] * d.template segment<kStride>(kStride * i) +
          (1.0 - xi) * c.template segment<kStateDim>(kStateDim * i);
      y_bound[Ocp::state_index(i + 1, kGamma)] = r.y_ineq[i];
    }
    y.template tail<kBoundary>() = r.y_eq;
    // Boundary-row and bound multipliers on each state, then the backward
    // recursion: stationarity in z_{i+1} gives the continuity multiplier y_i.
    Vector rest = y_bound;
    const auto rows = Ocp::boundary_rows();
    for (int b = 0; b < kBoundary; ++b) {
      rest[rows[b].a] += rows[b].sign_a * r.y_eq[b];
      if (rows[b].b >= 0) rest[rows[b].b] += rows[b].sign_b * r.y_eq[b];
    }
    rest[Ocp::objective_index()] -= 1.0;  // grad f
    StateVector next_y = StateVector::Zero();
    for (int i = kN - 1; i >= 0; --i) {
      StateVector yi = rest.template segment<kStateDim>(kStride * (i + 1));
      if (i + 1 < kN) {
        const Eigen::Matrix<double, kStride, 1> hd =
            hess_[i + 1] * d.template segment<kStride>(kStride * (i + 1));
        yi += hd.template head<kStateDim>() +
              jac_[i + 1].template leftCols<kStateDim>().transpose() * next_y;
      }
      y.template segment<kStateDim>(kStateDim * i) = yi;
      next_y = yi;
    }
  }

 private:
  static void add_term(int index, double sign, const Sensitivity& z0, const StateVector& e0,
                       const Sensitivity& zn, const StateVector& en,
                       Eigen::Matrix<double, kBoundary, kQpVars>& a, int row, double& offset) {
    const bool initial = index < kStride;
    const int k = initial ? index : index - kStride * kN;
    a.row(row) += sign * (initial ? z0.row(k) : zn.row(k));
    offset += sign * (initial ? e0[k] : en[k]);
  }
  static void set_gamma_row(int row, const Sensitivity& z, const StateVector& e, const Vector& x,
                            const Vector& xl, const Vector& xu, QpData& qp) {
    const int full = Ocp::state_index(row + 1, kGamma);
    qp.C.row(row) = z.row(kGamma);
    qp.cl[row] = xl[full] - x[full] - e[kGamma];
    qp.cu[row] = xu[full] - x[full] - e[kGamma];
  }

  std::array<Eigen::Matrix<double, kStateDim, kStride>, kN> jac_{};
  std::array<Block, kN> hess_{};
};

}  // namespace sailopt
