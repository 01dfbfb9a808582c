// SPDX-License-Identifier: BSD-2-Clause
// The channel beat's closed loop with a float controller (the float
// defaults of BasicControllerSettings, no tuning) against the double one,
// whose own targets test_mpc.cpp checks (4 tacks, 85% of the close-hauled
// VMG, in the channel). The plant is the same double model in both.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <memory>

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

TEST_CASE("float: the channel-beat closed loop tacks as often as double, VMG within 2%, in the channel", "[float]") {
  const auto d = channel_beat<double>();
  const auto f = channel_beat<float>();
  INFO("float: " << f.tacks << " tacks, vmg " << f.average_vmg << ", excursion " << f.max_channel_excursion_m
                 << " m, " << f.fallbacks << " fallbacks, iterations median " << f.iterations_median << " max "
                 << f.iterations_max << "; double: " << d.tacks << " tacks, vmg " << d.average_vmg);
  REQUIRE(d.steps == sailopt::ClosedLoopSettings::kMaxSteps);
  CHECK(f.steps == d.steps);
  CHECK_FALSE(f.plant_failed);
  CHECK(f.tacks >= d.tacks);
  CHECK(std::abs(f.average_vmg - d.average_vmg) <= 0.02 * d.average_vmg);
  CHECK(f.max_channel_excursion_m == 0.0);
}

// The positions grow along the beat (p_x to ~540 m), and a continuity row
// F(x_i, u_i) - x_{i+1} of p_x beyond 256 m is a multiple of float's ulp
// there, 3e-5, above the float feasibility tolerance (2.3e-5). The SQP's
// feasibility test allows for that rounding (sqp.hpp, "Termination"), so
// the warm steps far upwind converge as fast as near the start: within 3
// SQP iterations on at least 90% of the steady steps (the controller's
// claim for steady sailing, BasicControllerSettings), on both halves. A
// test held to the plain tolerance instead leaves 28% of the far half's
// steady steps within 3 and 8 steps at the iteration cap.
TEST_CASE("float: the channel beat's warm steps converge as fast beyond 256 m upwind as near the start", "[float]") {
  using C = sailopt::Controller<sailopt::BasicChannelBeat<float>>;
  const auto c = std::make_unique<C>();
  sailopt::WarmStartCounts near, far;
  sailopt::StepRecord before{};
  int far_capped = 0;
  const auto s = sailopt::run_channel_beat(*c, sailopt::ClosedLoopSettings{}, [] { return std::uint64_t{0}; },
                                           [&](const sailopt::StepRecord& r) {
                                             const bool beyond = r.x[sailopt::kPx] > 256.0;
                                             if (r.step > 0) (beyond ? far : near).add(before, r);
                                             if (beyond && r.status == sailopt::ControlStatus::kIterationCap) ++far_capped;
                                             before = r;
                                           });
  INFO("near the start " << near.within_three << " of " << near.steady << " steady steps within 3 iterations; beyond 256 m "
                         << far.within_three << " of " << far.steady << ", " << far_capped << " steps at the cap");
  REQUIRE(s.steps == sailopt::ClosedLoopSettings::kMaxSteps);
  REQUIRE(near.steady >= 100);
  REQUIRE(far.steady >= 100);
  CHECK(near.within_three >= 0.9 * near.steady);
  CHECK(far.within_three >= 0.9 * far.steady);
}
