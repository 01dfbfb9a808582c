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
