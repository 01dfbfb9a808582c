// SPDX-License-Identifier: BSD-2-Clause
// The dense-NLP interface the SQP (and the host's Ipopt and NLopt adapters)
// solve:
//
//   minimize f(x)  subject to  c_E(x) = 0,  cl <= c_I(x) <= cu,  xl <= x <= xu
//
// with compile-time sizes kVars, kEq, kIneq (kCons = kEq + kIneq, c = (c_E, c_I)).
// Each bool is false when the functions cannot be evaluated at x; the
// problem's own status of that failure is last_eval_status(). Multipliers
// follow L = f + y'c + y_bound'x: y_i <= 0 at a lower bound, >= 0 at an upper.
// Optional: constraint_magnitudes(x, c, m), each row's magnitude m_i >= 0,
// the size of the values whose difference c_i is (ConstraintMagnitudes):
// the SQP's feasibility test allows for their rounding.
#pragma once

#include <Eigen/Core>
#include <concepts>

namespace sailopt {

// The scalar an NLP computes in: its member type Scalar, double if it has none.
template <class Nlp>
struct NlpScalarOf {
  using type = double;
};
template <class Nlp>
  requires requires { typename Nlp::Scalar; }
struct NlpScalarOf<Nlp> {
  using type = typename Nlp::Scalar;
};
template <class Nlp>
using NlpScalar = typename NlpScalarOf<Nlp>::type;

template <class Nlp>
concept DenseNlp =
    requires { requires Nlp::kVars >= 1 && Nlp::kEq >= 0 && Nlp::kIneq >= 0; typename Nlp::EvalStatus; } &&
    requires(Nlp& nlp, const Nlp& cnlp, const Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, 1>& x,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, 1>& v, Eigen::Matrix<NlpScalar<Nlp>, Nlp::kIneq, 1>& iv,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, 1>& c,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, Nlp::kVars>& jac,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, Nlp::kVars>& hess, NlpScalar<Nlp>& f) {
      cnlp.bounds(v, v);
      cnlp.inequality_bounds(iv, iv);
      { nlp.evaluate(x, f, c) } -> std::same_as<bool>;
      { nlp.gradients(x, v, jac) } -> std::same_as<bool>;
      { nlp.lagrangian_hessian(x, 1.0, c, hess) } -> std::same_as<bool>;
      { cnlp.last_eval_status() } -> std::same_as<typename Nlp::EvalStatus>;
    };

template <class Nlp>
concept ConstraintMagnitudes =
    requires(const Nlp& nlp, const Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, 1>& x,
             const Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, 1>& c,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, 1>& m) { nlp.constraint_magnitudes(x, c, m); };

// The evaluation status of an NLP whose functions have no failure to name.
enum class EvalOk : unsigned char { kOk };
constexpr const char* to_string(EvalOk) { return "ok"; }

// Relaxation of an inequality row that the current point violates: the
// elastic QP (Powell) scales every linearised violation by (1 - xi).
template <class Scalar>
Scalar violation_shift(Scalar c, Scalar lower, Scalar upper) {
  if (c < lower) return lower - c;
  if (c > upper) return upper - c;
  return Scalar(0);
}

}  // namespace sailopt
