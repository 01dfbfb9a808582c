// SPDX-License-Identifier: BSD-2-Clause
// The float tests' check of a solve (test_ocp_float*.cpp): the problem
// solved in double and in float from its own guess, the float objective
// against the double optimum, and the float point's KKT residuals
// recomputed in double (host/kkt.hpp) against the float tolerances of
// BasicSqpSettings<float>.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "kkt.hpp"
#include "sailopt/ocp/solver.hpp"

namespace float_check {

using namespace sailopt;

// A problem's double and float twins, solved from their own guesses.
template <class Nlp>
struct Solved {
  typename Nlp::Vector x;
  std::unique_ptr<OcpSqp<Nlp>> sqp = std::make_unique<OcpSqp<Nlp>>();  // large: not on the stack
  typename OcpSqp<Nlp>::Result r;
};
template <class Nlp>
Solved<Nlp> solve(Nlp& nlp) {
  Solved<Nlp> s;
  REQUIRE(nlp.initial_guess(s.x));
  s.r = s.sqp->solve(nlp, s.x);
  return s;
}

// The float result's KKT residuals, recomputed in double at its point.
template <class DoubleNlp, class FloatResult>
NlpKkt double_kkt(DoubleNlp& nlp, const FloatResult& r) {
  const typename DoubleNlp::Vector x = r.x.template cast<double>(), yb = r.y_bound.template cast<double>();
  const typename DoubleNlp::ConVector y = r.y.template cast<double>();
  return kkt_residuals(nlp, x, y, yb);
}

// A problem in double and in float, each solved from its own guess.
template <class P, class PF>
struct Twins {
  ShootingNlp<P> nlp;
  ShootingNlp<PF> nlp_float;
  Solved<ShootingNlp<P>> d = solve(nlp);
  Solved<ShootingNlp<PF>> f = solve(nlp_float);
};

// Solved in float, objective within `relative` of the double optimum, and
// the float point's KKT residuals, in double, within the float tolerances
// (unless kkt_in_double is false: test_ocp_float_examples.cpp says when).
template <class P, class PF>
std::unique_ptr<Twins<P, PF>> check_float_solve(double relative, bool kkt_in_double = true) {
  auto t = std::make_unique<Twins<P, PF>>();
  const auto& d = t->d.r;
  const auto& f = t->f.r;
  REQUIRE(d.solved());
  INFO("float: " << to_string(f.status) << " after " << f.iterations << " iterations, objective " << f.objective
                 << " (double " << d.objective << " after " << d.iterations << ")");
  REQUIRE(f.solved());
  CHECK(std::abs(double(f.objective) - d.objective) <= relative * std::max(1.0, std::abs(d.objective)));
  if (!kkt_in_double) return t;
  const BasicSqpSettings<float> tol;
  const NlpKkt k = double_kkt(t->nlp, f);
  INFO("in double at the float point: stationarity " << k.stationarity << ", feasibility " << k.feasibility
                                                     << ", complementarity " << k.complementarity);
  CHECK(k.stationarity <= tol.stationarity_tol);
  CHECK(k.feasibility <= tol.feasibility_tol);
  CHECK(k.complementarity <= tol.complementarity_tol);
  return t;
}

}  // namespace float_check
