// SPDX-License-Identifier: BSD-2-Clause
#include "paper_float.hpp"

#include <cstdio>
#include <memory>

#include "paper_sqps.hpp"
#include "solvers.hpp"

namespace sailopt_host {

using namespace sailopt;

// paper --float: each problem solved in double and in float from the
// paper's guess, median times of kRepeats solves and iterations side by
// side, the float point's KKT residuals recomputed in double (kkt.hpp).
int command_paper_float() {
  constexpr int kRepeats = 50;
  std::printf("%-13s %9s %9s %6s %6s %9s %9s %6s  %-29s  %s\n", "scenario", "vmg", "", "iter.", "", "time us", "",
              "ratio", "KKT of float, in double:", "status");
  std::printf("%-13s %9s %9s %6s %6s %9s %9s %6s  %9s %9s %9s\n", "", "double", "float", "double", "float", "double",
              "float", "", "station.", "feasib.", "compl.");
  bool all = true;
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    using OcpFloat = ShootingNlp<PaperProblem<Ocp::kN, Ocp::Problem::kKind, float>>;
    Ocp ocp(s.dt);
    OcpFloat ocp_float(static_cast<float>(s.dt));
    const auto start = paper_initial_guess(ocp);
    const auto start_float = paper_initial_guess(ocp_float);
    if (!start || !start_float) {
      all = false;
      return;
    }
    const SolveReport d = run_sqp<Ocp>(s, *start, kRepeats).report;
    auto sqp = std::make_unique<OcpSqp<OcpFloat>>();  // large workspace: not on the stack
    SolveTimes times;
    const typename OcpSqp<OcpFloat>::Result* r = nullptr;
    for (int k = 0; k < kRepeats; ++k) times.measure([&] { r = &sqp->solve(ocp_float, start_float->x); });
    SolveReport f;
    times.report(f);
    const typename Ocp::Vector x = r->x.template cast<double>(), yb = r->y_bound.template cast<double>();
    const typename Ocp::ConVector y = r->y.template cast<double>();
    const NlpKkt k = kkt_residuals(ocp, x, y, yb);
    all = all && d.solved && r->solved();
    std::printf("%-13s %9.5f %9.5f %6d %6d %9.0f %9.0f %6.2f  %9.1e %9.1e %9.1e  %s/%s\n", s.name, d.vmg,
                double(vmg(ocp_float, r->x)), d.iterations, r->iterations, d.solve_time_us, f.solve_time_us,
                f.solve_time_us / d.solve_time_us, k.stationarity, k.feasibility, k.complementarity,
                d.status.c_str(), to_string(r->status));
  });
  std::printf("median of %d solves each; ratio: float time / double time (host CPU)\n", kRepeats);
  if (!all) std::fprintf(stderr, "sailopt: a scenario was not solved\n");
  return all ? 0 : 1;
}

}  // namespace sailopt_host
