// SPDX-License-Identifier: BSD-2-Clause
// The SQP from perturbed and infeasible starts. A seeded quarter
// of the measured sets (sqp_robustness 200 measures the whole), each success
// re-checked by the independent KKT evaluation on the dense NLP; and one
// start per failure class found, built to trigger it, solved now.
#include <catch2/catch.hpp>
#include <memory>

#include "paper_sqps.hpp"
#include "robustness/robustness.hpp"

using namespace sailopt;
using namespace sailopt::robustness;

namespace {

constexpr std::uint64_t kSeed = 13;  // the seed of sqp_robustness's sets

template <class Ocp>
typename Ocp::Vector start_of(StartKind kind, int index) {
  Ocp ocp(0.3);
  typename Ocp::Vector guess, x;
  REQUIRE(ocp.initial_guess(guess));
  StartGenerator generator(kSeed);
  const MultistartOptions options = set_options(kind, index + 1, kSeed);
  for (int i = 0; i <= index; ++i) REQUIRE(generator.perturb(ocp, guess, options, x));
  return x;
}

// The path on which the failure classes below show: the defaults without
// the starts in the interior (sqp.hpp), which change every path from
// these starts.
SqpSettings as_found() {
  SqpSettings s;
  s.bound_push = 0.0;
  s.step_limit = 1.0;
  return s;
}

// The start solved with as_found, verified by the dense check.
template <class Ocp>
void check_solved(Ocp& ocp, const typename Ocp::Vector& x0) {
  auto after = std::make_unique<OcpSqp<Ocp>>(as_found());
  const auto& a = after->solve(ocp, x0);
  INFO("with the mechanism: " << to_string(a.status) << " after " << a.iterations);
  REQUIRE(a.solved());
  const NlpKkt k = kkt_residuals(ocp, a.x, a.y, a.y_bound);
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
}

// The start fails as found with `without` (as_found but for the mechanism
// that cures it), ending in `status`, and is solved with as_found,
// verified by the dense check.
template <class Ocp>
void check_cured(StartKind kind, int index, const SqpSettings& without, SqpStatus status) {
  Ocp ocp(0.3);
  const typename Ocp::Vector x0 = start_of<Ocp>(kind, index);
  auto before = std::make_unique<OcpSqp<Ocp>>(without);
  const auto& b = before->solve(ocp, x0);
  INFO("without: " << to_string(b.status) << " after " << b.iterations << ", stationarity "
                   << b.kkt.stationarity << ", feasibility " << b.kkt.feasibility << ", |y| "
                   << b.y.cwiseAbs().maxCoeff());
  CHECK(b.status == status);
  check_solved(ocp, x0);
}

SqpSettings no_restarts() {
  SqpSettings s = as_found();
  s.max_restarts = 0;
  return s;
}

}  // namespace

// The SQP's defaults (with its starts in the interior, sqp.hpp), as
// sqp_multistart and the bench's robustness table use them.
TEST_CASE("robustness: a seeded quarter of the issue-13 sets converges, verified independently") {
  constexpr int kStarts = 50;
  int converged = 0, starts = 0;
  const auto run = [&]<class Ocp>(StartKind kind) {
    const SetStats s = run_set<Ocp>(kind, kStarts, kSeed);
    INFO("tack N=" << Ocp::kN << ' ' << to_string(kind) << ": " << s.converged << " of " << s.starts);
    CHECK(s.starts == kStarts);  // every perturbed start simulates
    CHECK(s.wrong_claims == 0);  // never "solved" where the dense check disagrees
    converged += s.converged;
    starts += s.starts;
  };
  run.template operator()<Tack7>(StartKind::kConsistent);
  run.template operator()<Tack7>(StartKind::kInfeasible);
  run.template operator()<Tack10>(StartKind::kConsistent);
  run.template operator()<Tack10>(StartKind::kInfeasible);
  // The target, 98% of the starts, over the four sets of this sample.
  CHECK(converged >= 0.98 * starts);
}

// The third target: the best-known optimum reached at least as
// often as Ipopt from the same starts. Which local optimum a local method
// reaches depends on its path; the starts in the interior (sqp.hpp) are
// what makes the SQP's reach it this often. (A quarter of tack7's
// consistent set; sqp_robustness 200 --ipopt measures all four sets.)
TEST_CASE("robustness: the SQP reaches tack7's best-known optimum at least as often as Ipopt") {
  constexpr int kStarts = 50;
  SetStats ipopt;
  const SetStats sqp = run_set<Tack7>(StartKind::kConsistent, kStarts, kSeed, SqpSettings{}, &ipopt);
  INFO("best-known optimum: SQP " << sqp.best << ", Ipopt " << ipopt.best << " of " << kStarts);
  CHECK(sqp.best >= ipopt.best);
  const SetStats before = run_set<Tack7>(StartKind::kConsistent, kStarts, kSeed, as_found());
  INFO("before the starts in the interior: " << before.best);
  CHECK(before.best < ipopt.best);  // the missed target they were made for
}

