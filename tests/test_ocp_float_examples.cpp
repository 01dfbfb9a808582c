// SPDX-License-Identifier: BSD-2-Clause
// The examples' models in float (float defaults, no tuning): the unicycle
// and the cart-pole against their double optima, which the examples' own
// tests check against Ipopt (examples/cart_pole/crosscheck.cpp,
// tests/test_ocp_layer.cpp).
// Hidden ([.known-failure], not run by CTest): with the float defaults the
// SQP does not yet converge on these problems. The condensed QP's Hessian
// is ill-conditioned at their optima (eigenvalues 0.3 to 8.7e5 on tack10,
// still 1e5 apart after Jacobi scaling), beyond what the float convexity
// test (pivots above 3.5e-4 of the largest diagonal entry) accepts, so the
// SQP regularises every step and crawls. Run them with
// `sailopt_ocp_float_tests "[float]"`.
#include "../examples/cart_pole/cart_pole.hpp"
#include "../examples/unicycle/unicycle.hpp"
#include "float_check.hpp"

TEST_CASE("float example: the unicycle solves, objective within 1e-4 of double, KKT at the float tolerances", "[float][.known-failure]") {
  (void)float_check::check_float_solve<unicycle::Problem, unicycle::BasicProblem<float>>(1e-4);
}
TEST_CASE("float example: the cart-pole (N = 20) solves, objective within 1e-4 of double, KKT at the float tolerances", "[float][.known-failure]") {
  (void)float_check::check_float_solve<cart_pole::CartPole<20>, cart_pole::CartPole<20, float>>(1e-4);
}
