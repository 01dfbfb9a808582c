// SPDX-License-Identifier: BSD-2-Clause
// The generic OCP layer: a bound the old sailboat-only condensing dropped
// (the probe of the OCP-layer issue), a second model with a fixed initial
// state, the condensed against the dense QP path, Ipopt as the referee.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>

#include "bounded_tack.hpp"
#include "paper_sqps.hpp"
#include "ipopt_solver.hpp"
#include "kkt.hpp"
#include "unicycle.hpp"
#include "sailopt/core/dense_subproblem.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

namespace {

using test::BoundedTack10;

template <class Nlp>
using DenseSqp = Sqp<Nlp, DenseSubproblem<Nlp>>;

// Independent KKT check on the dense derivatives (host/ipopt_solver.hpp).
template <class Nlp, class Result>
void check_kkt(Nlp& nlp, const Result& r) {
  const NlpKkt k = kkt_residuals(nlp, r.x, r.y, r.y_bound);
  INFO("stationarity " << k.stationarity << ", feasibility " << k.feasibility << ", complementarity "
                       << k.complementarity);
  // The SQP's termination tolerances (settings.hpp), re-measured.
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
}

// The condensed SQP, the dense SQP and Ipopt from the problem's guess. Both
// SQP paths solve the same QPs where the Hessian is convex; where it is not,
// each convexifies in its own space (sqp.hpp), so on a non-convex problem
// they may end at different local optima. So: both must reach verified KKT
// points; then each path, started at the other's point, must stay there
// (1e-8: the same KKT point in both QP paths); Ipopt, started at each path's
// point with its multipliers, must stay at its objective (1e-8 relative: an
// independent solver confirms each point); and Ipopt from the guess must reach
// the objective of one of the two paths.
template <class Nlp>
void crosscheck_paths(Nlp& nlp, typename Nlp::Vector& x_condensed) {
  typename Nlp::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  auto condensed = std::make_unique<Sqp<Nlp, CondensedSubproblem<Nlp>>>();
  auto dense = std::make_unique<DenseSqp<Nlp>>();
  const auto& rc = condensed->solve(nlp, x0);
  const auto& rd = dense->solve(nlp, x0);
  INFO("condensed: " << to_string(rc.status) << " in " << rc.iterations << " at " << rc.objective
                     << ", dense: " << to_string(rd.status) << " in " << rd.iterations << " at " << rd.objective);
  REQUIRE(rc.solved());
  REQUIRE(rd.solved());
  check_kkt(nlp, rc);
  check_kkt(nlp, rd);
  const IpoptOutcome<Nlp> ip = solve_with_ipopt(nlp, x0, IpoptOptions::crosscheck());  // tol 1e-10: a 1e-8 comparison
  REQUIRE(ip.success);
  INFO("ipopt: " << ip.iterations << " iterations at " << ip.objective << "; independent check "
                 << ip.kkt.stationarity << ", " << ip.kkt.feasibility << ", " << ip.kkt.complementarity);
  // Ipopt's own point passes the independent check, a fixed x_0 included
  // (Ipopt 3.11 gives fixed variables no multipliers: the adapter's are the
  // KKT ones); its tol 1e-10 keeps the unscaled residuals below 1e-8.
  CHECK(ip.kkt.stationarity <= 1e-8);
  CHECK(ip.kkt.feasibility <= 1e-8);
  CHECK(ip.kkt.complementarity <= 1e-8);
  const auto same_objective = [](double a, double b) { return std::abs(a - b) <= 1e-8 * std::abs(b); };
  CHECK((same_objective(ip.objective, rc.objective) || same_objective(ip.objective, rd.objective)));
  for (const auto* r : {&rc, &rd}) {
    const IpoptOutcome<Nlp> at = solve_with_ipopt(nlp, r->x, r->y, r->y_bound, IpoptOptions::crosscheck());
    REQUIRE(at.success);
    CHECK(same_objective(at.objective, r->objective));
  }
  const typename Nlp::Vector x_dense = rd.x;
  const auto& rc2 = condensed->solve(nlp, x_dense, rd.y, rd.y_bound);
  REQUIRE(rc2.solved());
  CHECK((rc2.x - x_dense).template lpNorm<Eigen::Infinity>() <= 1e-8);
  x_condensed = rc2.x;
  const auto& rd2 = dense->solve(nlp, rc.x, rc.y, rc.y_bound);
  REQUIRE(rd2.solved());
  CHECK((rd2.x - rc.x).template lpNorm<Eigen::Infinity>() <= 1e-8);
}

}  // namespace

