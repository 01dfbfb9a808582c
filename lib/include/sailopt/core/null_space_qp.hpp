// SPDX-License-Identifier: BSD-2-Clause
// The dense QP of qp.hpp with its equality rows eliminated first (the
// null-space method, Nocedal & Wright, section 16.2): for a Hessian that
// is positive definite on the null space of A but not on the whole space.
//
//   minimize 1/2 x'Hx + g'x  s.t.  A x = b,  cl <= C x <= cu,  xl <= x <= xu
//
// Why. The Goldfarb-Idnani method needs H positive definite. An SQP's
// Hessian of the Lagrangian is positive definite only on the null space of
// the active constraints near a minimum, and the SQP makes it definite on
// the whole space by adding rho A'A (sqp.hpp). That sum's condition number
// grows with rho |A|^2 / (curvature on the null space): on the paper's tack
// problems, whose condensed coupling rows have norms ~1e3, 1e8 to 1e10 at the
// rho they need, which double carries and float (eps 1.2e-7) cannot. The
// Hessian on A's null space, Z'HZ, is definite there at cond ~3e3.
//
// How. A' = Q [R; 0] (Householder), Q = [Y Z] orthogonal, R upper
// triangular (me x me). Every x with A x = b is x_p + Z w, x_p = Y R'^-1 b.
// The reduced QP in w has Hessian Z'HZ, gradient Z'(g + H x_p), the rows
// C Z with sides shifted by C x_p, and each bound x_j as the row Z_j (j-th
// row of Z) with sides shifted by (x_p)_j; qp.hpp solves it (its
// Cholesky of Z'HZ is the convexity test). Back in x: the bound rows'
// multipliers are the bounds', and y_eq solves A'y_eq = -(Hx + g + C'y +
// y_bound) (exactly, through R, where the reduced point is stationary).
// kOptimal is certified again on the original problem (qp.hpp's scaled
// check, sums in twice the precision): the reduced QP's data carry the
// transformation's rounding.
//
// kInfeasible is the reduced problem's verified Farkas combination: its
// sides carry the transformation's rounding (~n eps of the data), so a
// feasible set thinner than that (an equality and a bound meeting in one
// point) may be reported infeasible; the SQP then takes its elastic QP.
// Equality rows must be linearly independent: a row whose part outside
// the earlier rows' span is below dependency_tol times its norm (R's
// diagonal) is kNumericalFailure; the full-space QpSolver takes them.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Core>

#include "sailopt/core/qp.hpp"

namespace sailopt {

template <int kVars, int kEq, int kIneq, class Probe = NoProbe, QpHessian kHessian = QpHessian::kDefinite,
          class Scalar = double>
class NullSpaceQpSolver {
  static_assert(kEq > 0 && kEq < kVars, "the null-space QP needs 0 < equality rows < variables");
  static constexpr int kFree = kVars - kEq;    // reduced variables w
  static constexpr int kRows = kIneq + kVars;  // reduced rows: C Z, then the bounds' rows of Z
  using Inner = QpSolver<kFree, 0, kRows, Probe, kHessian, Scalar>;
  static constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  static constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();

 public:
  using Problem = QpProblem<kVars, kEq, kIneq, Scalar>;
  using Result = QpResult<kVars, kEq, kIneq, Scalar>;
  using WorkingSet = QpWorkingSet<kVars, kIneq>;

