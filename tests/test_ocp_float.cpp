// SPDX-License-Identifier: BSD-2-Clause
// The OCP layer in float, with the float defaults of settings.hpp (no
// tuning), on the paper's three problems. The references are the same
// problems solved in double here, whose optima are checked elsewhere against
// Ipopt and the paper (test_crosscheck.cpp, test_ocp.cpp, `sailopt paper`).
#include "float_check.hpp"
#include "paper_sqps.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace {

using namespace sailopt;

// The paper's figure (vmg) in float within 1e-4 relative of the double one.
template <int kN, Manoeuvre kM>
void check_paper_problem() {
  const auto t = float_check::check_float_solve<PaperProblem<kN, kM>, PaperProblem<kN, kM, float>>(1e-4);
  const double vmg_double = vmg(t->nlp, t->d.r.x), vmg_float = vmg(t->nlp_float, t->f.r.x);
  INFO("vmg float " << vmg_float << ", double " << vmg_double);
  CHECK(std::abs(vmg_float - vmg_double) <= 1e-4 * vmg_double);
}

}  // namespace

TEST_CASE("float: close-hauled solves, vmg within 1e-4 of double, KKT at the float tolerances", "[float]") {
  check_paper_problem<1, Manoeuvre::kCloseHauled>();
}
TEST_CASE("float: tack7 solves, vmg within 1e-4 of double, KKT at the float tolerances", "[float]") {
  check_paper_problem<7, Manoeuvre::kTack>();
}
TEST_CASE("float: tack10 solves, vmg within 1e-4 of double, KKT at the float tolerances", "[float]") {
  check_paper_problem<10, Manoeuvre::kTack>();
}

// The float solve with the null-space QP, under Eigen's runtime allocation
// check (this executable is built with EIGEN_RUNTIME_NO_MALLOC): any heap
// use inside aborts the test.
TEST_CASE("float: a tack10 solve allocates nothing (Eigen's runtime no-malloc check)", "[float]") {
  using Nlp = PaperNlp<10, Manoeuvre::kTack, float>;
  static Nlp nlp;
  static OcpSqp<Nlp> sqp;  // large: static storage
  typename Nlp::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  Eigen::internal::set_is_malloc_allowed(false);
  const bool solved = sqp.solve(nlp, x0).solved();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(solved);
}