TEST_CASE("ocp layer: tack10 with v_x <= 4.6 at every node reaches the bound in both QP paths") {
  ShootingNlp<BoundedTack10> nlp;
  REQUIRE(nlp.check() == OcpDataStatus::kOk);
  ShootingNlp<BoundedTack10>::Vector x;
  crosscheck_paths(nlp, x);
  double vx_max = -1.0;
  for (int i = 0; i <= 10; ++i) vx_max = std::max(vx_max, x[nlp.state_index(i, kVx)]);
  // The bound is active: the largest v_x sits on it (to the feasibility tolerance).
  CHECK(std::abs(vx_max - BoundedTack10::kVxMax) <= 1e-9);
}

TEST_CASE("ocp layer: unicycle with a fixed start, state bounds and an obstacle, against Ipopt") {
  ShootingNlp<unicycle::Problem> nlp;
  REQUIRE(nlp.check() == OcpDataStatus::kOk);
  ShootingNlp<unicycle::Problem>::Vector x;
  crosscheck_paths(nlp, x);
  using U = unicycle::Problem;
  // The fixed start holds exactly; the car ends near the target (the
  // terminal weight 100 leaves a gap of order effort / weight, < 0.1 m).
  CHECK(x.head<4>().cwiseAbs().maxCoeff() == 0.0);
  CHECK(std::hypot(x[nlp.state_index(U::kN, 0)] - U::kTargetX, x[nlp.state_index(U::kN, 1)] - U::kTargetY) <= 0.1);
  // The obstacle is respected at every node (path constraint, to the tolerance).
  for (int i = 0; i < U::kN; ++i) {
    const double dx = x[nlp.state_index(i, 0)] - U::kObstacleX, dy = x[nlp.state_index(i, 1)] - U::kObstacleY;
    CHECK(dx * dx + dy * dy >= U::kRadius * U::kRadius - 1e-9);
  }
}

TEST_CASE("ocp layer: a changed measured state x0 is used as the fixed start") {
  ShootingNlp<unicycle::Problem> nlp;
  nlp.data().x0 << 0.5, -0.5, 0.3, 0.2;
  ShootingNlp<unicycle::Problem>::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  auto sqp = std::make_unique<Sqp<ShootingNlp<unicycle::Problem>, CondensedSubproblem<ShootingNlp<unicycle::Problem>>>>();
  const auto& r = sqp->solve(nlp, x0);
  REQUIRE(r.solved());
  CHECK((r.x.head<4>() - nlp.data().x0).cwiseAbs().maxCoeff() == 0.0);
  check_kkt(nlp, r);
}

TEST_CASE("ocp layer: invalid data is refused before the solve") {
  ShootingNlp<unicycle::Problem> nlp;
  SECTION("dt") {
    nlp.data().dt = -0.1;
    CHECK(nlp.check() == OcpDataStatus::kBadStep);
  }
  SECTION("x0") {
    nlp.data().x0[2] = std::numeric_limits<double>::quiet_NaN();
    CHECK(nlp.check() == OcpDataStatus::kBadParameter);
  }
  SECTION("crossed bounds") {
    nlp.data().u_lower[3][0] = 2.0;
    CHECK(nlp.check() == OcpDataStatus::kBadBound);
  }
  SECTION("a bound on a state outside the mask") {
    nlp.data().x_upper[5][0] = 1.0;  // px is not in kBoundedStates
    CHECK(nlp.check() == OcpDataStatus::kUnmaskedBound);
  }
  ShootingNlp<unicycle::Problem>::Vector x0 = ShootingNlp<unicycle::Problem>::Vector::Zero();
  auto sqp = std::make_unique<Sqp<ShootingNlp<unicycle::Problem>, CondensedSubproblem<ShootingNlp<unicycle::Problem>>>>();
  CHECK(sqp->solve(nlp, x0).status == SqpStatus::kInvalidInput);
}

TEST_CASE("ocp layer: an evaluation failure carries the model's status") {
  CloseHauled nlp;
  CloseHauled::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  x0[CloseHauled::state_index(0, kVx)] = 0.0;
  x0[CloseHauled::state_index(0, kVy)] = 0.0;
  auto sqp = std::make_unique<OcpSqp<CloseHauled>>();
  const auto& r = sqp->solve(nlp, x0);
  CHECK(r.status == SqpStatus::kEvaluationFailure);
  CHECK(r.eval_status == ModelStatus::kZeroBoatSpeed);
}
