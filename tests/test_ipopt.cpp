// SPDX-License-Identifier: BSD-2-Clause
// Ipopt through the dense-NLP adapter (host/ipopt_solver.hpp): the
// Hock-Schittkowski problems to their published optima, the paper's
// close-hauled optimum (37)-(39), KKT points of the tack problems, warm
// starts, failures, and the multistart (host/multistart.hpp).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "hs_problems.hpp"
#include "ipopt_solver.hpp"
#include "multistart.hpp"
#include "solvers.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

namespace {

// The cross-check's settings (IpoptOptions::crosscheck()): these tests
// compare KKT points digit by digit.
const IpoptOptions kTight = IpoptOptions::crosscheck();

// Ipopt stops when its scaled KKT error is below tol = 1e-10: the residuals
// divided by s_d >= 1 (the mean multiplier size over 100; Waechter & Biegler
// 2006, eq. 5) and by its gradient-based problem scaling. Multipliers and
// gradients here are at most O(100), so the unscaled residuals stay below 1e-8.
constexpr double kKktTol = 1e-8;

void require_kkt(const NlpKkt& k) {
  INFO("stationarity " << k.stationarity << ", feasibility " << k.feasibility
                       << ", complementarity " << k.complementarity);
  CHECK(k.stationarity <= kKktTol);
  CHECK(k.feasibility <= kKktTol);
  CHECK(k.complementarity <= kKktTol);
}

// How far Ipopt's x may be from the published x*: the book prints 7 or 8
// significant digits (rounding <= 5e-7 relative), and the solve error of a
// nondegenerate problem is O(tol). HS 46 is degenerate (f ~ |x - x*|^4 on
// the constraints), so there x converges only like f^(1/4).
template <class P>
constexpr double kXTolerance = 1e-6;
template <>
constexpr double kXTolerance<hs::Hs046> = 1e-2;

}  // namespace

TEMPLATE_TEST_CASE("ipopt: HS problems' derivatives match central differences", "", hs::Hs006,
                   hs::Hs007, hs::Hs039, hs::Hs040, hs::Hs043, hs::Hs046, hs::Hs071, hs::Hs076,
                   hs::Hs100) {
  using P = TestType;
  P p;
  typename P::Vector x0;
  REQUIRE(p.initial_guess(x0));
  // At the start and off it, away from the symmetric points of the problems.
  for (const double shift : {0.0, 0.1}) {
    const typename P::Vector x = x0 + shift * P::Vector::LinSpaced(1.0, 2.0);
    const double sigma = 0.7;
    const typename P::ConVector y = P::ConVector::LinSpaced(-1.0, 1.0);
    typename P::Vector grad;
    typename P::Jacobian jac;
    typename P::Hessian hess;
    REQUIRE(p.gradients(x, grad, jac));
    REQUIRE(p.lagrangian_hessian(x, sigma, y, hess));
    CHECK(hess == hess.transpose());
    const double h = 1e-6;
    for (int j = 0; j < P::kVars; ++j) {
      typename P::Vector plus = x, minus = x;
      plus[j] += h;
      minus[j] -= h;
      double fp, fm;
      typename P::ConVector cp, cm;
      REQUIRE(p.evaluate(plus, fp, cp));
      REQUIRE(p.evaluate(minus, fm, cm));
      typename P::Vector gp, gm;
      typename P::Jacobian jp, jm;
      REQUIRE(p.gradients(plus, gp, jp));
      REQUIRE(p.gradients(minus, gm, jm));
      INFO("shift " << shift << ", column " << j);
      // Central differences: truncation h^2 |f'''| / 6 plus rounding
      // eps |f| / h, both below 1e-6 relative to the entries' scale here.
      CHECK(std::abs((fp - fm) / (2 * h) - grad[j]) <= 1e-6 * (1 + grad.cwiseAbs().maxCoeff()));
      CHECK(((cp - cm) / (2 * h) - jac.col(j)).cwiseAbs().maxCoeff() <=
            1e-6 * (1 + jac.cwiseAbs().maxCoeff()));
      const typename P::Vector dlag =
          (sigma * (gp - gm) + (jp - jm).transpose() * y) / (2 * h);
      CHECK((dlag - hess.col(j)).cwiseAbs().maxCoeff() <= 1e-6 * (1 + hess.cwiseAbs().maxCoeff()));
    }
  }
}

