// The firmware: solves the paper's three problems with lib's SQP from the
// paper's initial guesses (SPEC.md), one JSON line each, measured by the
// board's instruction counter and painted stack, then DONE and PASS or FAIL.
#include <cstdint>

#include "board.hpp"
#include "json_line.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace {

using namespace sailopt;

struct Outcome {
  SqpStatus status;
  ModelStatus model_status;
  int iterations;
  double objective, vmg;
  KktResiduals kkt;
};

// One cold solve. The solver's workspace lives in this frame, so the peak
// stack of the image is that of its largest problem, not the sum of all three.
// noinline keeps the whole solve between the two counter reads.
template <class Ocp>
[[gnu::noinline]] Outcome solve(const Scenario& s) {
  Ocp ocp(s.dt);
  typename Ocp::Vector x0;
  if (!ocp.initial_guess(x0)) {
    return {SqpStatus::kEvaluationFailure, ocp.last_eval_status(), 0, 0.0, 0.0, {}};
  }
  OcpSqp<Ocp> sqp;
  const auto& r = sqp.solve(ocp, x0);
  return {r.status, ocp.last_eval_status(), r.iterations, r.objective, vmg(ocp, r.x), r.kkt};
}

template <class Ocp>
bool run(const Scenario& s) {
  board::stack_paint();
  board::instruction_counter_start();
  const Outcome out = solve<Ocp>(s);
  const std::uint64_t instructions = board::instruction_counter_read();
  const std::size_t stack_peak = board::stack_peak_bytes();

  JsonLine line;
  line.text("scenario", s.name)
      .integer("N", Ocp::kN)
      .number("dt", s.dt)
      .text("solver", "sqp")
      .text("status", to_string(out.status));
  if (out.status == SqpStatus::kEvaluationFailure) line.text("model_status", to_string(out.model_status));
  line.integer("iterations", out.iterations)
      .number("objective", out.objective)
      .number("vmg", out.vmg)
      .begin("kkt")
      .number("stationarity", out.kkt.stationarity)
      .number("feasibility", out.kkt.feasibility)
      .number("complementarity", out.kkt.complementarity)
      .end()
      .integer("instructions", static_cast<std::int64_t>(instructions))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak))
      .integer("solver_bytes", static_cast<std::int64_t>(sizeof(OcpSqp<Ocp>)));
  line.finish();

  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) board::write("stack overflow\n");
  return out.status == SqpStatus::kSolved && stack_ok;
}

}  // namespace

int main() {
  bool ok = true;
  for_each_scenario([&]<class Ocp>(const Scenario& s) { ok = run<Ocp>(s) && ok; });
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
