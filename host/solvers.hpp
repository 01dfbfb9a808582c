// sailopt's SQP and Ipopt on one scenario, with the same report, KKT
// residuals measured the same way (kkt_residuals on the dense NLP), and the
// median wall time over repeated identical solves.
#pragma once

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "ipopt_solver.hpp"
#include "report.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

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

template <class Ocp>
std::optional<PrimalDual<Ocp>> paper_initial_guess(Ocp& ocp) {
  PrimalDual<Ocp> p{Ocp::Vector::Zero(), Ocp::ConVector::Zero(), Ocp::Vector::Zero()};
  if (!ocp.initial_guess(p.x)) return std::nullopt;
  return p;
}

// The SQP from `start` (its multipliers seed the exact Hessian), `repeats` times.
template <class Ocp>
ScenarioRun<Ocp> run_sqp(const Scenario& s, const PrimalDual<Ocp>& start, int repeats = 1,
                         const SqpSettings& settings = {}) {
  Ocp ocp(s.dt);
  auto sqp = std::make_unique<OcpSqp<Ocp>>(settings);  // large workspace: not on the stack
  std::vector<double> times;
  const typename OcpSqp<Ocp>::Result* r = nullptr;
  for (int k = 0; k < std::max(repeats, 1); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = &sqp->solve(ocp, start.x, start.y, start.y_bound);
    times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  ScenarioRun<Ocp> run;
  run.solution = {r->x, r->y, r->y_bound};
  SolveReport& rep = run.report;
  rep.scenario = s.name;
  rep.solver = "sqp";
  rep.solved = r->solved();
  rep.status = to_string(r->status);
  if (r->status == SqpStatus::kEvaluationFailure) rep.status += std::string(":") + to_string(ocp.last_eval_status());
  rep.iterations = r->iterations;
  rep.objective = r->objective;
  rep.solve_time_us = median(times);
  rep.kkt = kkt_residuals(ocp, r->x, r->y, r->y_bound);
  fill_trajectory(ocp, r->x, rep);
  return run;
}

// Ipopt from `start`: cold (its own multipliers) unless `warm`.
template <class Ocp>
ScenarioRun<Ocp> run_ipopt(const Scenario& s, const PrimalDual<Ocp>& start, bool warm, int repeats = 1) {
  Ocp ocp(s.dt);
  std::vector<double> times;
  IpoptOutcome<Ocp> out;
  for (int k = 0; k < std::max(repeats, 1); ++k) {
    out = warm ? solve_with_ipopt(ocp, start.x, start.y, start.y_bound) : solve_with_ipopt(ocp, start.x);
    times.push_back(out.solve_time_us);
  }
  ScenarioRun<Ocp> run;
  run.solution = {out.x, out.y, out.y_bound};
  SolveReport& rep = run.report;
  rep.scenario = s.name;
  rep.solver = "ipopt";
  rep.solved = out.success;
  rep.status = out.success ? "solved" : out.status;
  rep.iterations = out.iterations;
  rep.objective = out.objective;
  rep.solve_time_us = median(times);
  rep.kkt = out.kkt;
  fill_trajectory(ocp, out.x, rep);
  return run;
}

}  // namespace sailopt