  // As QpSolver::solve; the result lives in the solver until the next solve.
  [[nodiscard]] const Result& solve(const Problem& qp, const BasicQpSettings<Scalar>& settings = {},
                                    const WorkingSet* warm_start = nullptr) {
    qp_ = &qp;
    result_.iterations = result_.attempts = 0;
    if (!qp_settings_valid(settings)) return fail(QpStatus::kInvalidSettings);
    if (!qp.A.allFinite() || !qp.b.allFinite()) return fail(QpStatus::kNumericalFailure);
    if (!factor_equalities(settings.dependency_tol)) return fail(QpStatus::kNumericalFailure);
    reduce();
    typename Inner::WorkingSet inner_start;  // the bounds are rows kIneq.. of the reduced QP
    inner_start.clear();
    if (warm_start != nullptr) {
      for (int i = 0; i < kIneq; ++i) inner_start.rows[at(i)] = warm_start->rows[at(i)];
      for (int j = 0; j < kVars; ++j) inner_start.rows[at(kIneq + j)] = warm_start->bounds[at(j)];
    }
    // The caller's iteration cap is the original problem's (the reduced one's
    // automatic cap counts its bound rows as general rows: larger).
    BasicQpSettings<Scalar> inner_settings = settings;
    if (inner_settings.max_iterations <= 0) inner_settings.max_iterations = qp_auto_max_iterations(kVars, kEq, kIneq);
    const auto& inner = inner_.solve(reduced_, inner_settings, warm_start != nullptr ? &inner_start : nullptr);
    expand(inner);
    if (inner.status == QpStatus::kOptimal && !certified(settings.certify_tol))
      result_.status = QpStatus::kNumericalFailure;
    return result_;
  }
  const Result& result() const { return result_; }

 private:
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  const Result& fail(QpStatus status) {
    result_.status = status;
    result_.set_no_iterate();
    return result_;
  }

  // A' = Q [R; 0] by Householder reflections P_k = I - beta v v', Q = P_0
  // ... P_{me-1} accumulated; then x_p = Y R'^-1 b. False if a row is
  // dependent on the earlier ones (header comment).
  bool factor_equalities(Scalar dependency_tol) {
    Eigen::Matrix<Scalar, kVars, kEq> m = qp_->A.transpose();
    q_.setIdentity();
    for (int k = 0; k < kEq; ++k) {
      const int len = kVars - k;
      const Scalar row_norm = qp_->A.row(k).norm();
      const Scalar norm = m.col(k).segment(k, len).norm();
      if (!(norm > dependency_tol * row_norm)) return false;
      const Scalar alpha = m(k, k) > 0 ? -norm : norm;
      v_.segment(k, len) = m.col(k).segment(k, len);
      v_[k] -= alpha;
      const Scalar beta = 2 / v_.segment(k, len).squaredNorm();
      for (int j = k + 1; j < kEq; ++j)
        m.col(j).segment(k, len) -= (beta * v_.segment(k, len).dot(m.col(j).segment(k, len))) * v_.segment(k, len);
      r_.col(k).head(k) = m.col(k).head(k);
      r_(k, k) = alpha;
      for (int i = 0; i < kVars; ++i)
        q_.row(i).segment(k, len) -= (beta * q_.row(i).segment(k, len).dot(v_.segment(k, len))) *
                                     v_.segment(k, len).transpose();
    }
    // R' u = b (forward substitution), x_p = Y u.
    Eigen::Matrix<Scalar, kEq, 1> u;
    for (int k = 0; k < kEq; ++k) u[k] = (qp_->b[k] - r_.col(k).head(k).dot(u.head(k))) / r_(k, k);
    xp_.noalias() = q_.template leftCols<kEq>() * u;
    return true;
  }

  // The reduced QP in w (header comment); H is read from its lower triangle.
  void reduce() {
    const auto& qp = *qp_;
    const auto z = q_.template rightCols<kFree>();
    for (int j = 0; j < kFree; ++j) hz_.col(j) = h_times(z.col(j));
    // Coefficient-wise products: Eigen's blocked matrix product allocates
    // its packing buffers on the heap.
    reduced_.H.noalias() = z.transpose().lazyProduct(hz_);
    v_ = h_times(xp_) + qp.g;
    reduced_.g.noalias() = z.transpose() * v_;
    if constexpr (kIneq > 0) {
      reduced_.C.template topRows<kIneq>().noalias() = qp.C.lazyProduct(z);
      const Eigen::Matrix<Scalar, kIneq, 1> cx = qp.C * xp_;
      reduced_.cl.template head<kIneq>() = qp.cl - cx;
      reduced_.cu.template head<kIneq>() = qp.cu - cx;
    }
    reduced_.C.template bottomRows<kVars>() = z;
    reduced_.cl.template tail<kVars>() = qp.xl - xp_;
    reduced_.cu.template tail<kVars>() = qp.xu - xp_;
    reduced_.xl.setConstant(-kInf);
    reduced_.xu.setConstant(kInf);
  }

