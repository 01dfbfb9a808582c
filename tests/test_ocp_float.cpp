// SPDX-License-Identifier: BSD-2-Clause
// The OCP layer in float, with the float defaults of settings.hpp (no
// tuning): the paper's three problems and the examples' unicycle and
// cart-pole. The references are the same problems solved in double here,
// whose optima are checked elsewhere against Ipopt and the paper
// (test_crosscheck.cpp, examples/cart_pole/crosscheck.cpp, test_ocp.cpp).
// Each float result is checked independently: its point, cast to double, in
// the double NLP (host/kkt.hpp), against the float tolerances of
// BasicSqpSettings<float>.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "../examples/cart_pole/cart_pole.hpp"
#include "../examples/unicycle/unicycle.hpp"
#include "kkt.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#include "sailopt/ocp/solver.hpp"

namespace {

using namespace sailopt;

// A problem's double and float twins, solved from their own guesses.
template <class Nlp>
struct Solved {
  typename Nlp::Vector x;
  std::unique_ptr<OcpSqp<Nlp>> sqp = std::make_unique<OcpSqp<Nlp>>();  // large: not on the stack
  typename OcpSqp<Nlp>::Result r;
};
template <class Nlp>
Solved<Nlp> solve(Nlp& nlp) {
  Solved<Nlp> s;
  REQUIRE(nlp.initial_guess(s.x));
  s.r = s.sqp->solve(nlp, s.x);
  return s;
}

// The float result's KKT residuals, recomputed in double at its point.
template <class DoubleNlp, class FloatResult>
NlpKkt double_kkt(DoubleNlp& nlp, const FloatResult& r) {
  const typename DoubleNlp::Vector x = r.x.template cast<double>(), yb = r.y_bound.template cast<double>();
  const typename DoubleNlp::ConVector y = r.y.template cast<double>();
  return kkt_residuals(nlp, x, y, yb);
}

// Solved in float, objective within `relative` of the double optimum, and
// the float point's KKT residuals, in double, within the float tolerances.
template <class P, class PF>
void check_float_solve(double relative) {
  ShootingNlp<P> nlp;
  ShootingNlp<PF> nlp_float;
  const auto d = solve(nlp);
  const auto f = solve(nlp_float);
  REQUIRE(d.r.solved());
  INFO("float: " << to_string(f.r.status) << " after " << f.r.iterations << " iterations, objective "
                 << f.r.objective << " (double " << d.r.objective << ")");
  REQUIRE(f.r.solved());
  CHECK(std::abs(double(f.r.objective) - d.r.objective) <= relative * std::max(1.0, std::abs(d.r.objective)));
  const BasicSqpSettings<float> tol;
  const NlpKkt k = double_kkt(nlp, f.r);
  INFO("in double at the float point: stationarity " << k.stationarity << ", feasibility " << k.feasibility
                                                     << ", complementarity " << k.complementarity);
  CHECK(k.stationarity <= tol.stationarity_tol);
  CHECK(k.feasibility <= tol.feasibility_tol);
  CHECK(k.complementarity <= tol.complementarity_tol);
}

// The paper's figure (vmg) in float within 1e-4 relative of the double one.
template <int kN, Manoeuvre kM>
void check_paper_problem() {
  using P = PaperProblem<kN, kM>;
  using PF = PaperProblem<kN, kM, float>;
  check_float_solve<P, PF>(1e-4);
  ShootingNlp<P> nlp;
  ShootingNlp<PF> nlp_float;
  const auto d = solve(nlp);
  const auto f = solve(nlp_float);
  const double vmg_double = vmg(nlp, d.r.x), vmg_float = vmg(nlp_float, f.r.x);
  INFO("vmg float " << vmg_float << ", double " << vmg_double);
  CHECK(std::abs(vmg_float - vmg_double) <= 1e-4 * vmg_double);
}

}  // namespace

TEST_CASE("float: close-hauled solves, vmg within 1e-4 of double, KKT at the float tolerances") {
  check_paper_problem<1, Manoeuvre::kCloseHauled>();
}
TEST_CASE("float: tack7 solves, vmg within 1e-4 of double, KKT at the float tolerances") {
  check_paper_problem<7, Manoeuvre::kTack>();
}
TEST_CASE("float: tack10 solves, vmg within 1e-4 of double, KKT at the float tolerances") {
  check_paper_problem<10, Manoeuvre::kTack>();
}
TEST_CASE("float example: the unicycle solves, objective within 1e-4 of double") {
  check_float_solve<unicycle::Problem, unicycle::BasicProblem<float>>(1e-4);
}
TEST_CASE("float example: the cart-pole (N = 20) solves, objective within 1e-4 of double") {
  check_float_solve<cart_pole::CartPole<20>, cart_pole::CartPole<20, float>>(1e-4);
}

#include "sailopt/models/sailboat/closed_loop.hpp"

namespace {
template <class Scalar>
sailopt::ClosedLoopSummary channel_beat() {
  using C = sailopt::Controller<sailopt::BasicChannelBeat<Scalar>>;
  const auto c = std::make_unique<C>();  // large: not on the stack
  return sailopt::run_channel_beat(*c, sailopt::ClosedLoopSettings{}, [] { return std::uint64_t{0}; },
                                   [](const sailopt::StepRecord&) {});
}
}  // namespace

// The double loop's own targets (test_mpc.cpp: 4 tacks, 85% of the
// close-hauled VMG, in the channel) make it the reference: float must tack
// as often, keep its VMG within 2% and stay in the channel as well.
TEST_CASE("float: the channel-beat closed loop tacks as often as double, VMG within 2%, in the channel") {
  const auto d = channel_beat<double>();
  const auto f = channel_beat<float>();
  INFO("float: " << f.tacks << " tacks, vmg " << f.average_vmg << ", excursion " << f.max_channel_excursion_m
                 << " m, " << f.fallbacks << " fallbacks; double: " << d.tacks << " tacks, vmg " << d.average_vmg);
  REQUIRE(d.steps == sailopt::ClosedLoopSettings::kMaxSteps);
  CHECK(f.steps == d.steps);
  CHECK_FALSE(f.plant_failed);
  CHECK(f.tacks >= d.tacks);
  CHECK(std::abs(f.average_vmg - d.average_vmg) <= 0.02 * d.average_vmg);
  CHECK(f.max_channel_excursion_m == 0.0);
}
