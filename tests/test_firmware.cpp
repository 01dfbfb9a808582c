// SPDX-License-Identifier: BSD-2-Clause
// The firmware image, run in QEMU, against the host build of the same
// solver: every scenario solved, the same iteration count, and the same
// objective to 1e-9 relative (different compilers and libm).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "firmware_output.hpp"
#include "paper_sqps.hpp"
#include "solvers.hpp"

using namespace sailopt;

TEST_CASE("firmware: the image in QEMU matches the host solves") {
  const auto lines = firmware_output::run(SAILOPT_FIRMWARE_ELF);
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    REQUIRE(start);
    const SolveReport host = run_sqp<Ocp>(s, *start).report;
    INFO(s.name);
    const std::string line = firmware_output::first(lines, "{\"scenario\":\"" + std::string(s.name) + "\"");
    CHECK(firmware_output::field(line, "status") == "\"solved\"");
    CHECK(std::stoi(firmware_output::field(line, "iterations")) == host.iterations);
    const double objective = firmware_output::number(line, "objective");
    CHECK(std::abs(objective - host.objective) <= 1e-9 * std::abs(host.objective));
  });
}
