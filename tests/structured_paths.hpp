// SPDX-License-Identifier: BSD-2-Clause
// The two QP paths side by side (ocp/condensing.hpp, ocp/structured_subproblem.hpp):
// one QP's step, and the SQP from the same start, on both; the condensed
// path the reference, the dense-derivative KKT check of host/kkt.hpp the referee.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "kkt.hpp"
#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/structured_subproblem.hpp"

namespace sailopt::test {

template <class Nlp>
using CondensedSqp = Sqp<Nlp, CondensedSubproblem<Nlp>>;
template <class Nlp>
using StructuredSqp = Sqp<Nlp, StructuredSubproblem<Nlp>>;

template <class V>
double gap(const V& a, const V& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

// One QP at x (the NLP's guess point, multipliers y): both subproblems
// assembled and solved; the full-space steps and multipliers compared.
// 1e-7: both QPs are certified to 1e-9 relative residuals, and the step's
// sensitivity to them is of order cond(KKT) ~ 1e1..1e2 here (the elastic
// QP's, with its xi column on every row, the largest: 5e-8 measured).
template <class Nlp>
void same_qp_step(Nlp& nlp, const typename Nlp::Vector& x, const typename Nlp::ConVector& y, double elastic) {
  using Cond = CondensedSubproblem<Nlp>;
  using Struct = StructuredSubproblem<Nlp>;
  auto cond = std::make_unique<Cond>();
  auto structured = std::make_unique<Struct>();
  auto cqp = std::make_unique<typename Cond::QpData>();
  auto sqp = std::make_unique<typename Struct::QpData>();
  typename Nlp::Vector xl, xu;
  nlp.bounds(xl, xu);
  double f;
  typename Nlp::ConVector c;
  REQUIRE(nlp.evaluate(x, f, c));
  REQUIRE(cond->linearise(nlp, x, y, HessianMode::kExact));
  REQUIRE(structured->linearise(nlp, x, y, HessianMode::kExact));
  REQUIRE(cond->convexify_blocks(1e-3, 1e-6));  // both QPs positive definite
  REQUIRE(structured->convexify_blocks(1e-3, 1e-6));
  cond->assemble(nlp, x, c, xl, xu, elastic, *cqp);
  structured->assemble(nlp, x, c, xl, xu, elastic, *sqp);
  auto dense_solver = std::make_unique<typename Cond::Qp>();
  auto riccati = std::make_unique<typename Struct::Qp>();
  QpSettings qs;
  qs.definite_only = true;
  const auto& rc = dense_solver->solve(*cqp, qs);
  REQUIRE(rc.status == QpStatus::kOptimal);
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  const auto& rs = riccati->solve(*sqp, qs);
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  INFO("riccati: " << to_string(rs.status) << " after " << rs.iterations << " iterations, kkt " << rs.kkt.stationarity
                    << " " << rs.kkt.feasibility << " " << rs.kkt.complementarity);
  REQUIRE(rs.status == QpStatus::kOptimal);
  typename Nlp::Vector dc, ds, ybc, ybs;
  typename Nlp::ConVector yc, ys;
  double xic, xis;
  cond->recover(c, rc, dc, yc, ybc, xic);
  structured->recover(c, rs, ds, ys, ybs, xis);
  CHECK(gap(ds, dc) <= 1e-7);
  CHECK(gap(ys, yc) <= 1e-7);
  CHECK(gap(ybs, ybc) <= 1e-7);
  CHECK(std::abs(xis - xic) <= 1e-7);
}

// Both SQPs from the nlp's guess; both solved, at the same point (1e-8,
// the SQP's tolerances 1e-8 / 1e-9 at a nondegenerate optimum), and the
// structured one passes the dense-derivative KKT check.
// compare_multipliers: false where the active constraints are dependent
// (the unicycle stops at v = 0 against its speed bound and a braking
// bound), so the multipliers are not unique; the KKT check judges them.
// Returns the structured path's point.
template <class Nlp>
typename Nlp::Vector same_kkt_point(Nlp& nlp, bool compare_multipliers = true) {
  typename Nlp::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  auto dense = std::make_unique<CondensedSqp<Nlp>>();
  auto structured = std::make_unique<StructuredSqp<Nlp>>();
  const auto& rc = dense->solve(nlp, x0);
  INFO("condensed: " << to_string(rc.status) << " after " << rc.iterations);
  REQUIRE(rc.solved());
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  const auto& rs = structured->solve(nlp, x0);
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  INFO("condensed: " << rc.iterations << " iterations, structured: " << to_string(rs.status) << " after "
                     << rs.iterations);
  REQUIRE(rs.solved());
  CHECK(gap(rs.x, rc.x) <= 1e-8);
  if (compare_multipliers) CHECK(gap(rs.y, rc.y) <= 1e-6);  // multipliers: the dual tolerance over the constraints' conditioning
  CHECK(std::abs(rs.objective - rc.objective) <= 1e-8 * (1.0 + std::abs(rc.objective)));
  const NlpKkt k = kkt_residuals(nlp, rs.x, rs.y, rs.y_bound);
  CHECK(k.stationarity <= 1e-7);
  CHECK(k.feasibility <= 1e-8);
  CHECK(k.complementarity <= 1e-8);
  return rs.x;
}

}  // namespace sailopt::test
