// SPDX-License-Identifier: BSD-2-Clause
// The cart-pole's receding-horizon controller on the target (the model of
// examples/cart_pole, the loop of its closed_loop.cpp): every 50 ms the
// controller solves the 1 s swing-up (N = 20) from the measured state and
// applies the first force; the plant is the same model with ten RK4 steps per
// period. One JSON line per control step (step, status, iterations,
// instructions of the controller call, theta after the step), the summary
// line, the footprint line, then DONE and PASS if the pole is upright
// (|theta| <= 0.05 rad) within 1.5 s and stays so to the end of the 3 s.
#include <array>
#include <cmath>
#include <cstdint>

#include "board.hpp"
#include "cart_pole.hpp"
#include "footprint.hpp"
#include "json_line.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"  // detail::median_of
#include "sailopt/ocp/controller.hpp"

namespace {

using Problem = cart_pole::CartPole<20>;
using PoleController = sailopt::Controller<Problem>;
constexpr int kSteps = 60;       // 3 s
constexpr int kPlantSteps = 10;  // RK4 steps of the plant per period

// Static storage: the controller's workspace, counted by the link-time RAM check.
PoleController controller;

}  // namespace

int main() {
  board::stack_paint();
  const double period = controller.nlp().dt();
  PoleController::StateVec x = controller.nlp().data().x0;
  controller.reset(x, {});
  const Problem plant;
  const sailopt::Values<double, 0> none{};
  std::array<std::uint64_t, kSteps> cost{};
  std::array<int, kSteps> iterations{};
  double up_from = 0.0, worst_last_second = 0.0;
  bool plant_ok = true;
  for (int k = 0; k < kSteps && plant_ok; ++k) {
    board::instruction_counter_start();
    const auto r = controller.step(x, {});
    cost[k] = board::instruction_counter_read();
    iterations[k] = r.iterations;
    std::array<double, 4> xs{x[0], x[1], x[2], x[3]}, next{};
    const std::array<double, 1> u{r.u[0]};
    const auto f = [&](const std::array<double, 4>& z, std::array<double, 4>& zdot) {
      return plant.dynamics(sailopt::Stage<0>{k, period, none}, z, u, zdot);
    };
    plant_ok = sailopt::rk4<kPlantSteps>(f, xs, period, next) == Problem::Status::kOk;
    x << next[0], next[1], next[2], next[3];
    const double t = (k + 1) * period;
    if (std::abs(x[1]) > 0.05) up_from = t;  // not yet up for good
    if (t > kSteps * period - 1.0 + 1e-9) worst_last_second = std::fmax(worst_last_second, std::abs(x[1]));
    JsonLine line;
    line.integer("step", k)
        .text("status", sailopt::to_string(r.status))
        .integer("iterations", r.iterations)
        .integer("instructions", static_cast<std::int64_t>(cost[k]))
        .number("force", r.u[0])
        .number("theta", x[1]);
    line.finish();
  }
  const std::size_t stack_peak = board::stack_peak_bytes();
  std::uint64_t cost_max = 0;
  int iterations_max = 0;
  for (int k = 0; k < kSteps; ++k) {
    cost_max = cost[k] > cost_max ? cost[k] : cost_max;
    iterations_max = iterations[k] > iterations_max ? iterations[k] : iterations_max;
  }

  JsonLine line;
  line.text("summary", "mpc")
      .text("problem", "cart-pole")
      .integer("steps", kSteps)
      .number("upright_after_s", up_from)
      .number("theta_max_last_second", worst_last_second)
      .integer("iterations_median", sailopt::detail::median_of(iterations, kSteps))
      .integer("iterations_max", iterations_max)
      .integer("instructions_max", static_cast<std::int64_t>(cost_max))
      .integer("instructions_median", static_cast<std::int64_t>(sailopt::detail::median_of(cost, kSteps)))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak))
      .integer("controller_bytes", static_cast<std::int64_t>(sizeof(PoleController)));
  line.finish();

  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) board::write("stack overflow\n");
  const bool footprint_ok = write_footprint(stack_peak);
  const bool ok = stack_ok && footprint_ok && plant_ok && up_from <= 1.5 && worst_last_second <= 0.05;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