  // The reduced result in x (header comment), with the original problem's
  // objective and KKT residuals.
  void expand(const typename Inner::Result& inner) {
    const auto& qp = *qp_;
    Result& res = result_;
    res.status = inner.status;
    res.iterations = inner.iterations;
    res.attempts = inner.attempts;
    res.x.noalias() = q_.template rightCols<kFree>() * inner.x;
    res.x += xp_;
    if constexpr (kIneq > 0) res.y_ineq = inner.y_ineq.template head<kIneq>();
    res.y_bound = inner.y_ineq.template tail<kVars>();
    for (int i = 0; i < kIneq; ++i) res.working_set.rows[at(i)] = inner.working_set.rows[at(i)];
    for (int j = 0; j < kVars; ++j) res.working_set.bounds[at(j)] = inner.working_set.rows[at(kIneq + j)];
    // r = Hx + g + C'y + y_bound; A'y_eq = Y R y_eq = -r: R y_eq = -Y'r.
    v_ = h_times(res.x);
    res.objective = Scalar(0.5) * res.x.dot(v_) + qp.g.dot(res.x);
    v_ += qp.g + res.y_bound;
    if constexpr (kIneq > 0) v_.noalias() += qp.C.transpose() * res.y_ineq;
    Eigen::Matrix<Scalar, kEq, 1> t = -(q_.template leftCols<kEq>().transpose() * v_);
    for (int k = kEq - 1; k >= 0; --k) {
      const int tail = kEq - 1 - k;
      t[k] = (t[k] - r_.row(k).tail(tail).dot(t.tail(tail))) / r_(k, k);
    }
    res.y_eq = t;
    v_.noalias() += qp.A.transpose() * res.y_eq;
    res.kkt.stationarity = v_.template lpNorm<Eigen::Infinity>();
    Scalar feas = 0, comp = 0;
    const auto side = [&](Scalar value, Scalar lo, Scalar up, Scalar y) {
      feas = std::fmax(feas, std::fmax(lo - value, value - up));
      if (y != 0) comp = std::fmax(comp, std::fabs(y) * std::fabs(value - (y < 0 ? lo : up)));
    };
    for (int k = 0; k < kEq; ++k) side(qp.A.row(k).dot(res.x), qp.b[k], qp.b[k], 0);
    if constexpr (kIneq > 0)
      for (int i = 0; i < kIneq; ++i) side(qp.C.row(i).dot(res.x), qp.cl[i], qp.cu[i], res.y_ineq[i]);
    for (int j = 0; j < kVars; ++j) side(res.x[j], qp.xl[j], qp.xu[j], res.y_bound[j]);
    res.kkt.feasibility = feas;
    res.kkt.complementarity = comp;
    if (!res.x.allFinite()) res.kkt = {kInf, kInf, kInf};                  // no iterate
    else if (!res.y_eq.allFinite()) res.kkt.stationarity = kInf;  // feasibility is still x's
  }
  // H v from H's lower triangle.
  template <class V>
  Eigen::Matrix<Scalar, kVars, 1> h_times(const V& v) const {
    const auto& H = qp_->H;
    Eigen::Matrix<Scalar, kVars, 1> out;
    for (int i = 0; i < kVars; ++i) {
      Scalar sum = 0;
      for (int j = 0; j < kVars; ++j) sum += (j <= i ? H(i, j) : H(j, i)) * v[j];
      out[i] = sum;
    }
    return out;
  }

