// SPDX-License-Identifier: BSD-2-Clause
// sailopt's SQP on Hock-Schittkowski problems (hs_problems.hpp), and the same
// problems by Ipopt: both at the published optimum. Among them infeasible
// starts (HS 14, 18, 21, 65: rows violated or the start outside the bounds)
// and degenerate problems (HS 26: singular Hessian at x*; HS 28: singular
// objective Hessian; HS 46: flat to sixth order).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "hs_problems.hpp"
#include "ipopt_solver.hpp"
#include "kkt.hpp"
#include "sailopt/core/sqp.hpp"

using namespace sailopt;

TEMPLATE_TEST_CASE("sqp: solves the HS problems to their published optima, as Ipopt does", "", hs::Hs006, hs::Hs007,
                   hs::Hs014, hs::Hs018, hs::Hs021, hs::Hs026, hs::Hs028, hs::Hs035,
                   hs::Hs039, hs::Hs040, hs::Hs043, hs::Hs046, hs::Hs065, hs::Hs071, hs::Hs076, hs::Hs100) {
  using P = TestType;
  P p;
  typename P::Vector x0;
  REQUIRE(p.initial_guess(x0));
  Sqp<P, DenseSubproblem<P>> sqp;
  const auto& r = sqp.solve(p, x0);
  INFO(to_string(r.status) << " after " << r.iterations << " iterations, f = " << r.objective);
  REQUIRE(r.status == SqpStatus::kSolved);
  // 1e-6 relative (absolute at f* = 0): the published optima carry 7-10
  // digits, and a KKT point at the SQP's tolerances is far closer than that.
  CHECK(std::abs(r.objective - P::kOptimalObjective) <= 1e-6 * std::max(1.0, std::abs(P::kOptimalObjective)));
  // The KKT residuals measured independently of the SQP (host kkt_residuals).
  const NlpKkt k = kkt_residuals(p, r.x, r.y, r.y_bound);
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
  // Ipopt on the same object, at the cross-check's settings (tol 1e-10, no
  // bound relaxation: its default relaxes active rows by 1e-8, which moves
  // f by |y| 1e-8, 1.6e-8 on HS 14): both at KKT tolerances 1e-8..1e-10 of
  // the same local optimum, so the objective values agree inside 1e-8 relative.
  const auto ipopt = solve_with_ipopt(p, x0, IpoptOptions::crosscheck());
  REQUIRE(ipopt.success);
  CHECK(std::abs(r.objective - ipopt.objective) <= 1e-8 * std::max(1.0, std::abs(r.objective)));
}
