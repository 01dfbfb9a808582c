// SPDX-License-Identifier: BSD-2-Clause
// The examples' models in float (float defaults, no tuning): the unicycle
// and the cart-pole against their double optima, which the examples' own
// tests check against Ipopt (examples/cart_pole/crosscheck.cpp,
// tests/test_ocp_layer.cpp). The cart-pole's KKT residuals are the float
// solve's own (it is solved at the float tolerances), not recomputed in
// double: its multipliers reach ~1e3 (the objective is ~2e3), so the
// complementarity recomputed in double carries |y| times float's rounding
// of the constraint values (~1e3 x 1e-7), beyond the unscaled float
// tolerance (2.3e-5) that the O(1..10) models of settings.hpp meet.
#include "../examples/cart_pole/cart_pole.hpp"
#include "../examples/unicycle/unicycle.hpp"
#include "float_check.hpp"

TEST_CASE("float example: the unicycle solves, objective within 1e-4 of double, KKT at the float tolerances", "[float]") {
  (void)float_check::check_float_solve<unicycle::Problem, unicycle::BasicProblem<float>>(1e-4);
}
TEST_CASE("float example: the cart-pole (N = 20) solves, objective within 1e-4 of double, KKT at the float tolerances", "[float]") {
  (void)float_check::check_float_solve<cart_pole::CartPole<20>, cart_pole::CartPole<20, float>>(1e-4, false);
}
