// SPDX-License-Identifier: BSD-2-Clause
// The SQP on the paper's problems, on small NLPs built to reach each failure
// status, and without the heap.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "paper_sqps.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The solver objects are large (fixed-size workspace), so tests keep them on
// the heap, outside the solve.
template <class Ocp>
std::unique_ptr<OcpSqp<Ocp>> make_sqp(const SqpSettings& s = {}) {
  return std::make_unique<OcpSqp<Ocp>>(s);
}

// KKT conditions checked from the dense derivatives of ocp.hpp, independently
// of the condensed subproblem the SQP used: returns the residuals.
template <class Ocp>
KktResiduals dense_kkt(Ocp& ocp, const typename OcpSqp<Ocp>::Result& r) {
  typename Ocp::Vector grad, xl, xu;
  typename Ocp::Jacobian jac;
  typename Ocp::ConVector c;
  double f;
  REQUIRE(ocp.evaluate(r.x, f, c));
  REQUIRE(ocp.gradients(r.x, grad, jac));
  ocp.bounds(xl, xu);
  KktResiduals k;
  k.stationarity = (grad + jac.transpose() * r.y + r.y_bound).template lpNorm<Eigen::Infinity>();
  k.feasibility = c.template lpNorm<Eigen::Infinity>();
  k.complementarity = 0.0;
  for (int i = 0; i < Ocp::kVars; ++i) {
    k.feasibility = std::max({k.feasibility, xl[i] - r.x[i], r.x[i] - xu[i]});
    const double yb = r.y_bound[i];
    if (yb < 0) k.complementarity = std::max(k.complementarity, -yb * (r.x[i] - xl[i]));
    if (yb > 0) k.complementarity = std::max(k.complementarity, yb * (xu[i] - r.x[i]));
  }
  return k;
}

// Iterations from the paper's guesses: the budget the far-start path keeps.
template <class Ocp>
constexpr int kRound2Iterations = Ocp::kN == 1 ? 14 : Ocp::kN == 7 ? 14 : 13;

template <class Ocp>
void check_verified_kkt_point(const Scenario& s) {
  Ocp ocp(s.dt);
  typename Ocp::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  auto sqp = make_sqp<Ocp>();
  const auto& r = sqp->solve(ocp, x0);
  INFO(s.name << ": " << to_string(r.status) << " after " << r.iterations << " iterations, vmg "
               << vmg(ocp, r.x) << " (paper " << s.paper_vmg << ")");
  REQUIRE(r.status == SqpStatus::kSolved);
  // The termination tolerances of the issue: 1e-8, 1e-9, 1e-9 (unscaled).
  const KktResiduals k = dense_kkt(ocp, r);
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
  // The targets: fewer iterations than fmincon's in the paper, and issue
  // 13's budget for the globalisation: round 2's 14 / 14 / 13 plus 2.
  CHECK(r.iterations < s.paper_iterations);
  CHECK(r.iterations <= kRound2Iterations<Ocp> + 2);
}

// min x0^2 + x1^2 subject to x0 + x1 = rhs, 0 <= x <= upper: optimum (0.5, 0.5)
// for rhs = 1.
// Variants break one thing each to reach one status.
struct SmallNlp {
  static constexpr int kVars = 2, kEq = 1, kIneq = 0;
  using Vector = Eigen::Vector2d;
  using ConVector = Eigen::Matrix<double, 1, 1>;
  using IneqVector = Eigen::Matrix<double, 0, 1>;
  using Jacobian = Eigen::Matrix<double, 1, 2>;
  using Hessian = Eigen::Matrix2d;
  using EvalStatus = EvalOk;
  EvalStatus last_eval_status() const { return EvalStatus::kOk; }
  double rhs = 1.0;               // equality right-hand side
  double upper = 10.0;            // bound on both variables
  bool nan_jacobian = false;      // derivatives poisoned
  bool evaluable_only_at_start = false;
  Vector start{3.0, 4.0};  // inside the SQP's default bound_push (0.25 widths: [2.5, 7.5]), so used as is

  void bounds(Vector& l, Vector& u) const {
    l.setZero();
    u.setConstant(upper);
  }
  void inequality_bounds(IneqVector&, IneqVector&) const {}
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    if (evaluable_only_at_start && x != start) return false;
    f = x.squaredNorm();
    c[0] = x[0] + x[1] - rhs;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g = 2 * x;
    j << 1.0, nan_jacobian ? kNan : 1.0;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double obj_factor, const ConVector&, Hessian& h) const {
    h = 2 * obj_factor * Hessian::Identity();
    return true;
  }
};
using SmallSqp = Sqp<SmallNlp, DenseSubproblem<SmallNlp>>;

}  // namespace

