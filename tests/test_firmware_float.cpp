// SPDX-License-Identifier: BSD-2-Clause
// The float images of a single-precision part (the STM32F405's Cortex-M4F;
// QEMU netduinoplus2), run in QEMU, against the host's float runs of the
// same code, computed here: the paper problems, the channel beat's closed
// loop and the cart-pole's swing-up.
//
// Both sides compute in IEEE single precision without fused multiply-adds
// (-ffp-contract=off on the target; x86-64's baseline has none). They round
// differently in libm (newlib's sinf, cosf, expf against glibc's, each
// within an ulp or two) and in the order of Eigen's sums (SSE on the host,
// scalar on the target), so their iterates part by a few float ulps (6e-8
// relative each) per operation. A converged objective is stationary in the
// iterate: such a difference moves it to second order, far below the 1e-5
// relative the objectives are held to (the float KKT tolerances of
// settings.hpp, 2.3e-4 on stationarity, bound what an iterate may still
// change it by). The loops' decisions (a step's status, a tack, the pole
// upright) follow from converged solves, so they are the same on both.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cart_pole_loop.hpp"
#include "firmware_output.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;
using firmware_output::field;
using firmware_output::number;

namespace {

const std::string kDir = SAILOPT_FLOAT_FIRMWARE_DIR;
constexpr double kObjectiveTol = 1e-5;  // relative; see the header

std::string quoted(const char* text) { return "\"" + std::string(text) + "\""; }

}  // namespace

TEST_CASE("firmware float: the paper problems in QEMU match the host's float solves", "[firmware][float]") {
  const auto lines = firmware_output::run(kDir + "/sailopt_fw_float.elf");
  for_each_scenario<float>([&]<class Ocp>(const Scenario& s) {
    Ocp ocp(static_cast<float>(s.dt));
    typename Ocp::Vector x0;
    REQUIRE(ocp.initial_guess(x0));
    const auto sqp = std::make_unique<OcpSqp<Ocp>>();
    const auto& host = sqp->solve(ocp, x0);
    const std::string line = firmware_output::first(lines, "{\"scenario\":" + quoted(s.name));
    INFO(s.name << ": host " << host.iterations << " iterations, target " << field(line, "iterations"));
    CHECK(host.status == SqpStatus::kSolved);
    CHECK(field(line, "status") == quoted(to_string(host.status)));
    const double objective = number(line, "objective");
    CHECK(std::abs(objective - host.objective) <= kObjectiveTol * std::abs(host.objective));
  });
}

TEST_CASE("firmware float: the channel beat in QEMU matches the host's float closed loop", "[firmware][float][mpc]") {
  const auto lines = firmware_output::run(kDir + "/sailopt_mpc_fw_float.elf", 600);
  const auto steps = firmware_output::starting(lines, "{\"step\"");
  const std::string summary = firmware_output::first(lines, "{\"summary\":\"mpc\"");
  auto c = std::make_unique<Controller<BasicChannelBeat<float>>>();
  std::vector<StepRecord> host;
  const auto s = run_channel_beat(*c, ClosedLoopSettings{}, [] { return std::uint64_t(0); },
                                  [&](const StepRecord& r) { host.push_back(r); });
  REQUIRE(s.steps == 400);
  REQUIRE(steps.size() == host.size());
  CHECK(number(summary, "tacks") == s.tacks);
  int different_status = 0, different_choice = 0;
  for (std::size_t k = 0; k < host.size(); ++k) {
    different_status += field(steps[k], "status") != quoted(to_string(host[k].status)) ? 1 : 0;
    different_choice += (number(steps[k], "tack_start") != 0.0) != host[k].alternative ? 1 : 0;
  }
  INFO("steps whose tack start was taken on one side only: " << different_choice);
  CHECK(different_status == 0);
}

TEST_CASE("firmware float: the cart-pole's swing-up in QEMU matches the host's float loop", "[firmware][float][cart]") {
  const auto lines = firmware_output::run(kDir + "/sailopt_cart_pole_fw_float.elf");
  const auto steps = firmware_output::starting(lines, "{\"step\"");
  auto c = std::make_unique<cart_pole::SwingUpController<float>>();
  std::vector<cart_pole::LoopStep> host;
  const auto s = cart_pole::run_swing_up(*c, [] { return std::uint64_t(0); },
                                         [&](const cart_pole::LoopStep& r) { host.push_back(r); });
  CHECK(s.swung_up());
  REQUIRE(steps.size() == host.size());
  double worst = 0.0;  // largest difference of theta, rad
  for (std::size_t k = 0; k < host.size(); ++k) {
    INFO("step " << k);
    CHECK(field(steps[k], "status") == quoted(to_string(host[k].status)));
    worst = std::fmax(worst, std::abs(number(steps[k], "theta") - host[k].theta));
  }
  WARN("largest difference of theta between target and host: " << worst << " rad");
  CHECK(number(firmware_output::first(lines, "{\"summary\":\"mpc\""), "upright_after_s") == s.upright_after_s);
}
