// The dense-NLP interface the SQP (and the host's Ipopt adapter) solve, and
// the dense QP subproblem built from it.
//
//   minimize f(x)  subject to  c_E(x) = 0,  cl <= c_I(x) <= cu,  xl <= x <= xu
//
// A problem type provides, with compile-time sizes kVars, kEq, kIneq
// (kCons = kEq + kIneq, c = (c_E, c_I)):
//   void bounds(Vector& xl, Vector& xu) const;
//   void inequality_bounds(IneqVector& cl, IneqVector& cu) const;
//   bool evaluate(const Vector& x, double& f, ConVector& c);
//   bool gradients(const Vector& x, Vector& grad_f, Jacobian& dc_dx);
//   bool lagrangian_hessian(const Vector& x, double obj_factor, const ConVector& y, Hessian& h);
//   bool initial_guess(Vector& x);
// Each bool is false when the functions cannot be evaluated at x. Multipliers
// follow L = f + y'c + y_bound'x: y_i <= 0 at a lower bound, >= 0 at an upper.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "sailopt/core/bfgs.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"

namespace sailopt {

// Relaxation of an inequality row that the current point violates: the
// elastic QP (Powell) scales every linearised violation by (1 - xi).
inline double violation_shift(double c, double lower, double upper) {
  if (c < lower) return lower - c;
  if (c > upper) return upper - c;
  return 0.0;
}

// The QP subproblem of a dense NLP: variables (d, xi), xi the elastic
// relaxation (fixed at 0 unless the linearisation is infeasible).
template <class Nlp>
class DenseSubproblem {
 public:
  static constexpr int kVars = Nlp::kVars, kEq = Nlp::kEq, kIneq = Nlp::kIneq;
  static constexpr int kCons = kEq + kIneq;
  static constexpr int kQpVars = kVars + 1, kQpIneq = kIneq;
  using Vector = Eigen::Matrix<double, kVars, 1>;
  using ConVector = Eigen::Matrix<double, kCons, 1>;
  using Qp = QpSolver<kQpVars, kEq, kIneq>;
  using QpData = QpProblem<kQpVars, kEq, kIneq>;
  using QpOut = QpResult<kQpVars, kEq, kIneq>;

  [[nodiscard]] bool linearise(Nlp& nlp, const Vector& x, const ConVector& y, HessianMode mode) {
    if (!nlp.gradients(x, grad_, jac_)) return false;
    return mode == HessianMode::kBfgs || nlp.lagrangian_hessian(x, 1.0, y, hess_);
  }
  void reset_quasi_newton() { hess_.setIdentity(); }
  void bfgs_update(const Vector& s, const Vector& dy) { damped_bfgs_update(hess_, s, dy); }

  // grad f + J'y at the linearisation point.
  void lagrangian_gradient(const ConVector& y, Vector& out) const {
    out = grad_ + jac_.transpose() * y;
  }
  double objective_slope(const Vector& d) const { return grad_.dot(d); }
  void jacobian_times(const Vector& d, ConVector& out) const { out = jac_ * d; }

  // min 1/2 d'Hd + grad'd + w xi  s.t. linearised constraints relaxed by xi.
  void assemble(const Nlp& nlp, const Vector& x, const ConVector& c, const Vector& xl,
                const Vector& xu, double elastic_weight, QpData& qp) const {
    qp.H.setZero();
    qp.H.template topLeftCorner<kVars, kVars>() = hess_;
    qp.H(kVars, kVars) = elastic_weight > 0 ? elastic_weight : 1.0;
    qp.g.template head<kVars>() = grad_;
    qp.g[kVars] = elastic_weight;
    // c_E + J_E d = xi c_E
    qp.A.template leftCols<kVars>() = jac_.template topRows<kEq>();
    qp.A.col(kVars) = -c.template head<kEq>();
    qp.b = -c.template head<kEq>();
    // cl <= c_I + J_I d + xi shift <= cu
    Eigen::Matrix<double, kIneq, 1> cl, cu;
    nlp.inequality_bounds(cl, cu);
    qp.C.template leftCols<kVars>() = jac_.template bottomRows<kIneq>();
    for (int i = 0; i < kIneq; ++i) {
      const double ci = c[kEq + i];
      qp.C(i, kVars) = violation_shift(ci, cl[i], cu[i]);
      qp.cl[i] = cl[i] - ci;
      qp.cu[i] = cu[i] - ci;
    }
    qp.xl.template head<kVars>() = xl - x;
    qp.xu.template head<kVars>() = xu - x;
    qp.xl[kVars] = 0.0;
    qp.xu[kVars] = elastic_weight > 0 ? 1.0 : 0.0;
  }

  void recover(const ConVector&, const QpOut& r, Vector& d, ConVector& y,
               Vector& y_bound, double& xi) const {
    d = r.x.template head<kVars>();
    xi = r.x[kVars];
    y.template head<kEq>() = r.y_eq;
    y.template tail<kIneq>() = r.y_ineq;
    y_bound = r.y_bound.template head<kVars>();
  }

 private:
  Vector grad_ = Vector::Zero();
  Eigen::Matrix<double, kCons, kVars> jac_ = Eigen::Matrix<double, kCons, kVars>::Zero();
  Eigen::Matrix<double, kVars, kVars> hess_ = Eigen::Matrix<double, kVars, kVars>::Identity();
};

}  // namespace sailopt
