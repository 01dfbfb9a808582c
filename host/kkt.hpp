// SPDX-License-Identifier: BSD-2-Clause
// The independent KKT check of every solver's result (sailopt's SQP, Ipopt,
// NLopt SLSQP): residuals of the dense NLP (lib's nlp.hpp interface) at a
// primal-dual point, evaluated from the NLP's own functions and derivatives,
// never from a solver's internal quantities. Needs no solver library.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <concepts>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace sailopt {

// KKT residuals of the NLP at a point, infinity norms, unscaled, with the
// definitions of the SQP: stationarity |grad f + J'y + y_bound|, feasibility
// the largest equality, inequality or bound violation, complementarity the
// largest |multiplier| * slack of its (inequality or bound) side.
struct NlpKkt {
  double stationarity = std::numeric_limits<double>::infinity();
  double feasibility = std::numeric_limits<double>::infinity();
  double complementarity = std::numeric_limits<double>::infinity();
};

// The largest equality, inequality or bound violation at x (infinite if the
// NLP cannot be evaluated there); c is the constraint vector at x.
template <class Nlp>
double constraint_violation(Nlp& nlp, const typename Nlp::Vector& x,
                            const typename Nlp::ConVector& c) {
  typename Nlp::Vector xl, xu;
  nlp.bounds(xl, xu);
  typename Nlp::IneqVector cl, cu;
  nlp.inequality_bounds(cl, cu);
  double v = 0.0;
  for (int i = 0; i < Nlp::kEq; ++i) v = std::max(v, std::abs(c[i]));
  for (int i = 0; i < Nlp::kIneq; ++i) {
    v = std::max({v, cl[i] - c[Nlp::kEq + i], c[Nlp::kEq + i] - cu[i]});
  }
  for (int j = 0; j < Nlp::kVars; ++j) v = std::max({v, xl[j] - x[j], x[j] - xu[j]});
  return std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
}

// An NLP that gives its Jacobian as values at listed positions
// (ShootingNlp::sparse_gradients): then no dense kCons x kVars matrix is
// formed, which for an OCP at large N no stack holds.
template <class Nlp>
concept SparseNlp = requires(Nlp& nlp, const typename Nlp::Vector& x, typename Nlp::Vector& g, double* v,
                             int* rows) {
  { nlp.sparse_gradients(x, g, v) } -> std::same_as<bool>;
  Nlp::jacobian_structure(rows, rows);
};

// grad f + J'y at x, on the heap for any size; false if the NLP fails there.
template <class Nlp>
bool lagrangian_gradient(Nlp& nlp, const typename Nlp::Vector& x, const typename Nlp::ConVector& y,
                         typename Nlp::Vector& out) {
  if constexpr (SparseNlp<Nlp>) {
    std::vector<int> rows(Nlp::kJacobianNonzeros), cols(Nlp::kJacobianNonzeros);
    std::vector<double> values(Nlp::kJacobianNonzeros);
    Nlp::jacobian_structure(rows.data(), cols.data());
    if (!nlp.sparse_gradients(x, out, values.data())) return false;
    for (int k = 0; k < Nlp::kJacobianNonzeros; ++k) out[cols[k]] += values[k] * y[rows[k]];
  } else {
    const auto jac = std::make_unique<typename Nlp::Jacobian>();
    if (!nlp.gradients(x, out, *jac)) return false;
    out += jac->transpose() * y;
  }
  return true;
}

template <class Nlp>
NlpKkt kkt_residuals(Nlp& nlp, const typename Nlp::Vector& x, const typename Nlp::ConVector& y,
                     const typename Nlp::Vector& y_bound) {
  NlpKkt k;
  double f;
  typename Nlp::ConVector c;
  typename Nlp::Vector grad;
  if (!nlp.evaluate(x, f, c) || !lagrangian_gradient(nlp, x, y, grad)) return k;
  typename Nlp::Vector xl, xu;
  nlp.bounds(xl, xu);
  typename Nlp::IneqVector cl, cu;
  nlp.inequality_bounds(cl, cu);
  k.stationarity = (grad + y_bound).template lpNorm<Eigen::Infinity>();
  k.feasibility = constraint_violation(nlp, x, c);
  k.complementarity = 0.0;
  // y_i <= 0 belongs to the lower side, y_i >= 0 to the upper (nlp.hpp).
  const auto side = [&k](double value, double lower, double upper, double multiplier) {
    if (multiplier == 0.0) return;
    const double slack = multiplier < 0 ? value - lower : upper - value;
    k.complementarity = std::max(k.complementarity, std::abs(multiplier) * std::max(slack, 0.0));
  };
  for (int i = 0; i < Nlp::kIneq; ++i) side(c[Nlp::kEq + i], cl[i], cu[i], y[Nlp::kEq + i]);
  for (int j = 0; j < Nlp::kVars; ++j) side(x[j], xl[j], xu[j], y_bound[j]);
  return k;
}

// The constraint violation alone, for a solver that returns no multipliers
// it can be checked against (infinite if the NLP cannot be evaluated at x).
template <class Nlp>
double constraint_violation(Nlp& nlp, const typename Nlp::Vector& x) {
  double f;
  typename Nlp::ConVector c;
  if (!nlp.evaluate(x, f, c)) return std::numeric_limits<double>::infinity();
  return constraint_violation(nlp, x, c);
}

}  // namespace sailopt
