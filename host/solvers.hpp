// SPDX-License-Identifier: BSD-2-Clause
// sailopt's SQP and its peers (Ipopt, NLopt SLSQP, where the build has them)
// on one scenario, with the same report, KKT residuals measured the same way
// (kkt_residuals on the dense NLP), and the median wall time over repeated
// identical solves: wall and thread CPU time around the whole solver call
// as a user makes it (for Ipopt that includes creating its application and
// setting its options, for NLopt creating its optimiser).
#pragma once

#include <algorithm>
#include <chrono>
#include <type_traits>
#include <ctime>
#include <memory>
#include <optional>
#include <vector>

#include "kkt.hpp"
#include "report.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#if SAILOPT_HAVE_IPOPT
#include "ipopt_solver.hpp"
#endif
#if SAILOPT_HAVE_NLOPT
#include "nlopt_solver.hpp"
#endif

namespace sailopt {

// A primal-dual point of a shooting OCP.
template <class Ocp>
struct PrimalDual {
  typename Ocp::Vector x;
  typename Ocp::ConVector y;
  typename Ocp::Vector y_bound;
};

template <class Ocp>
struct ScenarioRun {
  SolveReport report;
  PrimalDual<Ocp> solution;
};

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Wall and CPU time of each of repeated solves.
struct SolveTimes {
  std::vector<double> wall_us, cpu_us;
  template <class Solve>
  void measure(Solve&& solve) {
    const double cpu0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    solve();
    wall_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    cpu_us.push_back(thread_cpu_us() - cpu0);
  }
  void report(SolveReport& r) const {
    r.solve_time_us = median(wall_us);
    r.solve_cpu_us = median(cpu_us);
  }
  static double thread_cpu_us() {
    std::timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
  }
};

template <class Ocp>
std::optional<PrimalDual<Ocp>> paper_initial_guess(Ocp& ocp) {
  PrimalDual<Ocp> p{Ocp::Vector::Zero(), Ocp::ConVector::Zero(), Ocp::Vector::Zero()};
  if (!ocp.initial_guess(p.x)) return std::nullopt;
  return p;
}

template <class Ocp>
PrimalDual<Ocp> primal_start(const typename Ocp::Vector& x) {
  return {x, Ocp::ConVector::Zero(), Ocp::Vector::Zero()};
}

template <class Ocp>
void fill_outcome(const Scenario& s, const char* solver, Ocp& ocp, const typename Ocp::Vector& x,
                  ScenarioRun<Ocp>& run) {
  run.report.scenario = s.name;
  run.report.solver = solver;
  fill_trajectory(ocp, x, run.report);
}

// The SQP from `start` (its multipliers seed the exact Hessian), `repeats` times.
template <class Ocp>
ScenarioRun<Ocp> run_sqp(const Scenario& s, const PrimalDual<Ocp>& start, int repeats = 1,
                         const SqpSettings& settings = {}) {
  Ocp ocp(s.dt);
  auto sqp = std::make_unique<OcpSqp<Ocp>>(settings);  // large workspace: not on the stack
  SolveTimes times;
  const typename OcpSqp<Ocp>::Result* r = nullptr;
  for (int k = 0; k < std::max(repeats, 1); ++k) {
    times.measure([&] { r = &sqp->solve(ocp, start.x, start.y, start.y_bound); });
  }
  ScenarioRun<Ocp> run;
  run.solution = {r->x, r->y, r->y_bound};
  SolveReport& rep = run.report;
  rep.solved = r->solved();
  rep.status = to_string(r->status);
  if (r->status == SqpStatus::kEvaluationFailure) rep.status += std::string(":") + to_string(ocp.last_eval_status());
  rep.iterations = r->iterations;
  rep.objective = r->objective;
  times.report(rep);
  rep.kkt = kkt_residuals(ocp, r->x, r->y, r->y_bound);
  fill_outcome(s, "sqp", ocp, r->x, run);
  return run;
}

// A peer's outcome (Ipopt, NLopt) as a run: its point, status and counts.
template <class Ocp, class Outcome>
ScenarioRun<Ocp> peer_run(const Outcome& out, const std::string& status) {
  ScenarioRun<Ocp> run;
  run.solution = {out.x, out.y, out.y_bound};
  SolveReport& rep = run.report;
  rep.solved = out.success;
  rep.status = status;
  rep.iterations = out.iterations;
  rep.function_evaluations = out.function_evaluations;
  rep.derivative_evaluations = out.derivative_evaluations;
  rep.objective = out.objective;
  rep.kkt = out.kkt;
  return run;
}

#if SAILOPT_HAVE_IPOPT
// Ipopt's options `o` for a paper problem. Measured from the paper's guesses:
// close-hauled and tack7 solve at Ipopt's default mu_init 0.1; tack10 does
// not (its iterates diverge: Maximum_Iterations_Exceeded after 3000
// iterations at a constraint violation of 1.7e7) and solves with mu_init
// 1e-2. 1e-2 nowhere else: from appendix A it takes close-hauled to another
// KKT point (gamma at its -12 degree bound, vmg 2.70 after 275 iterations),
// and 0.02..0.1 to (37)-(39). An interior-point method's first barrier
// parameter picks the basin it converges in.
template <class Ocp>
IpoptOptions ipopt_options_for(IpoptOptions o) {
  if constexpr (std::is_same_v<Ocp, Tack10>) o.mu_init = 1e-2;
  return o;
}

// Ipopt from `start`: cold (its own multipliers) unless `warm`. The
// default options are the cross-check's for this problem.
template <class Ocp>
ScenarioRun<Ocp> run_ipopt(const Scenario& s, const PrimalDual<Ocp>& start, bool warm, int repeats = 1,
                           const IpoptOptions& options = ipopt_options_for<Ocp>(IpoptOptions::crosscheck())) {
  Ocp ocp(s.dt);
  SolveTimes times;
  IpoptOutcome<Ocp> out;
  for (int k = 0; k < std::max(repeats, 1); ++k) {
    times.measure([&] {
      out = warm ? solve_with_ipopt(ocp, start.x, start.y, start.y_bound, options)
                 : solve_with_ipopt(ocp, start.x, options);
    });
  }
  ScenarioRun<Ocp> run = peer_run<Ocp>(out, out.status == "Solve_Succeeded" ? "solved" : out.status);
  times.report(run.report);
  fill_outcome(s, "ipopt", ocp, out.x, run);
  return run;
}
#endif

#if SAILOPT_HAVE_NLOPT
// NLopt SLSQP from start.x (it takes no multipliers), `repeats` times.
template <class Ocp>
ScenarioRun<Ocp> run_nlopt(const Scenario& s, const PrimalDual<Ocp>& start, int repeats = 1,
                           const NloptOptions& options = {}) {
  Ocp ocp(s.dt);
  SolveTimes times;
  NloptOutcome<Ocp> out;
  for (int k = 0; k < std::max(repeats, 1); ++k) {
    times.measure([&] { out = solve_with_nlopt(ocp, start.x, options); });
  }
  ScenarioRun<Ocp> run = peer_run<Ocp>(out, out.status);
  times.report(run.report);
  fill_outcome(s, "nlopt_slsqp", ocp, out.x, run);
  return run;
}
#endif

}  // namespace sailopt
