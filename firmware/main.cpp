// SPDX-License-Identifier: BSD-2-Clause
// The firmware: solves the paper's three problems with lib's SQP from the
// paper's initial guesses (its appendix), one JSON line each, measured by the
// board's instruction counter and painted stack, then DONE and PASS or FAIL.
// The solves compute in SAILOPT_FW_SCALAR (double by default, or float).
// Built with SAILOPT_PHASE_PROFILE=1 (image sailopt_profile_fw) each line
// also has "phases": the instructions per phase (phase_profile.hpp).
#include <cstdint>
#include <type_traits>

#include "board.hpp"
#include "footprint.hpp"
#include "json_line.hpp"
#include "phase_profile.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

#ifndef SAILOPT_PHASE_PROFILE
#define SAILOPT_PHASE_PROFILE 0
#endif
#ifndef SAILOPT_FW_SCALAR
#define SAILOPT_FW_SCALAR double
#endif

namespace {

using namespace sailopt;

using Real = SAILOPT_FW_SCALAR;
constexpr bool kPhaseProfile = SAILOPT_PHASE_PROFILE != 0;
// The NLP and the solver of a scenario, wrapped for the profile if it is on.
template <class Ocp>
using Nlp = std::conditional_t<kPhaseProfile, profile::ProfiledNlp<Ocp>, Ocp>;
template <class Ocp>
using Solver = std::conditional_t<kPhaseProfile, Sqp<Nlp<Ocp>, profile::ProfiledSubproblem<Nlp<Ocp>>>, OcpSqp<Ocp>>;

struct Outcome {
  SqpStatus status;
  ModelStatus model_status;
  int iterations;
  Real objective, vmg;
  BasicKktResiduals<Real> kkt;
};

// One cold solve. The solver's workspace lives in this frame, so the peak
// stack of the image is that of its largest problem, not the sum of all three.
// noinline keeps the whole solve between the two counter reads.
template <class Ocp>
[[gnu::noinline]] Outcome solve(const Scenario& s) {
  Nlp<Ocp> ocp(static_cast<Real>(s.dt));
  typename Ocp::Vector x0;
  if (!ocp.initial_guess(x0)) {
    return {SqpStatus::kEvaluationFailure, ocp.last_eval_status(), 0, Real(0), Real(0), {}};
  }
  Solver<Ocp> sqp;
  const auto& r = sqp.solve(ocp, x0);
  return {r.status, ocp.last_eval_status(), r.iterations, r.objective, vmg(ocp, r.x), r.kkt};
}

// "phases": instructions per phase, the rest of the solve, the QP attempts.
void write_phases(JsonLine& line, std::uint64_t total) {
  line.begin("phases");
  std::uint64_t rest = total;
  for (int p = 0; p < profile::kPhases; ++p) {
    line.integer(profile::kPhaseNames[p], static_cast<std::int64_t>(profile::counts.instructions[p]));
    rest -= profile::counts.instructions[p];
  }
  line.integer("rest", static_cast<std::int64_t>(rest))
      .integer("qp_calls", profile::counts.qp_calls)
      .integer("qp_non_convex", profile::counts.qp_non_convex)
      .integer("qp_non_convex_instructions", static_cast<std::int64_t>(profile::counts.qp_non_convex_instructions))
      .end();
  // The steps inside the QP and the condensing: [instructions, entries].
  line.begin("steps");
  for (int p = 0; p < sailopt::kProbePoints; ++p) {
    line.begin(profile::kStepNames[p])
        .integer("instructions", static_cast<std::int64_t>(profile::steps.instructions[p]))
        .integer("calls", profile::steps.calls[p])
        .end();
  }
  line.end();
}

// One solve's line; stack_peak gets the solve's peak stack.
template <class Ocp>
bool run(const Scenario& s, std::size_t& stack_peak) {
  board::stack_paint();
  if constexpr (kPhaseProfile) profile::reset();
  board::instruction_counter_start();
  const Outcome out = solve<Ocp>(s);
  const std::uint64_t instructions = board::instruction_counter_read();
  stack_peak = board::stack_peak_bytes();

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
      .integer("solver_bytes", static_cast<std::int64_t>(sizeof(Solver<Ocp>)));
  if constexpr (kPhaseProfile) write_phases(line, instructions);
  line.finish();

  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) board::write("stack overflow\n");
  return out.status == SqpStatus::kSolved && stack_ok;
}

}  // namespace

int main() {
  bool ok = true;
  std::size_t deepest = 0;
  for_each_scenario<Real>([&]<class Ocp>(const Scenario& s) {
    std::size_t stack_peak = 0;
    ok = run<Ocp>(s, stack_peak) && ok;
    deepest = stack_peak > deepest ? stack_peak : deepest;
  });
  ok = write_footprint(deepest) && ok;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
