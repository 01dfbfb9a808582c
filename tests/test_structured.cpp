// SPDX-License-Identifier: BSD-2-Clause
// The stage-wise QP subproblem (ocp/structured_subproblem.hpp) on the
// models with a fixed x0: its QP against the condensed QP's dense active
// set, the SQP on both paths from the same start to the same KKT point
// (structured_paths.hpp), and the controller on it.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "cart_pole/cart_pole.hpp"
#include "structured_paths.hpp"
#include "unicycle.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/integrator.hpp"

using namespace sailopt;
using namespace sailopt::test;

TEST_CASE("structured QP: the Riccati interior point gives the condensed QP's step (unicycle)", "[structured]") {
  auto nlp = std::make_unique<ShootingNlp<unicycle::Problem>>();
  typename ShootingNlp<unicycle::Problem>::Vector x;
  REQUIRE(nlp->initial_guess(x));
  const auto y = ShootingNlp<unicycle::Problem>::ConVector::Zero().eval();
  SECTION("elastic, at the guess (whose linearisation is infeasible)") { same_qp_step(*nlp, x, y, 10.0); }
  SECTION("plain, near the solution (the obstacle and bounds active)") {
    auto sqp = std::make_unique<CondensedSqp<ShootingNlp<unicycle::Problem>>>();
    const auto& r = sqp->solve(*nlp, x);
    REQUIRE(r.solved());
    same_qp_step(*nlp, (r.x + 1e-3 * decltype(r.x)::Ones()).eval(), r.y, 0.0);
  }
}

TEST_CASE("structured QP: the Riccati interior point gives the condensed QP's step (cart-pole N = 20)",
          "[structured]") {
  using Nlp = ShootingNlp<cart_pole::CartPole<20>>;
  auto nlp = std::make_unique<Nlp>();
  typename Nlp::Vector x;
  REQUIRE(nlp->initial_guess(x));
  same_qp_step(*nlp, x, Nlp::ConVector::Zero().eval(), 0.0);
}

TEST_CASE("structured SQP: unicycle, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<ShootingNlp<unicycle::Problem>>();
  same_kkt_point(*nlp, false);
}

TEST_CASE("structured SQP: cart-pole N = 20, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<ShootingNlp<cart_pole::CartPole<20>>>();
  same_kkt_point(*nlp);
}

TEST_CASE("structured SQP: cart-pole N = 80, the condensed path's KKT point", "[structured]") {
  auto nlp = std::make_unique<ShootingNlp<cart_pole::CartPole<80>>>();
  same_kkt_point(*nlp);
}

namespace {

// The cart-pole closed loop on the structured path, as
// examples/cart_pole/closed_loop.cpp on the condensed one: the plant is the
// model with ten RK4 steps per 50 ms period; over 3 s from hanging, the
// pole is up (|theta| <= 0.05 rad) for good from 1.5 s on (the example's
// own pass mark), and no step falls back.
template <ControllerMode kMode>
void swings_up_and_holds() {
  using Problem = cart_pole::CartPole<20>;
  using Nlp = ShootingNlp<Problem>;
  using C = Controller<Problem, kMode, StructuredSubproblem<Nlp>>;
  auto controller = std::make_unique<C>();
  const double period = controller->nlp().dt();
  typename C::StateVec x = controller->nlp().data().x0;
  controller->reset(x, {});
  const Problem plant;
  const Values<double, 0> none{};
  double up_from = 0.0;
  for (int k = 0; k < 60; ++k) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
    const auto r = controller->step(x, {});
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(true);
#endif
    INFO("step " << k << ": " << to_string(r.status));
    REQUIRE_FALSE(r.fallback);
    std::array<double, 4> xs{x[0], x[1], x[2], x[3]}, next{};
    const std::array<double, 1> u{r.u[0]};
    const auto f = [&](const std::array<double, 4>& z, std::array<double, 4>& zdot) {
      return plant.dynamics(Stage<0>{k, period, none}, z, u, zdot);
    };
    REQUIRE(rk4<10>(f, xs, period, next) == Problem::Status::kOk);
    x << next[0], next[1], next[2], next[3];
    if (std::abs(x[1]) > 0.05) up_from = (k + 1) * period;
  }
  CHECK(up_from <= 1.5);
}

}  // namespace

TEST_CASE("structured controller: the cart-pole (N = 20) swings up and holds, RTI mode", "[structured]") {
  swings_up_and_holds<ControllerMode::kRti>();
}

TEST_CASE("structured controller: the cart-pole (N = 20) swings up and holds, SQP mode", "[structured]") {
  swings_up_and_holds<ControllerMode::kSqp>();
}
