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

#include "sailopt/core/bfgs.hpp"
#include "sailopt/models/sailboat/ocp.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"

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
  // Each block's derivatives over its five seeded inputs r = (gamma, vx, vy,
  // omega, alpha) (step_derivatives.hpp): the position columns of dz+/d(z, q)
  // are [0; I; 0], and the position rows and columns of the Lagrangian's
  // Hessian are zero (4), for the exact Hessian and for BFGS alike.
  static constexpr int kSeeds = 5;
  using Seeded = Eigen::Matrix<double, kSeeds, 1>;
  using SeededJacobian = Eigen::Matrix<double, kStateDim, kSeeds>;  // dz+/dr
  using SeededHessian = Eigen::Matrix<double, kSeeds, kSeeds>;      // d2 L / dr2
  using Sensitivity = Eigen::Matrix<double, kStateDim, kQpVars>;    // d dz_i / dy

  [[nodiscard]] bool linearise(Ocp& ocp, const Vector& x, const ConVector& y, HessianMode mode) {
    StepDerivatives d;
    for (int i = 0; i < kN; ++i) {
      const StateVector w = y.template segment<kStateDim>(kStateDim * i);
      const bool ok = mode == HessianMode::kExact ? ocp.template interval_derivatives<true>(i, x, w, d)
                                                  : ocp.template interval_derivatives<false>(i, x, w, d);
      if (!ok) return false;
      for (int a = 0; a < kSeeds; ++a) {
        jac_[i].col(a) = d.jacobian.col(detail::kSeeded[a]);
        if (mode != HessianMode::kExact) continue;
        for (int b = 0; b < kSeeds; ++b) hess_[i](a, b) = d.hessian(detail::kSeeded[a], detail::kSeeded[b]);
      }
    }
    return true;
  }
  void reset_quasi_newton() {
    for (SeededHessian& h : hess_) h.setIdentity();
  }
  // The Lagrangian is separable over the blocks, so each block has its own
  // curvature pair (s_i, dy_i). It is linear in the positions (4), so only
  // the 5 x 5 part over the other inputs is approximated; the rest stays 0.
  void bfgs_update(const Vector& s, const Vector& dy) {
    for (int i = 0; i < kN; ++i) {
      damped_bfgs_update<kSeeds>(hess_[i], seeded(s, kStride * i), seeded(dy, kStride * i));
    }
  }

  // grad f + J'y: continuity rows F(z_i, q_i) - z_{i+1}, then the boundary rows.
  void lagrangian_gradient(const ConVector& y, Vector& out) const {
    out.setZero();
    out[Ocp::objective_index()] = -1.0;
    for (int i = 0; i < kN; ++i) {
      const StateVector yi = y.template segment<kStateDim>(kStateDim * i);
      const Seeded jy = jac_[i].transpose() * yi;
      for (int a = 0; a < kSeeds; ++a) out[kStride * i + detail::kSeeded[a]] += jy[a];
      out[kStride * i + kPx] += yi[kPx];  // the [0; I; 0] columns
      out[kStride * i + kPy] += yi[kPy];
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
          step_times(i, d, kStride * i) - d.template segment<kStateDim>(kStride * (i + 1));
    }
    const auto rows = Ocp::boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      out[Ocp::kContinuity + r] = rows[r].sign_a * d[rows[r].a] + (rows[r].b >= 0 ? rows[r].sign_b * d[rows[r].b] : 0.0);
    }
  }

  // dz_i = Z_i y + e_i (e_i: the step at y = 0), forward over the intervals
  // from Z_0 = [I 0], e_0 = 0:
  //   Z_{i+1} = A_i Z_i + B_i [0 .. I .. 0] - c_i e_xi',  e_{i+1} = A_i e_i + c_i.
  // The condensed Hessian is sum_i R_i' H_i R_i and the gradient's curvature
  // part sum_i R_i' H_i (e_i restricted to r), with R_i = dr_i/dy the seeded
  // rows (gamma, vx, vy) of Z_i over the unit rows of dq_i. R_i is zero
  // outside its first 7 + 2i columns and the xi column, and H is symmetric:
  // only those columns and the lower triangle are summed.
  void assemble(const Ocp&, const Vector& x, const ConVector& c, const Vector& xl,
                const Vector& xu, double elastic_weight, QpData& qp) const {
    qp.H.setZero();
    qp.g.setZero();
    Sensitivity z = Sensitivity::Zero();
    z.template leftCols<kStateDim>().setIdentity();
    StateVector e = StateVector::Zero();
    for (int i = 0; i < kN; ++i) {
      const int q = kStateDim + kControlDim * i;  // column of dq_i in y
      const int active = q + kControlDim;         // R_i's columns 0..active-1, and xi
      const auto column = [&](int m) {            // column m of R_i
        const int j = m < active ? m : kXi;
        Seeded r;
        r << z(kGamma, j), z(kVx, j), z(kVy, j), j == q ? 1.0 : 0.0, j == q + 1 ? 1.0 : 0.0;
        return r;
      };
      for (int mk = 0; mk <= active; ++mk) {
        const int k = mk < active ? mk : kXi;
        const Seeded hr = hess_[i] * column(mk);
        for (int mj = mk; mj <= active; ++mj) qp.H(mj < active ? mj : kXi, k) += column(mj).dot(hr);
      }
      Seeded er;
      er << e[kGamma], e[kVx], e[kVy], 0.0, 0.0;
      const Seeded he = hess_[i] * er;
      for (int mj = 0; mj <= active; ++mj) qp.g[mj < active ? mj : kXi] += column(mj).dot(he);
      // gamma_i bound as a row (the i = 0 bound is a bound on dz_0)
      if (i > 0) set_gamma_row(i - 1, z, e, x, xl, xu, qp);
      for (int j = 0; j < q; ++j) z.col(j) = state_step(i, z.col(j));
      z.col(kXi) = state_step(i, z.col(kXi)) - c.template segment<kStateDim>(kStateDim * i);
      z.col(q) = jac_[i].col(3);  // B_i
      z.col(q + 1) = jac_[i].col(4);
      e = state_step(i, e) + c.template segment<kStateDim>(kStateDim * i);
    }
    for (int k = 1; k < kQpVars; ++k) {  // the upper triangle by symmetry
      for (int j = 0; j < k; ++j) qp.H(j, k) = qp.H(k, j);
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
    // Boundary rows on z_0 (= y, Z_0 = [I 0]) and z_N (= Z_N y + e_N), relaxed by xi.
    const auto rows = Ocp::boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      qp.A.row(r).setZero();
      double offset = 0.0;
      add_term(rows[r].a, rows[r].sign_a, z, e, qp.A, r, offset);
      if (rows[r].b >= 0) add_term(rows[r].b, rows[r].sign_b, z, e, qp.A, r, offset);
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
  void recover(const ConVector& c, const QpOut& r, Vector& d, ConVector& y,
               Vector& y_bound, double& xi) const {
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
          step_times(i, d, kStride * i) + (1.0 - xi) * c.template segment<kStateDim>(kStateDim * i);
      y_bound[Ocp::state_index(i + 1, kGamma)] = r.y_ineq[i];
    }
    y.template tail<kBoundary>() = r.y_eq;
    // Boundary-row and bound multipliers on each state, then the backward
    // recursion: stationarity in z_{i+1} gives the continuity multiplier
    // y_i = rest_{i+1} + (H_{i+1} d_{i+1})_z + A_{i+1}' y_{i+1}.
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
        const Seeded hd = hess_[i + 1] * seeded(d, kStride * (i + 1));
        const Seeded ay = jac_[i + 1].transpose() * next_y;
        yi[kGamma] += hd[0] + ay[0];
        yi[kPx] += next_y[kPx];  // the [0; I; 0] columns of A
        yi[kPy] += next_y[kPy];
        yi[kVx] += hd[1] + ay[1];
        yi[kVy] += hd[2] + ay[2];
      }
      y.template segment<kStateDim>(kStateDim * i) = yi;
      next_y = yi;
    }
  }

 private:
  // The seeded entries r of the block of v that starts at `start`.
  static Seeded seeded(const Vector& v, int start) {
    Seeded r;
    for (int a = 0; a < kSeeds; ++a) r[a] = v[start + detail::kSeeded[a]];
    return r;
  }
  // [A_i B_i] times the block of v that starts at `start`.
  StateVector step_times(int i, const Vector& v, int start) const {
    StateVector r = jac_[i] * seeded(v, start);
    r[kPx] += v[start + kPx];
    r[kPy] += v[start + kPy];
    return r;
  }
  // A_i dz.
  template <class Column>
  StateVector state_step(int i, const Column& dz) const {
    StateVector r = jac_[i].template leftCols<3>() * Eigen::Vector3d(dz[kGamma], dz[kVx], dz[kVy]);
    r[kPx] += dz[kPx];
    r[kPy] += dz[kPy];
    return r;
  }
  static void add_term(int index, double sign, const Sensitivity& zn, const StateVector& en,
                       Eigen::Matrix<double, kBoundary, kQpVars>& a, int row, double& offset) {
    if (index < kStride) {  // dz_0 = y
      a(row, index) += sign;
      return;
    }
    const int k = index - kStride * kN;
    a.row(row) += sign * zn.row(k);
    offset += sign * en[k];
  }
  static void set_gamma_row(int row, const Sensitivity& z, const StateVector& e, const Vector& x,
                            const Vector& xl, const Vector& xu, QpData& qp) {
    const int full = Ocp::state_index(row + 1, kGamma);
    qp.C.row(row) = z.row(kGamma);
    qp.cl[row] = xl[full] - x[full] - e[kGamma];
    qp.cu[row] = xu[full] - x[full] - e[kGamma];
  }

  std::array<SeededJacobian, kN> jac_{};
  std::array<SeededHessian, kN> hess_{};
};

}  // namespace sailopt
