// SPDX-License-Identifier: BSD-2-Clause
// The multiple-shooting NLPs: the paper's optimum is a steady state, the
// initial guesses are the appendix's, and the dense derivatives agree.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

TEST_CASE("ocp: the paper's close-hauled optimum (37)-(39) is a steady state") {
  // The boat at (37)-(39) sails steadily, so v' = 0 there. The paper prints
  // 4 digits: v to +-5e-5 m/s, alpha and gamma to +-5e-5 deg. The tolerance
  // is the first-order bound sum_j |dv'/dx_j| * rounding_j, from the AD
  // gradient at the printed point, doubled for the second-order remainder.
  using J = Jet<4, false>;
  const double gamma = deg_to_rad(-0.3922), alpha = deg_to_rad(9.6073);
  const State<J> x{J::variable(gamma, 0), J(0.0), J(0.0), J::variable(4.6432, 1), J::variable(3.8115, 2)};
  const Control<J> u{J(0.0), J::variable(alpha, 3)};
  State<J> xdot;
  REQUIRE(dynamics(x, u, kPaperParams, xdot) == ModelStatus::kOk);
  const Eigen::Vector4d rounding(deg_to_rad(5e-5), 5e-5, 5e-5, deg_to_rad(5e-5));
  for (int k : {kVx, kVy}) {
    const double tol = 2.0 * xdot[k].g.cwiseAbs().dot(rounding);
    INFO("component " << k << ": v' = " << xdot[k].v << ", tolerance " << tol);
    CHECK(std::abs(xdot[k].v) <= tol);
  }
}

TEST_CASE("ocp: the initial guesses are the appendix's controls simulated forward") {
  SECTION("close-hauled, appendix A") {
    CloseHauled ocp(0.1);
    CloseHauled::Vector x;
    REQUIRE(ocp.initial_guess(x));
    CHECK(x[CloseHauled::state_index(0, kGamma)] == deg_to_rad(-0.75));  // (53)
    CHECK(x[CloseHauled::state_index(0, kVx)] == 2.0);                    // (55)
    CHECK(x[CloseHauled::state_index(0, kVy)] == 2.0);
    CHECK(x[CloseHauled::control_index(0, kAlpha)] == deg_to_rad(5.0));  // (57)
    double f;
    CloseHauled::ConVector c;
    REQUIRE(ocp.evaluate(x, f, c));
    // (58): z1 = x_RK4(z0, q0), so the continuity defect is zero exactly.
    CHECK(c.head<CloseHauled::kContinuity>().cwiseAbs().maxCoeff() == 0.0);
  }
  SECTION("tack10, appendix B") {
    Tack10 ocp(0.3);
    Tack10::Vector x;
    REQUIRE(ocp.initial_guess(x));
    CHECK(x[Tack10::state_index(0, kVx)] == 4.6432);  // (61)
    for (int i = 0; i < 10; ++i) {
      const double phase = (i + 1) * std::numbers::pi / 10;
      CHECK(x[Tack10::control_index(i, kOmega)] == -0.6 * std::numbers::pi / 180 * std::cos(phase));  // (62)
      CHECK(std::abs(x[Tack10::control_index(i, kAlpha)] - deg_to_rad(9.6073) * std::sin(phase)) <= 1e-17);  // (63)
    }
    double f;
    Tack10::ConVector c;
    REQUIRE(ocp.evaluate(x, f, c));
    CHECK(c.head<Tack10::kContinuity>().cwiseAbs().maxCoeff() == 0.0);  // (64)
    CHECK(f == -x[Tack10::state_index(10, kPx)]);                       // (45), erratum E2
  }
}

TEST_CASE("ocp: dense Jacobian and Lagrangian Hessian match central differences") {
  Tack7 ocp(0.3);
  Tack7::Vector x;
  REQUIRE(ocp.initial_guess(x));
  Tack7::Vector grad;
  Tack7::Jacobian jac;
  REQUIRE(ocp.gradients(x, grad, jac));
  Tack7::ConVector y = Tack7::ConVector::LinSpaced(-1.0, 1.0);
  Tack7::Hessian hess;
  REQUIRE(ocp.lagrangian_hessian(x, 1.0, y, hess));
  const double h = 1e-6;
  for (int j = 0; j < Tack7::kVars; ++j) {
    Tack7::Vector plus = x, minus = x;
    plus[j] += h;
    minus[j] -= h;
    double fp, fm;
    Tack7::ConVector cp, cm;
    REQUIRE(ocp.evaluate(plus, fp, cp));
    REQUIRE(ocp.evaluate(minus, fm, cm));
    INFO("column " << j);
    // Central differences of O(1..100) functions: ~1e-8 absolute.
    CHECK(std::abs((fp - fm) / (2 * h) - grad[j]) <= 1e-8);
    CHECK(((cp - cm) / (2 * h) - jac.col(j)).cwiseAbs().maxCoeff() <= 1e-6 * (1 + jac.cwiseAbs().maxCoeff()));
    Tack7::Vector gp, gm;
    Tack7::Jacobian jp, jm;
    REQUIRE(ocp.gradients(plus, gp, jp));
    REQUIRE(ocp.gradients(minus, gm, jm));
    const Tack7::Vector fd = (jp - jm).transpose() * y / (2 * h);
    CHECK((fd - hess.col(j)).cwiseAbs().maxCoeff() <= 1e-6 * (1 + hess.cwiseAbs().maxCoeff()));
  }
}
