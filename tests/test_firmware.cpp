// SPDX-License-Identifier: BSD-2-Clause
// The firmware image, run in QEMU, against the host build of the same
// solver: every scenario solved, the same iteration count, and the same
// objective to 1e-9 relative (different compilers and libm).
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "instances.hpp"
#include "solvers.hpp"

using namespace sailopt;

namespace {

std::string run_firmware() {
  const std::string command = std::string(SAILOPT_QEMU_RUNNER) + " " + SAILOPT_FIRMWARE_ELF;
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  REQUIRE(pclose(pipe) == 0);  // the image's exit status: 0 only after PASS
  return out;
}

// The value after "key": in the JSON line of `scenario`.
std::string field(const std::string& out, const std::string& scenario, const std::string& key) {
  const std::size_t line = out.find("{\"scenario\":\"" + scenario + "\"");
  REQUIRE(line != std::string::npos);
  const std::size_t end = out.find('\n', line);
  const std::size_t at = out.find("\"" + key + "\":", line);
  REQUIRE(at < end);
  const std::size_t begin = at + key.size() + 3;
  return out.substr(begin, out.find_first_of(",}", begin) - begin);
}

}  // namespace

TEST_CASE("firmware: the image in QEMU matches the host solves") {
  const std::string out = run_firmware();
  CHECK(out.find("DONE\nPASS") != std::string::npos);
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    REQUIRE(start);
    const SolveReport host = run_sqp<Ocp>(s, *start).report;
    INFO(s.name);
    CHECK(field(out, s.name, "status") == "\"solved\"");
    CHECK(std::stoi(field(out, s.name, "iterations")) == host.iterations);
    const double objective = std::strtod(field(out, s.name, "objective").c_str(), nullptr);
    CHECK(std::abs(objective - host.objective) <= 1e-9 * std::abs(host.objective));
  });
}