TEMPLATE_TEST_CASE("ipopt: solves the HS problems to their published optima", "", hs::Hs006,
                   hs::Hs007, hs::Hs039, hs::Hs040, hs::Hs043, hs::Hs046, hs::Hs071, hs::Hs076,
                   hs::Hs100) {
  using P = TestType;
  P p;
  typename P::Vector x0;
  REQUIRE(p.initial_guess(x0));
  const auto out = solve_with_ipopt(p, x0, kTight);
  INFO(out.status << " after " << out.iterations << " iterations, f = " << out.objective);
  REQUIRE(out.success);
  // Relative 1e-6 (absolute where f* = 0): the published values carry 7-10
  // significant digits (HS 71: 17.0140173, rounding 3e-9 relative) and Ipopt's
  // tol = 1e-10 puts f within ~|y| tol of the local optimum, far below 1e-6.
  CHECK(std::abs(out.objective - P::kOptimalObjective) <=
        1e-6 * std::max(1.0, std::abs(P::kOptimalObjective)));
  for (int j = 0; j < P::kVars; ++j) {
    INFO("x[" << j << "] = " << out.x[j]);
    CHECK(std::abs(out.x[j] - P::kOptimalX[j]) <= kXTolerance<P> * (1 + std::abs(P::kOptimalX[j])));
  }
  require_kkt(out.kkt);
}

TEST_CASE("ipopt: close-hauled from appendix A reaches the paper's (37)-(39)") {
  CloseHauled ocp(0.1);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto out = solve_with_ipopt(ocp, x0, kTight);
  INFO(out.status << " after " << out.iterations << " iterations");
  REQUIRE(out.success);
  require_kkt(out.kkt);
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  const double vx = out.x[CloseHauled::state_index(0, kVx)];
  const double vy = out.x[CloseHauled::state_index(0, kVy)];
  const double alpha = out.x[CloseHauled::control_index(0, kAlpha)] * kRadToDeg;
  const double gamma = out.x[CloseHauled::state_index(0, kGamma)] * kRadToDeg;
  std::cout << "ipopt close-hauled: " << out.iterations << " iterations, vmg " << vmg(ocp, out.x)
            << " m/s, v = (" << vx << ", " << vy << ") m/s, alpha " << alpha << " deg, gamma "
            << gamma << " deg\n";
  // The NLP is symmetric under reflection about the wind axis (y -> -y,
  // gamma -> -gamma, alpha -> -alpha: (2), (11)-(19) and (14) are odd), so
  // the mirror image of (37)-(39) is an optimum with the same vmg; which of
  // the two Ipopt reaches depends on rounding along its path. The paper
  // reports the branch with v_y > 0: compare in that orientation.
  const double side = vy > 0 ? 1.0 : -1.0;
  // The paper prints 4 decimals: each within half a unit of the last (erratum E1).
  CHECK(std::abs(vx - 4.6432) <= 5e-5);             // (37)
  CHECK(std::abs(side * vy - 3.8115) <= 5e-5);
  CHECK(std::abs(side * alpha - 9.6073) <= 5e-5);   // (38), degrees
  CHECK(std::abs(side * gamma + 0.3922) <= 5e-5);   // (39), degrees
  CHECK(vmg(ocp, out.x) == vx);
}

TEMPLATE_TEST_CASE("ipopt: tacks from appendix B reach a KKT point", "", Tack7, Tack10) {
  TestType ocp(0.3);
  typename TestType::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto out = solve_with_ipopt(ocp, x0, ipopt_options_for<TestType>(kTight));
  INFO(out.status << " after " << out.iterations << " iterations");
  REQUIRE(out.success);
  require_kkt(out.kkt);
  // The paper's 4.2553 (N = 7) and 4.4115 (N = 10) are not asserted: these
  // problems have many local optima.
  std::cout << "ipopt tack N=" << TestType::kN << ": " << out.iterations
            << " iterations, objective " << out.objective << ", vmg " << vmg(ocp, out.x)
            << " m/s\n";
}

