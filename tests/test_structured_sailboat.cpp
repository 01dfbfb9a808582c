// SPDX-License-Identifier: BSD-2-Clause
// The stage-wise QP subproblem (ocp/structured_subproblem.hpp) on the
// paper's sailboat problems, whose x0 is free and tied to x_N by coupling
// rows: its QP against the condensed one, and the SQP on both paths from
// the paper's guesses to the same KKT point (structured_paths.hpp).
#include <catch2/catch.hpp>
#include <memory>

#include "bounded_tack.hpp"
#include "paper_sqps.hpp"
#include "structured_paths.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;
using namespace sailopt::test;

TEST_CASE("structured QP: the Riccati interior point gives the condensed QP's step (tack10, free x0)",
          "[structured]") {
  auto nlp = std::make_unique<Tack10>();
  Tack10::Vector x;
  REQUIRE(nlp->initial_guess(x));
  const auto y = Tack10::ConVector::Zero().eval();
  SECTION("plain, at the guess") { same_qp_step(*nlp, x, y, 0.0); }
  SECTION("elastic, at the guess") { same_qp_step(*nlp, x, y, 10.0); }
}

TEST_CASE("structured SQP: close-hauled, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<CloseHauled>();
  same_kkt_point(*nlp);
}

TEST_CASE("structured SQP: tack7, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<Tack7>();
  same_kkt_point(*nlp);
}

TEST_CASE("structured SQP: tack10, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<Tack10>();
  same_kkt_point(*nlp);
}

TEST_CASE("structured SQP: tack10 with v_x <= 4.6, the condensed path's KKT point on the bound", "[structured]") {
  auto nlp = std::make_unique<ShootingNlp<BoundedTack10>>();
  // The bound at x_0 and at x_N and the coupling row v_x,0 = v_x,N are
  // dependent where active: the multipliers are not unique (the KKT check judges them).
  const auto x = same_kkt_point(*nlp, false);
  double vx_max = -1.0;
  for (int i = 0; i <= 10; ++i) vx_max = std::max(vx_max, x[nlp->state_index(i, kVx)]);
  CHECK(std::abs(vx_max - BoundedTack10::kVxMax) <= 1e-9);  // active, to the feasibility tolerance
}
