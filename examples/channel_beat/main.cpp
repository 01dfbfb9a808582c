// SPDX-License-Identifier: BSD-2-Clause
// The sailboat beats to windward in a 40 m channel for 120 s: every 0.3 s the
// receding-horizon controller (full SQP mode) plans 10 steps ahead from the
// measured state and the measured wind, and the first control is applied to
// a finer simulation of the boat in a gusting, shifting wind.
#include <cstdint>
#include <cstdio>
#include <memory>

#include "sailopt/models/sailboat/closed_loop.hpp"

int main() {
  using namespace sailopt;
  using Mpc = Controller<ChannelBeat, ControllerMode::kSqp>;
  auto controller = std::make_unique<Mpc>(ChannelBeat{}, ControllerSettings{});  // large: not on the stack
  const ClosedLoopSettings loop{};  // 400 steps, the seeded wind, the plant 10 RK4 steps per period
  const auto no_clock = [] { return std::uint64_t{0}; };
  int worst_iterations = 0;
  const ClosedLoopSummary s = run_channel_beat(*controller, loop, no_clock, [&](const StepRecord& r) {
    if (r.iterations > worst_iterations) worst_iterations = r.iterations;
  });
  std::printf("steps = %d\ntacks = %d\nfallbacks = %d\n", s.steps, s.tacks, s.fallbacks);
  std::printf("average vmg = %.4f m/s\nmax channel excursion = %.3f m\nworst step = %d SQP iterations\n",
              s.average_vmg, s.max_channel_excursion_m, worst_iterations);
  return s.plant_failed ? 1 : 0;
}
