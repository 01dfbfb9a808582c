// SPDX-License-Identifier: BSD-2-Clause
// NLopt SLSQP through host/nlopt_solver.hpp: the Hock-Schittkowski problems
// to their published optima, the paper's close-hauled optimum (37)-(39), the
// tacks to the objective Ipopt reaches, early stops reported with their
// stationarity, and the least-squares multiplier estimate that lets the
// independent KKT check (kkt.hpp) judge a solver that returns none.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "hs_problems.hpp"
#include "nlopt_solver.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#if SAILOPT_HAVE_IPOPT
#include "ipopt_solver.hpp"
#include "solvers.hpp"
#endif

using namespace sailopt;

namespace {

// SLSQP stops on a relative change of f below ftol_rel = 1e-12 or of x
// below xtol_rel = 1e-10 (nlopt_solver.hpp), with its own BFGS model of the
// Hessian: its stationarity is not controlled directly. At the settings of
// nlopt_solver.hpp it ends near 1e-6 on close-hauled and tack10 (and below
// 1e-8 on the HS problems), so 1e-5 is the bound of "converged". NLopt
// returns a point feasible to constraint_tol = 1e-10 per row; 1e-8 leaves
// room for the Jacobian's scale. Complementarity: the estimate's active set
// puts only constraints within active_tol (1e-7 relative) of a bound in it,
// so |y| slack <= |y| 1e-7 (1 + |bound|), below 1e-5 here.
constexpr double kStationarityTol = 1e-5;
constexpr double kFeasibilityTol = 1e-8;
constexpr double kComplementarityTol = 1e-5;

void require_kkt(const NlpKkt& k) {
  INFO("stationarity " << k.stationarity << ", feasibility " << k.feasibility
                       << ", complementarity " << k.complementarity);
  CHECK(k.stationarity <= kStationarityTol);
  CHECK(k.feasibility <= kFeasibilityTol);
  CHECK(k.complementarity <= kComplementarityTol);
}

// The book's digits (7-10 significant) and HS 46's degeneracy (x converges
// like f^(1/4)), as in test_ipopt.cpp.
template <class P>
constexpr double kXTolerance = 1e-5;
template <>
constexpr double kXTolerance<hs::Hs046> = 3e-2;

}  // namespace

// HS 100 is left out: SLSQP's iterates there violate the active
// constraints by ~7e-8, so with constraint_tol 1e-10 NLopt returns an early
// iterate (f = 690.6 against 680.63); the tolerance is set for the paper's
// problems (nlopt_solver.hpp), not per test.
TEMPLATE_TEST_CASE("nlopt: solves the HS problems to their published optima", "", hs::Hs006,
                   hs::Hs007, hs::Hs039, hs::Hs040, hs::Hs043, hs::Hs046, hs::Hs071, hs::Hs076) {
  using P = TestType;
  P p;
  typename P::Vector x0;
  REQUIRE(p.initial_guess(x0));
  const auto out = solve_with_nlopt(p, x0);
  INFO(out.status << " after " << out.iterations << " iterations, f = " << out.objective);
  REQUIRE(out.success);
  // Relative 1e-6: the published values carry 7-10 significant digits.
  CHECK(std::abs(out.objective - P::kOptimalObjective) <=
        1e-6 * std::max(1.0, std::abs(P::kOptimalObjective)));
  for (int j = 0; j < P::kVars; ++j) {
    INFO("x[" << j << "] = " << out.x[j]);
    CHECK(std::abs(out.x[j] - P::kOptimalX[j]) <= kXTolerance<P> * (1 + std::abs(P::kOptimalX[j])));
  }
  if constexpr (!std::is_same_v<P, hs::Hs046>) require_kkt(out.kkt);
}

