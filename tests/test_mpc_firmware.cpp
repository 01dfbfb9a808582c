// SPDX-License-Identifier: BSD-2-Clause
// The controller firmware in QEMU against the host's closed loop: the same
// 400 steps, and the plant's state after each step within 1e-6 relative
// until the two runs make a different choice of plan at a step:
// one takes the tack start and the other does not. The two builds round
// differently (newlib's against glibc's sin, cos, exp; Eigen's SSE2
// reductions on the host against scalar sums on the Cortex-M7; no fused
// multiply-adds on either, -ffp-contract=off in cross/arm-none-eabi.cmake);
// the host alone built with -DEIGEN_DONT_VECTORIZE differs from itself by
// 6.6e-12, growing from 1e-14 over the run alike. Every warm solve
// converges, so rounding moves the plan by its last bits only. The tack
// start is taken only when converged, but it runs at most
// alternative_max_iterations per step and is continued from its capped
// iterate at the next step, and that iterate depends on rounding through
// its path (a line-search trial or a convexification attempt decided by a
// hair), so the step at which it converges can differ by one or two
// between host and target (the states agree within about 1e-9 up to that
// step). The test fails on any difference beyond 1e-6 before such a step,
// and on a run whose choices agree but whose states part.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "firmware_output.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"

using namespace sailopt;
using firmware_output::number;

TEST_CASE("mpc firmware: the closed loop in QEMU follows the host's", "[mpc][firmware]") {
  const auto lines = firmware_output::starting(firmware_output::run(SAILOPT_MPC_FIRMWARE_ELF, 900), "{\"step\"");
  auto c = std::make_unique<Controller<ChannelBeat>>();
  std::vector<StepRecord> host;
  const auto s = run_channel_beat(*c, ClosedLoopSettings{}, [] { return std::uint64_t(0); },
                                  [&](const StepRecord& r) { host.push_back(r); });
  REQUIRE(s.steps == 400);
  int first_beyond = -1, first_choice = -1;
  double worst = 0.0;  // before the first different choice
  std::size_t k = 0;
  for (const std::string& line : lines) {
    REQUIRE(k < host.size());
    const bool tack_start = number(line, "tack_start") != 0.0;
    if (first_choice < 0 && tack_start != host[k].alternative) first_choice = static_cast<int>(k);
    const char* keys[5] = {"gamma", "px", "py", "vx", "vy"};
    for (int j = 0; j < 5; ++j) {
      const double ref = host[k].x[j];
      const double rel = std::abs(number(line, keys[j]) - ref) / std::max(1.0, std::abs(ref));
      if (first_choice < 0) worst = std::max(worst, rel);
      if (rel > 1e-6 && first_beyond < 0) first_beyond = static_cast<int>(k);
    }
    ++k;
  }
  CHECK(k == host.size());
  WARN("largest relative state difference before the first different choice " << worst
       << "; first different choice at step " << first_choice << ", first state beyond 1e-6 at step "
       << first_beyond << " (-1: none)");
  CHECK(worst <= 1e-6);
  if (first_beyond >= 0) CHECK((first_choice >= 0 && first_beyond >= first_choice));
}
