// SPDX-License-Identifier: BSD-2-Clause
// What a user writing a model meets: the derivative check, the grid's one
// home (data().dt), and the controller's cold start.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <memory>

#include "../examples/cart_pole/cart_pole.hpp"
#include "kkt.hpp"
#include "unicycle.hpp"
#include "sailopt/models/sailboat/channel_beat.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/derivative_check.hpp"

using namespace sailopt;

namespace {

// The unicycle with its heading marked unseeded: cos(theta) and sin(theta)
// are curved in it, so the AD's Hessian misses those terms.
struct WrongMask : unicycle::Problem {
  static constexpr std::array<bool, kNx + kNu> kSeeded = {true, true, false, true, true, true};
};

template <class P>
void check_mask_is_right(const P& problem = P{}) {
  auto nlp = std::make_unique<ShootingNlp<P>>(problem);
  const DerivativeCheckResult r = check_derivatives(*nlp);
  INFO(to_string(r.status) << " at stage " << r.stage << ", input " << r.input << "; errors "
                           << r.jacobian_error << ", " << r.hessian_error);
  CHECK(r.ok());
  CHECK(r.points == 3);
}

// The unicycle from a guess straight through the obstacle (no steering),
// as controls the NLP simulates.
struct StraightGuess : unicycle::Problem {
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (int i = 0; i < kN; ++i) u[i] << (i < kN / 2 ? 0.5 : -0.5), 0.0;
  }
};

// The same with a guess of every state: a path under the obstacle (its
// lowest point py = -0.75, 0.1 m below the obstacle's -0.65), the heading
// along it, the speed rising and falling; the controls are the differences
// along it.
struct AroundGuess : unicycle::Problem {
  template <class States, class Controls>
  void initial_trajectory(States& x, Controls& u) const {
    constexpr double kPi = 3.141592653589793;
    for (int i = 0; i <= kN; ++i) {
      const double s = static_cast<double>(i) / kN;
      const double px = kTargetX * s, slope = -0.75 * kPi / kTargetX * std::cos(kPi * s);
      x[i] << px, -0.75 * std::sin(kPi * s), std::atan(slope), 1.4 * std::sin(kPi * s);
    }
    for (int i = 0; i < kN; ++i) {
      const auto d = (x[i + 1] - x[i]) / kDt;
      u[i] << std::clamp(d[3], -1.0, 1.0), std::clamp(d[2], -1.5, 1.5);
    }
  }
};

struct Solve {
  int iterations;
  double objective;
};

template <class P>
Solve verified_solve(const char* name) {
  using Nlp = ShootingNlp<P>;
  auto nlp = std::make_unique<Nlp>();
  typename Nlp::Vector guess;
  REQUIRE(nlp->initial_guess(guess));
  auto sqp = std::make_unique<OcpSqp<Nlp>>();
  const auto& r = sqp->solve(*nlp, guess);
  const NlpKkt k = kkt_residuals(*nlp, r.x, r.y, r.y_bound);
  INFO(name << ": " << to_string(r.status) << " after " << r.iterations << " iterations, objective " << r.objective
            << "; independent check " << k.stationarity << ", " << k.feasibility << ", " << k.complementarity);
  REQUIRE(r.solved());
  // The SQP's tolerances (settings.hpp), re-measured by the independent check.
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
  return {r.iterations, r.objective};
}

}  // namespace

TEST_CASE("a guess with states around the obstacle solves in fewer iterations than one through it", "[ocp]") {
  const Solve through = verified_solve<StraightGuess>("through");
  const Solve around = verified_solve<AroundGuess>("around");
  INFO("through " << through.iterations << ", around " << around.iterations);
  CHECK(around.iterations < through.iterations);
  // Both under the obstacle, its shorter side (centre 0.15 m above the
  // line): the same local optimum to the SQP's tolerances.
  CHECK(around.objective == Approx(through.objective).epsilon(1e-8));
}

TEST_CASE("check_derivatives names the input a wrong mask hides", "[derivative_check]") {
  auto nlp = std::make_unique<ShootingNlp<WrongMask>>();
  const DerivativeCheckResult r = check_derivatives(*nlp);
  CHECK(r.status == DerivativeCheckStatus::kMaskHidesDependence);
  CHECK(r.input == 2);  // theta
  CHECK(r.stage == 0);  // the first stage already depends on it
}

TEST_CASE("check_derivatives passes the models' own masks", "[derivative_check]") {
  check_mask_is_right<unicycle::Problem>();
  check_mask_is_right<cart_pole::CartPole<20>>();
  check_mask_is_right<PaperProblem<10, Manoeuvre::kTack>>();
  check_mask_is_right<ChannelBeat>();
}

TEST_CASE("check_derivatives at a given point", "[derivative_check]") {
  auto nlp = std::make_unique<ShootingNlp<cart_pole::CartPole<20>>>();
  ShootingNlp<cart_pole::CartPole<20>>::Vector x;
  REQUIRE(nlp->initial_guess(x));
  const DerivativeCheckResult r = check_derivatives(*nlp, x);
  CHECK(r.ok());
  CHECK(r.points == 1);
  // Central differences of smooth functions at h = 1e-6 (1 + |v|): about
  // 1e-9 relative; 1e-6 leaves room for the rounding of the cost's 2e3 weights.
  CHECK(r.jacobian_error <= 1e-6);
  CHECK(r.hessian_error <= 1e-6);
}

TEST_CASE("the stage cost follows data().dt at run time", "[ocp]") {
  using Nlp = ShootingNlp<unicycle::Problem>;
  auto nlp = std::make_unique<Nlp>();
  Nlp::Vector x;
  REQUIRE(nlp->initial_guess(x));
  Nlp::ConVector c;
  double f1 = 0.0, f2 = 0.0;
  Values<double, 4> xn;
  for (int k = 0; k < 4; ++k) xn[k] = x[Nlp::state_index(Nlp::kN, k)];
  const double terminal = nlp->problem().terminal_cost(nlp->stage(Nlp::kN), xn);
  REQUIRE(nlp->evaluate(x, f1, c));
  nlp->data().dt *= 2.0;
  REQUIRE(nlp->evaluate(x, f2, c));
  // The effort sum_i dt |u_i|^2 / 2 at the same controls doubles; the
  // terminal cost depends on x_N only. Rounding: a few ulps of the sum.
  CHECK(f1 - terminal > 0.0);
  CHECK(f2 - terminal == Approx(2.0 * (f1 - terminal)).epsilon(1e-12));
}

TEST_CASE("controller: the SQP mode's first step after reset is the open loop's first control", "[mpc]") {
  using Problem = cart_pole::CartPole<20>;
  using Nlp = ShootingNlp<Problem>;
  auto nlp = std::make_unique<Nlp>();
  Nlp::Vector guess;
  REQUIRE(nlp->initial_guess(guess));
  auto sqp = std::make_unique<OcpSqp<Nlp>>();
  const auto& open = sqp->solve(*nlp, guess);
  REQUIRE(open.solved());
  const double u0 = open.x[Nlp::control_index(0, 0)];
  REQUIRE(u0 == Approx(cart_pole::kForceMax));  // the swing-up starts at full force

  auto controller = std::make_unique<Controller<Problem>>();
  const Nlp::StateVec x0 = nlp->data().x0;
  controller->reset(x0, {});
  const auto r = controller->step(x0, {});
  REQUIRE(r.status == ControlStatus::kConverged);
  // The same optimum: at the bound the force is exact; off it, the
  // controller's 1e-6 KKT tolerance still gives 1e-8 after the warm step.
  CHECK(std::abs(r.u[0] - u0) <= 1e-8);
}
