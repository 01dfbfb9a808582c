// SPDX-License-Identifier: BSD-2-Clause
// The controller firmware: the 120 s closed loop of the channel
// beat on the target, plant and controller both, the same code as the
// host's `sailopt mpc` (models/sailboat/closed_loop.hpp). One JSON line per
// control step (step, status, iterations, instructions of the controller
// call, and the plant's state after the step for the host comparison), then
// the summary line, DONE and PASS or FAIL. The controller computes in
// SAILOPT_FW_SCALAR (double by default, or float), the plant in double.
// SAILOPT_MPC_RTI builds the real-time-iteration variant.
#include <cstdint>

#include "board.hpp"
#include "footprint.hpp"
#include "json_line.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"

namespace {

using namespace sailopt;

#ifndef SAILOPT_FW_SCALAR
#define SAILOPT_FW_SCALAR double
#endif
using Task = BasicChannelBeat<SAILOPT_FW_SCALAR>;
#ifdef SAILOPT_MPC_RTI
using MpcController = Controller<Task, ControllerMode::kRti>;
constexpr const char* kMode = "rti";
#else
using MpcController = Controller<Task, ControllerMode::kSqp>;
constexpr const char* kMode = "sqp";
#endif

// Static storage: the controller's workspace is most of the image's RAM,
// and counted by the link-time RAM check.
MpcController controller;

void print_step(const StepRecord& r) {
  JsonLine line;
  line.integer("step", r.step)
      .text("status", to_string(r.status))
      .integer("iterations", r.iterations)
      .integer("warm_iterations", r.warm_iterations)
      .integer("tack_start", r.alternative ? 1 : 0)
      .integer("instructions", static_cast<std::int64_t>(r.cost))
      .integer("feedback_instructions", static_cast<std::int64_t>(r.feedback_cost))
      .number("gamma", r.x[kGamma])
      .number("px", r.x[kPx])
      .number("py", r.x[kPy])
      .number("vx", r.x[kVx])
      .number("vy", r.x[kVy]);
  line.finish();
}

}  // namespace

int main() {
  board::stack_paint();
  board::instruction_counter_start();
  const auto clock = [] { return board::instruction_counter_read(); };
  const ClosedLoopSettings settings{};
  const ClosedLoopSummary s = run_channel_beat(controller, settings, clock, print_step);
  const std::size_t stack_peak = board::stack_peak_bytes();

  JsonLine line;
  line.text("summary", "mpc")
      .text("mode", kMode)
      .integer("steps", s.steps)
      .integer("tacks", s.tacks)
      .number("distance_to_windward_m", s.distance_to_windward_m)
      .number("average_vmg", s.average_vmg)
      .number("max_channel_excursion_m", s.max_channel_excursion_m)
      .integer("fallbacks", s.fallbacks)
      .integer("tack_starts_taken", s.alternatives)
      .integer("iterations_median", s.iterations_median)
      .integer("iterations_max", s.iterations_max)
      .integer("instructions_max", static_cast<std::int64_t>(s.cost_max))
      .integer("instructions_median", static_cast<std::int64_t>(s.cost_median))
      .integer("feedback_instructions_max", static_cast<std::int64_t>(s.feedback_cost_max))
      .integer("feedback_instructions_median", static_cast<std::int64_t>(s.feedback_cost_median))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak))
      .integer("controller_bytes", static_cast<std::int64_t>(sizeof(MpcController)));
  line.finish();

  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) board::write("stack overflow\n");
  const bool footprint_ok = write_footprint(stack_peak);
  const bool ok = stack_ok && footprint_ok && !s.plant_failed && s.steps == settings.steps;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