TEST_CASE("sqp: close-hauled reproduces the paper's (37)-(39)") {
  CloseHauled ocp(kCloseHauledScenario.dt);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  auto sqp = make_sqp<CloseHauled>();
  const auto& r = sqp->solve(ocp, x0);
  REQUIRE(r.status == SqpStatus::kSolved);
  // The paper prints 4 decimals: each value within 5e-5 of the printed one.
  const double rad_to_deg = 180.0 / std::numbers::pi;
  CHECK(std::abs(r.x[CloseHauled::state_index(1, kVx)] - 4.6432) <= 5e-5);  // (37)
  CHECK(std::abs(r.x[CloseHauled::state_index(1, kVy)] - 3.8115) <= 5e-5);
  CHECK(std::abs(r.x[CloseHauled::control_index(0, kAlpha)] * rad_to_deg - 9.6073) <= 5e-5);  // (38)
  CHECK(std::abs(r.x[CloseHauled::state_index(0, kGamma)] * rad_to_deg - (-0.3922)) <= 5e-5);  // (39)
  // "its rate of change is, as expected, zero" (section IV-D)
  CHECK(std::abs(r.x[CloseHauled::control_index(0, kOmega)]) <= 1e-9);
  check_verified_kkt_point<CloseHauled>(kCloseHauledScenario);
}

TEST_CASE("sqp: tack7 ends at a verified KKT point") { check_verified_kkt_point<Tack7>(kTack7Scenario); }
TEST_CASE("sqp: tack10 ends at a verified KKT point") { check_verified_kkt_point<Tack10>(kTack10Scenario); }

TEST_CASE("sqp: BFGS solves the close-hauled problem too") {
  SqpSettings s;
  s.hessian = HessianMode::kBfgs;
  CloseHauled ocp(kCloseHauledScenario.dt);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  auto sqp = make_sqp<CloseHauled>(s);
  const auto& r = sqp->solve(ocp, x0);
  REQUIRE(r.status == SqpStatus::kSolved);
  CHECK(std::abs(r.x[CloseHauled::state_index(1, kVx)] - 4.6432) <= 5e-5);
}

TEST_CASE("sqp: a small dense NLP is solved") {
  SmallNlp nlp;
  SmallSqp sqp;
  const auto& r = sqp.solve(nlp, nlp.start);
  REQUIRE(r.status == SqpStatus::kSolved);
  // Convex QP: exact Newton directions (the first steps limited), then the check.
  CHECK((r.x - Eigen::Vector2d(0.5, 0.5)).norm() <= 1e-12);
  CHECK(std::abs(r.y[0] + 1.0) <= 1e-12);  // grad f = -y grad c: 2 * 0.5 = -y
}

// sqp.hpp, "Starts in the interior": on SmallNlp (bounds [0, 10], width
// 10) bound_push 0.2 moves a start 0.2 * 10 = 2 inside its bounds and
// step_limit 0.2 caps the first step at 0.2 * 10 = 2 per variable, in the
// QP's direction; step_limit_growth 1.5 widens the cap of the next to 3.
TEST_CASE("sqp: a start on its bounds is pushed inside them, and the steps are limited") {
  SmallNlp nlp;
  const Eigen::Vector2d on_bounds(0.0, 10.0);
  SqpSettings s;
  s.bound_push = 0.2;
  s.step_limit = 0.2;
  s.step_limit_growth = 1.5;
  s.max_iterations = 0;  // returns the start as the SQP uses it
  SmallSqp sqp(s);
  CHECK((sqp.solve(nlp, on_bounds).x - Eigen::Vector2d(2.0, 8.0)).norm() <= 1e-15);
  // From (2, 8) the QP's step to the optimum (0.5, 0.5) is (-1.5, -7.5):
  // cut to t = 2 / 7.5, so one iteration ends at (1.6, 6).
  s.max_iterations = 1;
  sqp.set_settings(s);
  CHECK((sqp.solve(nlp, on_bounds).x - Eigen::Vector2d(1.6, 6.0)).norm() <= 1e-12);
  // From (1.6, 6) the step (-1.1, -5.5) is cut to 3 / 5.5: (1, 3).
  s.max_iterations = 2;
  sqp.set_settings(s);
  CHECK((sqp.solve(nlp, on_bounds).x - Eigen::Vector2d(1.0, 3.0)).norm() <= 1e-12);
  // Without the limit that step is the exact Newton step of this convex QP.
  s.step_limit = 1.0;
  sqp.set_settings(s);
  CHECK((sqp.solve(nlp, on_bounds).x - Eigen::Vector2d(0.5, 0.5)).norm() <= 1e-12);
  // Neither changes the solution.
  s.step_limit = 0.2;
  s.max_iterations = SqpSettings{}.max_iterations;
  sqp.set_settings(s);
  const auto& r = sqp.solve(nlp, on_bounds);
  REQUIRE(r.status == SqpStatus::kSolved);
  CHECK((r.x - Eigen::Vector2d(0.5, 0.5)).norm() <= 1e-12);
}

