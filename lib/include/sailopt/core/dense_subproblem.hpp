// SPDX-License-Identifier: BSD-2-Clause
// The QP subproblem of a dense NLP (core/nlp.hpp): the full-space step d
// with the NLP's dense Jacobian and Hessian, and Powell's elastic variable.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "sailopt/core/bfgs.hpp"
#include "sailopt/core/nlp.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"

namespace sailopt {

// The QP subproblem of a dense NLP: variables (d, xi), xi the elastic
// relaxation (fixed at 0 unless the linearisation is infeasible).
template <DenseNlp Nlp>
class DenseSubproblem {
 public:
  static constexpr int kVars = Nlp::kVars, kEq = Nlp::kEq, kIneq = Nlp::kIneq;
  static constexpr int kCons = kEq + kIneq;
  static constexpr int kQpVars = kVars + 1, kQpIneq = kIneq;
  using Scalar = NlpScalar<Nlp>;
  using Vector = Eigen::Matrix<Scalar, kVars, 1>;
  using ConVector = Eigen::Matrix<Scalar, kCons, 1>;
  using Qp = QpSolver<kQpVars, kEq, kIneq, NoProbe, QpHessian::kDefinite, Scalar>;  // the SQP convexifies
  using QpData = QpProblem<kQpVars, kEq, kIneq, Scalar>;
  using QpOut = QpResult<kQpVars, kEq, kIneq, Scalar>;

  [[nodiscard]] bool linearise(Nlp& nlp, const Vector& x, const ConVector& y, HessianMode mode) {
    if (!nlp.gradients(x, grad_, jac_)) return false;
    return mode == HessianMode::kBfgs || nlp.lagrangian_hessian(x, Scalar(1), y, hess_);
  }
  void reset_quasi_newton() { hess_.setIdentity(); }
  void bfgs_update(const Vector& s, const Vector& dy) { damped_bfgs_update(hess_, s, dy); }

  // grad f + J'y at the linearisation point.
  void lagrangian_gradient(const ConVector& y, Vector& out) const {
    out = grad_ + jac_.transpose() * y;
  }
  Scalar objective_slope(const Vector& d) const { return grad_.dot(d); }
  void jacobian_times(const Vector& d, ConVector& out) const { out = jac_ * d; }

  // min 1/2 d'Hd + grad'd + w xi  s.t. linearised constraints relaxed by xi.
  void assemble(const Nlp& nlp, const Vector& x, const ConVector& c, const Vector& xl,
                const Vector& xu, Scalar elastic_weight, QpData& qp) const {
    qp.H.setZero();
    qp.H.template topLeftCorner<kVars, kVars>() = hess_;
    qp.H(kVars, kVars) = elastic_weight > 0 ? elastic_weight : Scalar(1);
    qp.g.template head<kVars>() = grad_;
    qp.g[kVars] = elastic_weight;
    // c_E + J_E d = xi c_E
    qp.A.template leftCols<kVars>() = jac_.template topRows<kEq>();
    qp.A.col(kVars) = -c.template head<kEq>();
    qp.b = -c.template head<kEq>();
    // cl <= c_I + J_I d + xi shift <= cu
    Eigen::Matrix<Scalar, kIneq, 1> cl, cu;
    nlp.inequality_bounds(cl, cu);
    qp.C.template leftCols<kVars>() = jac_.template bottomRows<kIneq>();
    for (int i = 0; i < kIneq; ++i) {
      const Scalar ci = c[kEq + i];
      qp.C(i, kVars) = violation_shift(ci, cl[i], cu[i]);
      qp.cl[i] = cl[i] - ci;
      qp.cu[i] = cu[i] - ci;
    }
    qp.xl.template head<kVars>() = xl - x;
    qp.xu.template head<kVars>() = xu - x;
    qp.xl[kVars] = Scalar(0);
    qp.xu[kVars] = elastic_weight > 0 ? Scalar(1) : Scalar(0);
  }

  void recover(const ConVector&, const QpOut& r, Vector& d, ConVector& y,
               Vector& y_bound, Scalar& xi) const {
    d = r.x.template head<kVars>();
    xi = r.x[kVars];
    y.template head<kEq>() = r.y_eq;
    y.template tail<kIneq>() = r.y_ineq;
    y_bound = r.y_bound.template head<kVars>();
  }

 private:
  Vector grad_ = Vector::Zero();
  Eigen::Matrix<Scalar, kCons, kVars> jac_ = Eigen::Matrix<Scalar, kCons, kVars>::Zero();
  Eigen::Matrix<Scalar, kVars, kVars> hess_ = Eigen::Matrix<Scalar, kVars, kVars>::Identity();
};

}  // namespace sailopt