TEMPLATE_TEST_CASE("ipopt: a warm start at a KKT point stays there", "", CloseHauled, Tack7,
                   hs::Hs071, hs::Hs100) {
  TestType p = [] {
    if constexpr (requires { TestType::kN; }) {
      return TestType(TestType::Problem::kKind == Manoeuvre::kCloseHauled ? 0.1 : 0.3);
    } else {
      return TestType();
    }
  }();
  typename TestType::Vector x0;
  REQUIRE(p.initial_guess(x0));
  const auto cold = solve_with_ipopt(p, x0, kTight);
  REQUIRE(cold.success);
  const auto warm = solve_with_ipopt(p, cold.x, cold.y, cold.y_bound, kTight);
  INFO(warm.status << " after " << warm.iterations << " iterations (cold: " << cold.iterations
                   << ")");
  REQUIRE(warm.success);
  CHECK((warm.x - cold.x).template lpNorm<Eigen::Infinity>() <= 1e-6);
  CHECK(warm.iterations < cold.iterations);
  require_kkt(warm.kkt);
}

TEST_CASE("ipopt: failures are reported, not hidden") {
  CloseHauled ocp(0.1);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  SECTION("iteration limit") {
    IpoptOptions options = kTight;
    options.max_iterations = 1;
    const auto out = solve_with_ipopt(ocp, x0, options);
    CHECK_FALSE(out.success);
    CHECK(out.status == "Maximum_Iterations_Exceeded");
    CHECK(out.iterations == 1);
  }
  SECTION("the model is singular at the start (|v| = 0)") {
    x0[CloseHauled::state_index(0, kVx)] = 0.0;
    x0[CloseHauled::state_index(0, kVy)] = 0.0;
    const auto out = solve_with_ipopt(ocp, x0, kTight);
    CHECK_FALSE(out.success);
    CHECK(out.status == "Invalid_Number_Detected");
    CHECK(ocp.last_eval_status() == ModelStatus::kZeroBoatSpeed);
  }
}

TEST_CASE("ipopt: multistart keeps the best solved start of seeded perturbations") {
  Tack7 ocp(0.3);
  const auto solve = [](Tack7& o, const Tack7::Vector& x0, Tack7::Vector& x) {
    const auto out = solve_with_ipopt(o, x0, kTight);
    x = out.x;
    return out.success;
  };
  MultistartOptions options;
  options.starts = 3;
  const auto a = multistart(ocp, solve, options);
  const auto b = multistart(ocp, solve, options);
  REQUIRE(a.trials.size() == 4);
  REQUIRE(a.best >= 0);
  Tack7::Vector guess;
  REQUIRE(ocp.initial_guess(guess));
  CHECK(a.trials[0].x0 == guess);  // start 0 is the paper's guess, unperturbed
  Tack7::Vector xl, xu;
  ocp.bounds(xl, xu);
  for (std::size_t t = 0; t < a.trials.size(); ++t) {
    const auto& trial = a.trials[t];
    INFO("start " << trial.start);
    CHECK(trial.x0 == b.trials[t].x0);  // seeded: the same starts every run
    CHECK((trial.x0.array() >= xl.array()).all());
    CHECK((trial.x0.array() <= xu.array()).all());
    if (trial.solved && !trial.spurious) CHECK(trial.vmg <= a.trials[a.best].vmg);
    if (trial.solved) CHECK(trial.halving_defect < 0.1);
    // Each start is a consistent shooting guess: zero continuity defect.
    double f;
    Tack7::ConVector c;
    REQUIRE(ocp.evaluate(trial.x0, f, c));
    CHECK(c.head<Tack7::kContinuity>().cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK(a.trials[1].x0 != guess);
}

TEST_CASE("ipopt: the step-halving defect separates optima from spurious RK4 fixed points") {
  CloseHauled ocp(0.1);
  CloseHauled::Vector x0;
  REQUIRE(ocp.initial_guess(x0));
  const auto out = solve_with_ipopt(ocp, x0, kTight);
  REQUIRE(out.success);
  // (37)-(39) is a steady state, on which RK4 is exact up to rounding.
  CHECK(halving_defect(ocp, out.x) <= 1e-12);
  // A KKT point Ipopt's adaptive barrier strategy reached from a perturbed
  // start (8 digits): v_x = 958 m/s into the wind, a fixed point of the RK4
  // map only (p_x advances 14.3 m in 0.1 s, not 95.8 m).
  CloseHauled::Vector spurious;
  spurious << 0.00029286701, 0, 0, 958.2024, -0.38364115, 0, -0.20943951, 0.00029286701, 14.281547,
      -0.13397733, 958.2024, -0.38364115;
  CHECK(halving_defect(ocp, spurious) > 100.0);
}