TEST_CASE("sqp: every failure status is reached on a problem built for it") {
  SECTION("iteration limit: tack10 with one iteration allowed") {
    SqpSettings s;
    s.max_iterations = 1;
    Tack10 ocp(0.3);
    Tack10::Vector x0;
    REQUIRE(ocp.initial_guess(x0));
    auto sqp = make_sqp<Tack10>(s);
    const auto& r = sqp->solve(ocp, x0);
    CHECK(r.status == SqpStatus::kIterationLimit);
    CHECK(r.iterations == 1);
  }
  SECTION("invalid input: NaN in the initial guess, or crossed bounds") {
    SmallNlp nlp;
    SmallSqp sqp;
    CHECK(sqp.solve(nlp, Eigen::Vector2d(kNan, 1.0)).status == SqpStatus::kInvalidInput);
    nlp.upper = -1.0;
    CHECK(sqp.solve(nlp, nlp.start).status == SqpStatus::kInvalidInput);
  }
  SECTION("evaluation failure: the boat at rest, where (12) and (19) are undefined") {
    CloseHauled ocp(0.1);
    CloseHauled::Vector x0 = CloseHauled::Vector::Zero();
    auto sqp = make_sqp<CloseHauled>();
    CHECK(sqp->solve(ocp, x0).status == SqpStatus::kEvaluationFailure);
    CHECK(ocp.last_eval_status() == ModelStatus::kZeroBoatSpeed);
  }
  SECTION("locally infeasible: x0 + x1 = 30 with x <= 10") {
    SmallNlp nlp;
    nlp.rhs = 30.0;
    SmallSqp sqp;
    CHECK(sqp.solve(nlp, nlp.start).status == SqpStatus::kLocallyInfeasible);
  }
  SECTION("line-search failure: the functions cannot be evaluated away from the start") {
    SmallNlp nlp;
    nlp.evaluable_only_at_start = true;
    SmallSqp sqp;
    CHECK(sqp.solve(nlp, nlp.start).status == SqpStatus::kLineSearchFailure);
  }
  SECTION("QP failure: a NaN in the constraint Jacobian") {
    SmallNlp nlp;
    nlp.nan_jacobian = true;
    SmallSqp sqp;
    CHECK(sqp.solve(nlp, nlp.start).status == SqpStatus::kQpFailure);
  }
}

// The convexity of each QP's Hessian is tested by the QP's own
// Cholesky factorisation, before any working-set work (a failed test is
// not a QP solve), so a QP is solved once per subproblem: at
// most one per iteration, one more per second-order correction (each
// iteration tries at most one), and one more for an elastic QP (none here:
// the paper's guess is consistent, every linearisation feasible).
TEST_CASE("sqp: the paper's tack10 takes one QP per subproblem, none thrown away") {
  Tack10 ocp(0.3);
  Tack10::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  auto sqp = make_sqp<Tack10>();
  const auto& r = sqp->solve(ocp, x0);
  REQUIRE(r.status == SqpStatus::kSolved);
  INFO(r.qp_solves << " QP solves, " << r.factorisations << " factorisations, " << r.iterations << " iterations");
  CHECK(r.qp_solves <= 2 * r.iterations);
}

