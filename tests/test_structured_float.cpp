// SPDX-License-Identifier: BSD-2-Clause
// The structured path (ocp/structured_subproblem.hpp) in float, with the
// float defaults of settings.hpp (no tuning): the cart-pole at N = 40 and
// the paper's tack10 (a free x0 tied to x_N by coupling rows), each against
// the same problem solved in double on the condensed path, whose optima are
// checked elsewhere against Ipopt (examples/cart_pole/crosscheck.cpp,
// test_crosscheck.cpp); and the cart-pole's closed loop at N = 80, the
// host's run of the firmware image's code (firmware/cart_pole_loop.hpp).
// The float solves run under Eigen's runtime allocation check (this
// executable is built with EIGEN_RUNTIME_NO_MALLOC): any heap use inside
// aborts the test.
//
// Cold from its guess the float cart-pole solves at N = 20 and 40 on this
// path; at N = 80 the float SQP (on either path) ends at its iteration limit
// short of the tolerances: the cart-pole's objective of 2e3, resolved to
// float's 6e-8 relative, leaves the line search no measurable decrease
// below steps of about 1e-4 of it. The closed loop at N = 80 starts warm
// from each step's shifted plan, capped at 10 iterations a step.
//
// The tolerance, 1e-4 relative on the objective (vmg for tack10), as the
// condensed path's float tests: the objective is stationary at the optimum,
// so a float iterate that meets the float tolerances moves it to second
// order in its distance; what float rounding adds is of order N (nx + nu)
// times float's 6e-8 (2e-5 at N = 80), below it.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "cart_pole/cart_pole.hpp"
#include "cart_pole_loop.hpp"
#include "structured_paths.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;
using namespace sailopt::test;

namespace {

constexpr double kObjectiveTol = 1e-4;  // relative; see the header

// The problem in double on the condensed path and in float on the
// structured one, each from its own guess; the float result.
template <class P, class PF>
struct FloatTwins {
  ShootingNlp<P> nlp;
  ShootingNlp<PF> nlp_float;
  std::unique_ptr<CondensedSqp<ShootingNlp<P>>> dense = std::make_unique<CondensedSqp<ShootingNlp<P>>>();
  std::unique_ptr<StructuredSqp<ShootingNlp<PF>>> structured = std::make_unique<StructuredSqp<ShootingNlp<PF>>>();
  typename CondensedSqp<ShootingNlp<P>>::Result d;
  typename StructuredSqp<ShootingNlp<PF>>::Result f;

  void solve() {
    typename ShootingNlp<P>::Vector x;
    REQUIRE(nlp.initial_guess(x));
    d = dense->solve(nlp, x);
    REQUIRE(d.solved());
    typename ShootingNlp<PF>::Vector xf;
    REQUIRE(nlp_float.initial_guess(xf));
    Eigen::internal::set_is_malloc_allowed(false);
    f = structured->solve(nlp_float, xf);
    Eigen::internal::set_is_malloc_allowed(true);
    INFO("float structured: " << to_string(f.status) << " after " << f.iterations << " iterations, objective "
                              << f.objective << " (double " << d.objective << " after " << d.iterations << ")");
    REQUIRE(f.solved());
    CHECK(std::abs(double(f.objective) - d.objective) <= kObjectiveTol * std::max(1.0, std::abs(d.objective)));
  }
};

}  // namespace

TEST_CASE("structured float: the cart-pole (N = 40) solves, objective within 1e-4 of double, no heap",
          "[structured][float]") {
  auto t = std::make_unique<FloatTwins<cart_pole::CartPole<40>, cart_pole::CartPole<40, float>>>();
  t->solve();
}

// The firmware image's loop: from hanging, upright (|theta| <= 0.05 rad)
// within 1.5 s and held to the end of the 3 s (the pass mark of the
// condensed path's loop at N = 20), every step converged or at its cap.
TEST_CASE("structured float: the cart-pole (N = 80) closed loop swings up and holds, no heap", "[structured][float]") {
  auto c = std::make_unique<cart_pole::StructuredSwingUpController<float>>();
  Eigen::internal::set_is_malloc_allowed(false);
  const auto s = cart_pole::run_swing_up(*c, [] { return std::uint64_t(0); }, [](const cart_pole::LoopStep&) {});
  Eigen::internal::set_is_malloc_allowed(true);
  INFO("upright after " << s.upright_after_s << " s, theta in the last second at most " << s.theta_max_last_second
                        << " rad; " << s.failures << " steps failed");
  CHECK(s.swung_up());
  CHECK(s.failures == 0);
  CHECK(s.steps == cart_pole::kLoopSteps<80>);
}

// The KKT residuals of the float point recomputed in double (host/kkt.hpp)
// within the float tolerances of BasicSqpSettings<float>, as the condensed
// path's float tack10 test; vmg, the paper's figure, within 1e-4.
TEST_CASE("structured float: tack10 solves, vmg within 1e-4 of double, KKT at the float tolerances, no heap",
          "[structured][float]") {
  auto t = std::make_unique<FloatTwins<PaperProblem<10, Manoeuvre::kTack>, PaperProblem<10, Manoeuvre::kTack, float>>>();
  t->solve();
  const double vmg_double = vmg(t->nlp, t->d.x), vmg_float = vmg(t->nlp_float, t->f.x);
  INFO("vmg float " << vmg_float << ", double " << vmg_double);
  CHECK(std::abs(vmg_float - vmg_double) <= kObjectiveTol * vmg_double);
  const NlpKkt k = kkt_residuals(t->nlp, typename ShootingNlp<PaperProblem<10, Manoeuvre::kTack>>::Vector(t->f.x.cast<double>()),
                                 typename ShootingNlp<PaperProblem<10, Manoeuvre::kTack>>::ConVector(t->f.y.cast<double>()),
                                 typename ShootingNlp<PaperProblem<10, Manoeuvre::kTack>>::Vector(t->f.y_bound.cast<double>()));
  const BasicSqpSettings<float> tol;
  INFO("in double at the float point: stationarity " << k.stationarity << ", feasibility " << k.feasibility
                                                     << ", complementarity " << k.complementarity);
  CHECK(k.stationarity <= tol.stationarity_tol);
  CHECK(k.feasibility <= tol.feasibility_tol);
  CHECK(k.complementarity <= tol.complementarity_tol);
}
