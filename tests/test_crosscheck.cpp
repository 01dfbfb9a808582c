// SPDX-License-Identifier: BSD-2-Clause
// sailopt's SQP against Ipopt on the paper's problems: the same NLP, the same
// derivatives, two algorithms (host/solvers.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "paper_sqps.hpp"
#include "solvers.hpp"

using namespace sailopt;

namespace {
// |x_a - x_b|inf below this is "the same point" (the 1e-6).
constexpr double kSamePoint = 1e-6;

template <class Ocp>
void crosscheck(const Scenario& s) {
  Ocp ocp(s.dt);
  const auto start = paper_initial_guess(ocp);
  REQUIRE(start);
  const auto sqp = run_sqp<Ocp>(s, *start);
  const auto ipopt = run_ipopt<Ocp>(s, *start, false);
  // (c) from the paper's initial guess both succeed at KKT points.
  REQUIRE(sqp.report.solved);
  REQUIRE(ipopt.report.solved);
  for (const SolveReport* r : {&sqp.report, &ipopt.report}) {
    INFO(r->solver << ": " << r->kkt.stationarity << " " << r->kkt.feasibility << " " << r->kkt.complementarity);
    CHECK(r->kkt.stationarity <= 1e-8);
    CHECK(r->kkt.feasibility <= 1e-9);
    CHECK(r->kkt.complementarity <= 1e-9);
  }
  const double gap = (sqp.solution.x - ipopt.solution.x).template lpNorm<Eigen::Infinity>();
  const double objective_gap = std::abs(sqp.report.objective - ipopt.report.objective);
  if (gap > kSamePoint) {
    // Different points: say so. Both were checked as KKT points above.
    WARN(s.name << ": SQP and Ipopt end " << gap << " apart, objectives " << sqp.report.objective << " and "
                << ipopt.report.objective);
  }
  // On these problems both reach the same objective value (the tack7
  // minimiser is not isolated, so the points may differ).
  CHECK(objective_gap <= 1e-8 * std::abs(sqp.report.objective));
  // (a) Ipopt warm-started at the SQP's solution stays there.
  const auto ipopt_at_sqp = run_ipopt<Ocp>(s, sqp.solution, true);
  CHECK(ipopt_at_sqp.report.solved);
  CHECK((ipopt_at_sqp.solution.x - sqp.solution.x).template lpNorm<Eigen::Infinity>() <= kSamePoint);
  // (b) the SQP started at Ipopt's solution stays there.
  const auto sqp_at_ipopt = run_sqp<Ocp>(s, ipopt.solution);
  CHECK(sqp_at_ipopt.report.solved);
  CHECK((sqp_at_ipopt.solution.x - ipopt.solution.x).template lpNorm<Eigen::Infinity>() <= kSamePoint);
}
}  // namespace

TEST_CASE("crosscheck: close-hauled, SQP and Ipopt") { crosscheck<CloseHauled>(kCloseHauledScenario); }
TEST_CASE("crosscheck: tack7, SQP and Ipopt") { crosscheck<Tack7>(kTack7Scenario); }
TEST_CASE("crosscheck: tack10, SQP and Ipopt") { crosscheck<Tack10>(kTack10Scenario); }