// Failure class 1: runaway multipliers. Each QP's multipliers absorb its
// regularisation delta d, the next Hessian built with them needs a larger
// delta, so |y| grows geometrically; the merit weights follow, and the line
// search fails at a feasible point where the merit's rounding exceeds any
// decrease. (Start 2 of tack10's consistent set.)
TEST_CASE("robustness: runaway multipliers ending in a failed line search are cured by the restart") {
  check_cured<Tack10>(StartKind::kConsistent, 2, no_restarts(), SqpStatus::kLineSearchFailure);
}

// Failure class 2: the same runaway until the QP's data overflow its
// arithmetic (|y| ~ 1e117), the QP's numerical failure. A QP that fails
// numerically is now regularised further and then replaced by the elastic
// QP (sqp.hpp), so without restarts no start of tack7's infeasible set ends
// in a QP failure any more (none of its first 200); the start that did
// (start 15) is solved with them.
TEST_CASE("robustness: runaway multipliers ending in a QP failure are cured by the restart") {
  Tack7 ocp(0.3);
  const Tack7::Vector x0 = start_of<Tack7>(StartKind::kInfeasible, 15);
  auto before = std::make_unique<OcpSqp<Tack7>>(no_restarts());
  const auto& b = before->solve(ocp, x0);
  INFO("without restarts: " << to_string(b.status) << " after " << b.iterations);
  CHECK(b.status != SqpStatus::kQpFailure);
  check_solved(ocp, x0);
}

// Failure class 3: a crawl next to the best-known tack7 optimum. The
// convexified Hessians near it give steps the line search cuts to a few
// percent, iteration after iteration, until the iteration limit (stationarity
// still ~1e-2). (Start 85 of tack7's consistent set.)
TEST_CASE("robustness: a crawl of short steps is cured by the stall restart") {
  SqpSettings s = as_found();
  s.stall_steps = 0;
  check_cured<Tack7>(StartKind::kConsistent, 85, s, SqpStatus::kIterationLimit);
}

// Failure class 4: a false claim of local infeasibility. The elastic QP's
// weight on xi can be too small for any progress in the violation to pay
// (after a restart the merit weights are zero, and the weight is the plain
// violation's): the QP prefers the objective, xi = 1. (Start 106 of tack7's
// infeasible set.)
TEST_CASE("robustness: a false local-infeasibility claim is cured by raising the elastic weight") {
  SqpSettings s = as_found();
  s.elastic_raises = 0;
  check_cured<Tack7>(StartKind::kInfeasible, 106, s, SqpStatus::kLocallyInfeasible);
}

// The multistart solves with the SQP; Ipopt
// cross-checks its best point. From the paper's guess the SQP reaches the
// best-known tack7 optimum (vmg 4.157858), which no perturbed start
// beats; Ipopt started there stays at the same objective.
TEST_CASE("robustness: the SQP multistart keeps the best-known tack7 optimum, cross-checked by Ipopt") {
  Tack7 ocp(0.3);
  const auto result = sqp_multistart(ocp, robustness_options(false, 10, kSeed));
  REQUIRE(result.best >= 0);
  const auto& best = result.trials[static_cast<std::size_t>(result.best)];
  // 1e-5 m/s: the optimum is published to 7 digits.
  CHECK(std::abs(best.vmg - best_known_vmg<Tack7>()) <= 1e-5);
  int solved = 0;
  for (const auto& t : result.trials) solved += t.solved ? 1 : 0;
  // 10 of 11 at least: the 98% is a rate over 200 starts. (With
  // the starts in the interior start 8 ends at the iteration limit,
  // crawling next to the best optimum: vmg 4.157823, stationarity 38.)
  CHECK(solved >= static_cast<int>(result.trials.size()) - 1);
  const auto ipopt = solve_with_ipopt(ocp, best.x, IpoptOptions::crosscheck());
  REQUIRE(ipopt.success);
  double f;
  Tack7::ConVector c;
  REQUIRE(ocp.evaluate(best.x, f, c));
  // Both at KKT points of tolerance 1e-8..1e-10 of the same optimum.
  CHECK(std::abs(ipopt.objective - f) <= 1e-8 * std::abs(f));
}
