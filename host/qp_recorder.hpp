// SPDX-License-Identifier: BSD-2-Clause
// The QPs that sailopt's SQP and controller actually solve, recorded: the
// paper problems (`sailopt paper`) and the channel beat's closed loop
// (`sailopt mpc`, `sailopt mpc --rti`). RecordingSubproblem is the condensed
// subproblem with a QP type that keeps a copy of each problem it is given,
// with the settings and the warm-start working set of that call, so a
// benchmark or a test can solve the same QPs again, cold and warm. A QP
// that failed its convexity test (the SQP then convexifies and asks again)
// is not kept: it is never solved.
#pragma once

#include <memory>
#include <vector>

#include "sailopt/core/qp.hpp"
#include "sailopt/models/sailboat/closed_loop.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/solver.hpp"

namespace sailopt {

template <class QpSolverType>
struct RecordedQp {
  using Solver = QpSolverType;
  typename Solver::Problem problem;
  QpSettings settings;
  typename Solver::WorkingSet warm_start;
  bool has_warm_start;
  QpStatus status;  // of the recorded solve
};

// The solver type the subproblem declares, with solve() recording its input.
template <class Base>
class RecordingQp : public Base {
 public:
  using Record = RecordedQp<Base>;
  static std::vector<Record>& records() {
    static std::vector<Record> store;
    return store;
  }
  [[nodiscard]] const typename Base::Result& solve(const typename Base::Problem& qp, const QpSettings& settings = {},
                                                   const typename Base::WorkingSet* warm_start = nullptr) {
    const auto& out = Base::solve(qp, settings, warm_start);
    if (out.status != QpStatus::kNonConvex) {
      records().push_back({qp, settings, {}, warm_start != nullptr, out.status});
      if (warm_start != nullptr) records().back().warm_start = *warm_start;
    }
    return out;
  }
};

template <class Nlp>
struct RecordingSubproblem : CondensedSubproblem<Nlp> {
  using Qp = RecordingQp<typename CondensedSubproblem<Nlp>::Qp>;
};

// The QPs of one SQP solve of a paper problem from the paper's guess.
template <class Ocp>
std::vector<RecordedQp<typename CondensedSubproblem<Ocp>::Qp>> record_paper_qps(const Scenario& s) {
  using Qp = typename RecordingSubproblem<Ocp>::Qp;
  Qp::records().clear();
  Ocp ocp(s.dt);
  typename Ocp::Vector x0;
  auto sqp = std::make_unique<Sqp<Ocp, RecordingSubproblem<Ocp>>>();  // large workspace: not on the stack
  if (ocp.initial_guess(x0)) (void)sqp->solve(ocp, x0);
  return std::move(Qp::records());
}

// The QPs of the channel beat's closed loop (ClosedLoopSettings' defaults,
// as `sailopt mpc [--rti]` runs it), `steps` control periods.
using ChannelBeatQp = typename CondensedSubproblem<ChannelBeatNlp>::Qp;
template <ControllerMode kMode>
std::vector<RecordedQp<ChannelBeatQp>> record_controller_qps(int steps = ClosedLoopSettings::kMaxSteps) {
  using Qp = typename RecordingSubproblem<ChannelBeatNlp>::Qp;
  Qp::records().clear();
  using Recording = Controller<ChannelBeat, kMode, RecordingSubproblem<ChannelBeatNlp>>;
  auto controller = std::make_unique<Recording>();  // large: not on the stack
  ClosedLoopSettings loop;
  loop.steps = steps;
  std::uint64_t tick = 0;
  (void)run_channel_beat(*controller, loop, [&] { return tick++; }, [](const StepRecord&) {});
  return std::move(Qp::records());
}

}  // namespace sailopt
