// SPDX-License-Identifier: BSD-2-Clause
// The sparsity structure the NLPs declare for sparse solvers (host's Ipopt
// adapter): at seeded random points, every nonzero of the dense Jacobian
// and of the lower triangle of the dense Lagrangian Hessian lies on a
// declared position, each position is listed once and lies in range, and
// the Hessian's positions are in the lower triangle (row >= col).
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "hs_problems.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

namespace {

using Positions = std::set<std::pair<int, int>>;

// Lists a structure function's positions; REQUIREs it writes exactly
// `count` entries (a sentinel past the end stays untouched), each once.
template <class Fill>
Positions listed(int count, Fill&& fill) {
  std::vector<int> rows(count + 1, -7), cols(count + 1, -7);
  fill(rows.data(), cols.data());
  REQUIRE(rows[count] == -7);
  REQUIRE(cols[count] == -7);
  Positions p;
  for (int k = 0; k < count; ++k) p.insert({rows[k], cols[k]});
  REQUIRE(static_cast<int>(p.size()) == count);  // no duplicates
  return p;
}

template <class P>
P make() {
  if constexpr (requires { P::kN; }) {
    return P(P::Problem::kKind == Manoeuvre::kCloseHauled ? 0.1 : 0.3);
  } else {
    return P();
  }
}

}  // namespace

TEMPLATE_TEST_CASE("structure: covers every nonzero of the dense derivatives", "", CloseHauled, Tack7,
                   Tack10, hs::Hs006, hs::Hs043, hs::Hs071, hs::Hs100) {
  using P = TestType;
  P p = make<P>();
  const Positions jac_pos = listed(P::kJacobianNonzeros, P::jacobian_structure);
  const Positions hess_pos = listed(P::kHessianNonzeros, P::hessian_structure);
  for (const auto& [r, c] : jac_pos) {
    CHECK((r >= 0 && r < P::kCons && c >= 0 && c < P::kVars));
  }
  for (const auto& [r, c] : hess_pos) {
    CHECK((c >= 0 && c <= r && r < P::kVars));
  }
  typename P::Vector x0, xl, xu;
  REQUIRE(p.initial_guess(x0));
  p.bounds(xl, xu);
  std::mt19937_64 rng(20240615);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    // Points around the guess (10% of each entry, within the bounds), where
    // the model is regular, and multipliers of either sign.
    typename P::Vector x = x0;
    for (int j = 0; j < P::kVars; ++j) {
      x[j] = std::clamp(x0[j] * (1.0 + 0.1 * u(rng)) + 0.01 * u(rng), xl[j], xu[j]);
    }
    typename P::ConVector y;
    for (int i = 0; i < P::kCons; ++i) y[i] = u(rng);
    typename P::Vector grad;
    typename P::Jacobian jac;
    typename P::Hessian hess;
    REQUIRE(p.gradients(x, grad, jac));
    REQUIRE(p.lagrangian_hessian(x, 1.0 + u(rng), y, hess));
    INFO("trial " << trial);
    // Exact zero, not a tolerance: a structural zero is never written.
    for (int r = 0; r < P::kCons; ++r) {
      for (int c = 0; c < P::kVars; ++c) {
        if (jac(r, c) != 0.0) CHECK(jac_pos.count({r, c}) == 1);
      }
    }
    for (int r = 0; r < P::kVars; ++r) {
      for (int c = 0; c <= r; ++c) {
        if (hess(r, c) != 0.0) CHECK(hess_pos.count({r, c}) == 1);
      }
    }
  }
}

TEST_CASE("structure: the shooting OCPs are sparse (stage-wise counts)") {
  // Per interval a dense 5x7 block and -I (5) in the Jacobian; in the
  // Hessian the 7x7 lower triangle per interval (28) and 6 over the seeded
  // (gamma, vx, vy) at the last node; boundary rows: 8 entries
  // close-hauled ((29)-(31)), 10 for a tack ((40)-(44)).
  STATIC_REQUIRE(CloseHauled::kJacobianNonzeros == 40 + 8);
  STATIC_REQUIRE(Tack10::kJacobianNonzeros == 10 * 40 + 10);
  STATIC_REQUIRE(Tack10::kHessianNonzeros == 10 * 28 + 6);
  STATIC_REQUIRE(Tack10::kJacobianNonzeros < Tack10::kCons * Tack10::kVars / 10);
}
