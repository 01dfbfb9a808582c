// SPDX-License-Identifier: BSD-2-Clause
// The cart-pole's receding-horizon loop (the model of examples/cart_pole,
// the loop of its closed_loop.cpp), shared by the firmware image and the
// host test that compares the two: every interval (50 ms at N = 20) the
// controller solves the 1 s swing-up from the measured state and applies the
// first force, for 3 s. The condensed controller at N = 20, and the
// structured one (ocp/structured_subproblem.hpp) at N = 80, the horizon whose
// condensed QP does not fit a microcontroller's RAM. The plant is the model
// in double, ten RK4 steps per period, whatever the controller computes in. No heap, no I/O: the caller passes a clock (any
// monotonic counter) and a sink that sees every step.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "cart_pole.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"  // detail::median_of
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/structured_subproblem.hpp"

namespace cart_pole {

inline constexpr int kLoopIntervals = 20;
inline constexpr int kStructuredLoopIntervals = 80;
inline constexpr int kLoopSeconds = 3;
template <int kN>
inline constexpr int kLoopSteps = kLoopSeconds * kN;  // one per interval of the 1 s horizon
inline constexpr int kPlantSteps = 10;  // RK4 steps of the plant per period
inline constexpr double kUpright = 0.05;  // rad: |theta| within this is upright

template <class Scalar>
using SwingUpController = sailopt::Controller<CartPole<kLoopIntervals, Scalar>>;
template <class Scalar>
using StructuredSwingUpController =
    sailopt::Controller<CartPole<kStructuredLoopIntervals, Scalar>, sailopt::ControllerMode::kSqp,
                        sailopt::StructuredSubproblem<sailopt::ShootingNlp<CartPole<kStructuredLoopIntervals, Scalar>>>>;

// N of a controller of CartPole<N>.
template <class Controller>
inline constexpr int kIntervalsOf = std::remove_cvref_t<decltype(std::declval<Controller&>().nlp())>::kN;

struct LoopStep {
  int step;
  sailopt::ControlStatus status;
  int iterations;
  std::uint64_t cost;  // clock ticks of the controller call
  double force;        // N, applied
  double theta;        // rad, the pole's angle after the step
};

struct LoopSummary {
  bool plant_ok = true;
  double upright_after_s = 0.0;  // s: upright from then to the end
  double theta_max_last_second = 0.0;
  int steps = 0;
  int failures = 0;  // steps whose status is neither converged nor at the iteration cap
  int iterations_median = 0, iterations_max = 0;
  std::uint64_t cost_median = 0, cost_max = 0;
  // Upright within 1.5 s and held to the end of the 3 s.
  bool swung_up() const { return plant_ok && upright_after_s <= 1.5 && theta_max_last_second <= kUpright; }
};

// Runs the loop of a controller of CartPole<N> from the problem's x0
// (hanging, at rest) for its 3 s, or its first max_steps steps;
// clock() -> std::uint64_t, sink(const LoopStep&).
template <class Controller, class Clock, class Sink>
LoopSummary run_swing_up(Controller& controller, Clock&& clock, Sink&& sink,
                         int max_steps = kLoopSteps<kIntervalsOf<Controller>>) {
  using Scalar = typename Controller::Scalar;
  constexpr int kN = kIntervalsOf<Controller>;
  constexpr int kSteps = kLoopSteps<kN>;
  constexpr double kPeriod = kHorizon / kN;  // s
  const CartPole<kN> plant;
  const sailopt::Values<double, 0> none{};
  const typename Controller::StateVec start = controller.nlp().data().x0;
  std::array<double, 4> x{start[0], start[1], start[2], start[3]};
  const auto measured = [&] { return typename Controller::StateVec(Scalar(x[0]), Scalar(x[1]), Scalar(x[2]), Scalar(x[3])); };
  controller.reset(measured(), {});
  // Narrow per-step records (3 s at N = 80 is 240 steps): a step's clock
  // ticks fit 32 bits (4e9 instructions would be seconds on the board) and
  // its iterations 8 (the controller's cap is far below 256).
  std::array<std::uint32_t, kSteps> cost{};
  std::array<std::uint8_t, kSteps> iterations{};
  LoopSummary sum;
  int& steps = sum.steps;
  for (int k = 0; k < kSteps && k < max_steps && sum.plant_ok; ++k, ++steps) {
    const std::uint64_t t0 = clock();
    const auto r = controller.step(measured(), {});
    cost[k] = static_cast<std::uint32_t>(clock() - t0);
    iterations[k] = static_cast<std::uint8_t>(r.iterations);
    if (r.status != sailopt::ControlStatus::kConverged && r.status != sailopt::ControlStatus::kIterationCap) ++sum.failures;
    const std::array<double, 1> u{double(r.u[0])};
    const auto f = [&](const std::array<double, 4>& z, std::array<double, 4>& zdot) {
      return plant.dynamics(sailopt::Stage<0>{k, kPeriod, none}, z, u, zdot);
    };
    std::array<double, 4> next{};
    sum.plant_ok = sailopt::rk4<kPlantSteps>(f, x, kPeriod, next) == CartPole<kN>::Status::kOk;
    x = next;
    const double t = (k + 1) * kPeriod;
    if (std::abs(x[1]) > kUpright) sum.upright_after_s = t;  // not yet up for good
    if (t > kLoopSeconds - 1.0 + 1e-9) sum.theta_max_last_second = std::fmax(sum.theta_max_last_second, std::abs(x[1]));
    sink(LoopStep{k, r.status, r.iterations, cost[k], u[0], x[1]});
  }
  for (int k = 0; k < steps; ++k) {
    sum.cost_max = cost[k] > sum.cost_max ? cost[k] : sum.cost_max;
    sum.iterations_max = iterations[k] > sum.iterations_max ? iterations[k] : sum.iterations_max;
  }
  sum.iterations_median = sailopt::detail::median_of(iterations, steps);
  sum.cost_median = sailopt::detail::median_of(cost, steps);
  return sum;
}

}  // namespace cart_pole