  // qp.hpp's certificate of kOptimal on the original problem: stationarity
  // within tol of |H||x| + |g|, each side within tol of |side| + |row|_1,
  // a multiplier only on a side that holds; every sum in twice the
  // precision, its rounding bound added.
  bool certified(Scalar tol) const {
    const auto& qp = *qp_;
    const Result& res = result_;
    if (!res.x.allFinite() || !std::isfinite(res.objective)) return false;
    constexpr Scalar gamma2 = detail::dot2_gamma2<Scalar>(kVars + kEq + kIneq + 2);
    Scalar scale = 0, worst = 0;
    for (int i = 0; i < kVars; ++i) {
      detail::Dot2<Scalar> r;
      Scalar data = std::fabs(qp.g[i]), terms = std::fabs(res.y_bound[i]);
      for (int j = 0; j < kVars; ++j) {
        const Scalar h = j < i ? qp.H(i, j) : qp.H(j, i);
        r.add(h, res.x[j]);
        data += std::fabs(h * res.x[j]);
      }
      r.add(qp.g[i], 1);
      for (int k = 0; k < kEq; ++k) r.add(qp.A(k, i), res.y_eq[k]), terms += std::fabs(qp.A(k, i) * res.y_eq[k]);
      for (int k = 0; k < kIneq; ++k)
        r.add(qp.C(k, i), res.y_ineq[k]), terms += std::fabs(qp.C(k, i) * res.y_ineq[k]);
      r.add(res.y_bound[i], 1);
      scale = std::fmax(scale, data);
      worst = std::fmax(worst, std::fabs(r.value()) * (1 + kEps) + gamma2 * (data + terms));
    }
    if (!(worst <= tol * scale)) return false;
    const auto holds = [&](const auto& row, Scalar lo, Scalar up, Scalar y) {
      detail::Dot2<Scalar> v;
      Scalar terms = 0;
      for (int j = 0; j < kVars; ++j) v.add(row[j], res.x[j]), terms += std::fabs(row[j] * res.x[j]);
      const Scalar value = v.value(), rounding = kEps * std::fabs(value) + gamma2 * terms;
      const Scalar unit = row.template lpNorm<1>();
      const Scalar lo_tol = tol * (std::fabs(lo) + unit) - rounding, up_tol = tol * (std::fabs(up) + unit) - rounding;
      if (lo > -kInf && !(lo - value <= lo_tol)) return false;
      if (up < kInf && !(value - up <= up_tol)) return false;
      if (y < 0 && !(value - lo <= lo_tol)) return false;
      return !(y > 0 && !(up - value <= up_tol));
    };
    for (int k = 0; k < kEq; ++k)
      if (!holds(qp.A.row(k), qp.b[k], qp.b[k], 0)) return false;
    if constexpr (kIneq > 0)
      for (int i = 0; i < kIneq; ++i)
        if (!holds(qp.C.row(i), qp.cl[i], qp.cu[i], res.y_ineq[i])) return false;
    using Row = Eigen::Matrix<Scalar, 1, kVars>;
    for (int j = 0; j < kVars; ++j)
      if (!holds(Row::Unit(j), qp.xl[j], qp.xu[j], res.y_bound[j])) return false;
    return true;
  }

  const Problem* qp_ = nullptr;
  Inner inner_;
  typename Inner::Problem reduced_;
  Eigen::Matrix<Scalar, kVars, kVars> q_;  // [Y Z]
  Eigen::Matrix<Scalar, kEq, kEq> r_ = Eigen::Matrix<Scalar, kEq, kEq>::Zero();
  Eigen::Matrix<Scalar, kVars, 1> xp_, v_;
  Eigen::Matrix<Scalar, kVars, kFree> hz_;
  Result result_{};
};

}  // namespace sailopt
