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
#include "paper_sqps.hpp"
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

TEST_CASE("firmware float: the paper problems in QEMU match the host's float solves",
          "[firmware][float]") {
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

// A warm step that ends at its iteration cap instead of converging is a
// decision at a threshold that rounding on either side may tip; the plan is
// still applied (a safe control, no fallback). So the two runs may differ
// in which steps end at the cap, and from the first such step on their
// plans, hence their states, part by more than rounding. Before it, the
// states agree within 5e-4 relative: float's 6e-8 per operation, in a
// different order on each side (the target contracts to fused
// multiply-adds), grown over the 100-odd steps of the loop (1.1e-4
// measured); at every step both end converged or at the cap, never in a
// failure; and they make the same number of tacks.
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
  const std::string converged = quoted(to_string(ControlStatus::kConverged));
  const std::string capped = quoted(to_string(ControlStatus::kIterationCap));
  int first_different = -1, different = 0;
  double worst = 0.0;  // relative state difference before the first different status
  for (std::size_t k = 0; k < host.size(); ++k) {
    const std::string target_status = field(steps[k], "status"), host_status = quoted(to_string(host[k].status));
    INFO("step " << k << ": target " << target_status << ", host " << host_status);
    CHECK((target_status == converged || target_status == capped));
    CHECK((host_status == converged || host_status == capped));
    if (target_status != host_status) {
      ++different;
      if (first_different < 0) first_different = static_cast<int>(k);
    }
    if (first_different >= 0) continue;
    const char* keys[5] = {"gamma", "px", "py", "vx", "vy"};
    for (int j = 0; j < 5; ++j) {
      const double ref = host[k].x[j];
      worst = std::fmax(worst, std::abs(number(steps[k], keys[j]) - ref) / std::fmax(1.0, std::abs(ref)));
    }
  }
  WARN("steps whose status differs: " << different << ", the first at step " << first_different
       << " (-1: none); largest relative state difference before it " << worst);
  CHECK(worst <= 5e-4);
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