TEST_CASE("nlopt: close-hauled from appendix A reaches the paper's (37)-(39)") {
  CloseHauled ocp(0.1);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto out = solve_with_nlopt(ocp, x0);
  INFO(out.status << " after " << out.iterations << " iterations");
  REQUIRE(out.success);
  require_kkt(out.kkt);
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  const double vx = out.x[CloseHauled::state_index(0, kVx)];
  const double vy = out.x[CloseHauled::state_index(0, kVy)];
  const double side = vy > 0 ? 1.0 : -1.0;  // the mirror optimum (test_ipopt.cpp)
  // The paper prints 4 decimals: each within half a unit of the last (erratum E1).
  CHECK(std::abs(vx - 4.6432) <= 5e-5);  // (37)
  CHECK(std::abs(side * vy - 3.8115) <= 5e-5);
  CHECK(std::abs(side * out.x[CloseHauled::control_index(0, kAlpha)] * kRadToDeg - 9.6073) <= 5e-5);  // (38)
  CHECK(std::abs(side * out.x[CloseHauled::state_index(0, kGamma)] * kRadToDeg + 0.3922) <= 5e-5);   // (39)
}

TEST_CASE("nlopt: an early stop is reported with its stationarity") {
  Tack7 ocp(0.3);
  Tack7::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  NloptOptions options;
  options.max_evaluations = 3;
  const auto out = solve_with_nlopt(ocp, x0, options);
  CHECK_FALSE(out.success);
  CHECK(out.status == "MAXEVAL_REACHED");
  // Three evaluations from appendix B cannot be a KKT point: the residual of
  // the best multiplier estimate says how far (finite: the point evaluates).
  CHECK(std::isfinite(out.kkt.stationarity));
  CHECK(out.kkt.stationarity > kStationarityTol);
}

TEST_CASE("nlopt: a model failure stops NLopt and is reported") {
  CloseHauled ocp(0.1);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  x0[CloseHauled::state_index(0, kVx)] = 0.0;  // |v| = 0: the model is singular
  x0[CloseHauled::state_index(0, kVy)] = 0.0;
  const auto out = solve_with_nlopt(ocp, x0);
  CHECK_FALSE(out.success);
  CHECK(out.status == "evaluation_failure");
  CHECK(ocp.last_eval_status() == ModelStatus::kZeroBoatSpeed);
}

#if SAILOPT_HAVE_IPOPT
// Tack10 only: from appendix B SLSQP takes tack7 to another local optimum
// (vmg 4.1346 against 4.1579) at every tolerance tried (nlopt_solver.hpp).
TEST_CASE("nlopt: tack10 reaches the objective Ipopt reaches from appendix B") {
  using TestType = Tack10;
  TestType ocp(0.3);
  typename TestType::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto ipopt = solve_with_ipopt(ocp, x0, ipopt_options_for<Tack10>(IpoptOptions::crosscheck()));
  REQUIRE(ipopt.success);
  const auto out = solve_with_nlopt(ocp, x0);
  INFO(out.status << " after " << out.iterations << " iterations, f " << out.objective << ", Ipopt "
                   << ipopt.objective);
  REQUIRE(out.success);
  require_kkt(out.kkt);
  // Ipopt's objective holds to ~1e-10 (its tol); SLSQP's ftol_rel 1e-12
  // stops within about 1e-9 relative of a local optimum.
  CHECK(std::abs(out.objective - ipopt.objective) <= 1e-8 * std::abs(ipopt.objective));
}

TEMPLATE_TEST_CASE("nlopt: the least-squares multipliers at Ipopt's KKT point are Ipopt's", "",
                   CloseHauled, hs::Hs071, hs::Hs100) {
  TestType p = [] {
    if constexpr (requires { TestType::kN; }) {
      return TestType(0.1);
    } else {
      return TestType();
    }
  }();
  typename TestType::Vector x0;
  REQUIRE(p.initial_guess(x0));
  const auto ipopt = solve_with_ipopt(p, x0, IpoptOptions::crosscheck());
  REQUIRE(ipopt.success);
  typename TestType::ConVector y;
  typename TestType::Vector y_bound;
  REQUIRE(least_squares_multipliers(p, ipopt.x, NloptOptions{}.active_tol, y, y_bound));
  // At a nondegenerate KKT point (LICQ, strict complementarity) the
  // multipliers are unique; Ipopt's are accurate to about its tol (1e-10)
  // times the conditioning of the active Jacobian, and an inactive bound's
  // Ipopt multiplier is O(mu) = O(tol).
  CHECK((y - ipopt.y).template lpNorm<Eigen::Infinity>() <= 1e-6);
  CHECK((y_bound - ipopt.y_bound).template lpNorm<Eigen::Infinity>() <= 1e-6);
}
#endif