// A solver object reused for another start (the multistart, a C API
// handle) answers exactly as a fresh one: the same status, iterations,
// factorisations, QP solves and QP iterations, and the objective to the
// bit. Nothing of the earlier solve carries over, the far-start probe's QP
// included: an earlier solve's regularisation or working set (whose rows
// the convexification augments) changed the probe's factorisations on
// every start. Starts: the paper's controls moved by up to +-0.2 (rad/s,
// rad), clamped to their bounds, the states simulated.
TEST_CASE("sqp: a reused solver gives a fresh one's result to the bit") {
  Tack10 ocp(0.3);
  Tack10::Vector guess;
  REQUIRE(ocp.initial_guess(guess));
  std::uint64_t state = 12345;
  const auto uniform = [&state] {  // xorshift64: any fixed sequence will do
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  const auto start = [&] {
    Tack10::Vector x = guess;
    for (int i = 0; i < Tack10::kN; ++i) {
      for (int k = 0; k < Tack10::kNu; ++k) x[Tack10::control_index(i, k)] += 0.2 * uniform();
      Tack10::control(x, i) = Tack10::control(x, i).cwiseMax(ocp.data().u_lower[i]).cwiseMin(ocp.data().u_upper[i]);
    }
    REQUIRE(ocp.simulate(x));
    return x;
  };
  auto reused = make_sqp<Tack10>();
  for (int trial = 0; trial < 8; ++trial) {
    const Tack10::Vector first = start(), second = start();
    (void)reused->solve(ocp, first);
    const auto& r = reused->solve(ocp, second);
    const SqpStatus status = r.status;
    const int counts[4] = {r.iterations, r.factorisations, r.qp_solves, r.qp_iterations};
    const double objective = r.objective;
    auto fresh = make_sqp<Tack10>();
    const auto& f = fresh->solve(ocp, second);
    INFO("trial " << trial);
    CHECK(status == f.status);
    CHECK(counts[0] == f.iterations);
    CHECK(counts[1] == f.factorisations);
    CHECK(counts[2] == f.qp_solves);
    CHECK(counts[3] == f.qp_iterations);
    CHECK((objective == f.objective || (std::isnan(objective) && std::isnan(f.objective))));
  }
}

TEST_CASE("sqp: a full tack10 solve does not touch the heap") {
  // Positive control of the check itself: "qp: positive control, the Eigen
  // malloc hook aborts" (test_qp.cpp).
  Tack10 ocp(0.3);
  Tack10::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  auto sqp = make_sqp<Tack10>();
  Eigen::internal::set_is_malloc_allowed(false);
  const SqpStatus status = sqp->solve(ocp, x0).status;
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(status == SqpStatus::kSolved);
}

// regularisation_growth <= 1 or backtrack = 1 would make the
// convexification loop or the line search run forever: refused at the API boundary, naming the field; and every loop
// has a bound of its own even with valid settings.
TEST_CASE("sqp: settings out of range are refused by name, and every loop is bounded") {
  Tack10 ocp(0.3);
  Tack10::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto refused = [&](SqpSettings s) {
    auto sqp = make_sqp<Tack10>(s);
    const auto& r = sqp->solve(ocp, x0);
    CHECK(r.status == SqpStatus::kInvalidInput);
    return r.invalid_input;
  };
  struct Case {
    void (*spoil)(SqpSettings&);
    InputError field;
  };
  const Case cases[] = {
      {[](SqpSettings& s) { s.regularisation_growth = 1.0; }, InputError::kRegularisationGrowth},
      {[](SqpSettings& s) { s.backtrack = 1.0; }, InputError::kBacktrack},
      {[](SqpSettings& s) { s.feasibility_tol = kNan; }, InputError::kFeasibilityTol},
      {[](SqpSettings& s) { s.max_iterations = -1; }, InputError::kMaxIterations},
      // A NaN QP feasibility_tol would let any violation count as "optimal"
      {[](SqpSettings& s) { s.qp.feasibility_tol = kNan; }, InputError::kQpFeasibilityTol},
      {[](SqpSettings& s) { s.qp.dependency_tol = -1.0; }, InputError::kQpDependencyTol},
      {[](SqpSettings& s) { s.max_restarts = -1; }, InputError::kMaxRestarts},
      {[](SqpSettings& s) { s.multiplier_max = kNan; }, InputError::kMultiplierMax},
      {[](SqpSettings& s) { s.convexity_pivot_tol = 1.0; }, InputError::kConvexityPivotTol},
      {[](SqpSettings& s) { s.stall_step = 0.0; }, InputError::kStallStep},
      {[](SqpSettings& s) { s.elastic_raises = 21; }, InputError::kElasticRaises},
      // a push of half the width would cross the bounds' midpoint
      {[](SqpSettings& s) { s.bound_push = 0.5; }, InputError::kBoundPush},
      {[](SqpSettings& s) { s.bound_push = kNan; }, InputError::kBoundPush},
      {[](SqpSettings& s) { s.step_limit = 0.0; }, InputError::kStepLimit},
      {[](SqpSettings& s) { s.step_limit = 1.5; }, InputError::kStepLimit},
      // a growth below 1 would narrow the limit to nothing
      {[](SqpSettings& s) { s.step_limit_growth = 0.5; }, InputError::kStepLimitGrowth},
      {[](SqpSettings& s) { s.step_limit_growth = kNan; }, InputError::kStepLimitGrowth},
  };
  for (const Case& c : cases) {
    INFO("expected " << to_string(c.field));
    SqpSettings bad;
    c.spoil(bad);
    CHECK(refused(bad) == c.field);
  }
  SqpSettings s;
  // One convexification attempt and one trial step: the solve returns (the
  // status depends on the problem; returning at all is the point).
  s.max_convexify_attempts = 1;
  s.max_step_trials = 1;
  auto sqp = make_sqp<Tack10>(s);
  const auto& r = sqp->solve(ocp, x0);
  CHECK(r.iterations <= s.max_iterations);
  CHECK(r.invalid_input == InputError::kNone);
}
