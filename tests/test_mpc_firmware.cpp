// The controller firmware in QEMU against the host's closed loop: the same
// 400 steps, and the plant's state after each step within 1e-6 relative
// (issue 11). Measured: 3.1e-11 at worst. The two builds round differently
// (newlib's against glibc's sin, cos, exp; Eigen's SSE2 reductions on the
// host against scalar sums on the Cortex-M7; no fused multiply-adds on
// either, -ffp-contract=off in cross/arm-none-eabi.cmake); the host alone
// built with -DEIGEN_DONT_VECTORIZE differs from itself by 6.6e-12, growing
// from 1e-14 over the run alike. Each step converges and the tack start
// counts only when converged, so no choice flips on rounding. (Before, the
// first step's solve stopped at its iteration cap and the target differed
// by 5e-6 from the first step on; with capped tack starts accepted, host
// and target chose differently at one step.)
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sailopt/models/sailboat/closed_loop.hpp"

using namespace sailopt;

namespace {
std::vector<std::string> firmware_lines() {
  const std::string command = std::string("SAILOPT_QEMU_TIMEOUT=900 ") + SAILOPT_QEMU_RUNNER + " " + SAILOPT_MPC_FIRMWARE_ELF;
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::vector<std::string> lines;
  char buffer[1024];
  while (std::fgets(buffer, sizeof buffer, pipe)) lines.emplace_back(buffer);
  REQUIRE(pclose(pipe) == 0);
  return lines;
}
double field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}
}  // namespace

TEST_CASE("mpc firmware: the closed loop in QEMU follows the host's", "[mpc][firmware]") {
  const auto lines = firmware_lines();
  auto c = std::make_unique<Controller<ChannelBeatNlp>>();
  std::vector<StepRecord> host;
  const auto s = run_channel_beat(*c, ClosedLoopSettings{}, [] { return std::uint64_t(0); },
                                  [&](const StepRecord& r) { host.push_back(r); });
  REQUIRE(s.steps == 400);
  int first_beyond = -1;
  double worst = 0.0;
  std::size_t k = 0;
  for (const std::string& line : lines) {
    if (line.rfind("{\"step\"", 0) != 0) continue;
    REQUIRE(k < host.size());
    const char* keys[5] = {"gamma", "px", "py", "vx", "vy"};
    for (int j = 0; j < 5; ++j) {
      const double ref = host[k].x[j];
      const double rel = std::abs(field(line, keys[j]) - ref) / std::max(1.0, std::abs(ref));
      worst = std::max(worst, rel);
      if (rel > 1e-6 && first_beyond < 0) first_beyond = static_cast<int>(k);
    }
    ++k;
  }
  CHECK(k == host.size());
  WARN("largest relative state difference " << worst << ", first step beyond 1e-6: " << first_beyond);
  CHECK(first_beyond == -1);
}
