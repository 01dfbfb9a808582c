// SPDX-License-Identifier: BSD-2-Clause
// The cart-pole's receding-horizon controller on the target
// (cart_pole_loop.hpp: the model of examples/cart_pole, the loop of its
// closed_loop.cpp), the controller in SAILOPT_FW_SCALAR (double by default,
// or float): the condensed one at N = 20, or with SAILOPT_FW_STRUCTURED the
// structured one at N = 80. One JSON line per control step (step, status,
// iterations, instructions of the controller call, the force, theta after
// the step), the summary line, the footprint line, then DONE and PASS if the pole is upright
// (|theta| <= 0.05 rad) within 1.5 s and stays so to the end of the 3 s.
// With SAILOPT_FW_LOOP_STEPS, a short run: that many steps of the swing-up,
// PASS if each converged or reached its iteration cap.
#include <cstdint>

#include "board.hpp"
#include "cart_pole_loop.hpp"
#include "footprint.hpp"
#include "json_line.hpp"

namespace {

#ifndef SAILOPT_FW_SCALAR
#define SAILOPT_FW_SCALAR double
#endif
#ifdef SAILOPT_FW_STRUCTURED
using PoleController = cart_pole::StructuredSwingUpController<SAILOPT_FW_SCALAR>;
#else
using PoleController = cart_pole::SwingUpController<SAILOPT_FW_SCALAR>;
#endif

// Static storage: the controller's workspace, counted by the link-time RAM check.
PoleController controller;

void print_step(const cart_pole::LoopStep& r) {
  JsonLine line;
  line.integer("step", r.step)
      .text("status", sailopt::to_string(r.status))
      .integer("iterations", r.iterations)
      .integer("instructions", static_cast<std::int64_t>(r.cost))
      .number("force", r.force)
      .number("theta", r.theta);
  line.finish();
}

}  // namespace

int main() {
  board::stack_paint();
  board::instruction_counter_start();
  const auto clock = [] { return board::instruction_counter_read(); };
#ifdef SAILOPT_FW_LOOP_STEPS
  const cart_pole::LoopSummary s = cart_pole::run_swing_up(controller, clock, print_step, SAILOPT_FW_LOOP_STEPS);
  const bool loop_ok = s.plant_ok && s.failures == 0 && s.steps == SAILOPT_FW_LOOP_STEPS;
#else
  const cart_pole::LoopSummary s = cart_pole::run_swing_up(controller, clock, print_step);
  const bool loop_ok = s.swung_up();
#endif
  const std::size_t stack_peak = board::stack_peak_bytes();

  JsonLine line;
  line.text("summary", "mpc")
      .text("problem", "cart-pole")
      .integer("intervals", cart_pole::kIntervalsOf<PoleController>)
      .integer("steps", s.steps)
      .number("upright_after_s", s.upright_after_s)
      .number("theta_max_last_second", s.theta_max_last_second)
      .integer("iterations_median", s.iterations_median)
      .integer("iterations_max", s.iterations_max)
      .integer("instructions_max", static_cast<std::int64_t>(s.cost_max))
      .integer("instructions_median", static_cast<std::int64_t>(s.cost_median))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak))
      .integer("controller_bytes", static_cast<std::int64_t>(sizeof(PoleController)));
  line.finish();

  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) board::write("stack overflow\n");
  const bool footprint_ok = write_footprint(stack_peak);
  const bool ok = stack_ok && footprint_ok && loop_ok;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
