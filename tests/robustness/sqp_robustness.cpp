// SPDX-License-Identifier: BSD-2-Clause
// The issue-13 robustness sets, measured:
//   sqp_robustness [STARTS [SEED]] [--ipopt] [--failures] [--max-restarts N]
// prints, per set, the SQP's converged fraction, its failures by status,
// starts at the best-known optimum, and (--ipopt) Ipopt's on the same starts.
// --max-restarts 0 measures the SQP without its restarts (sqp.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "robustness.hpp"

using namespace sailopt;
using namespace sailopt::robustness;

namespace {
bool g_failures = false;
SqpSettings g_settings;
SqpSettings exp_settings() { return g_settings; }
void print_failure(int start, SqpStatus s) {
  if (g_failures) std::printf("    start %d: %s\n", start, to_string(s));
}

template <class Ocp>
void report(const char* name, StartKind kind, int starts, std::uint64_t seed, bool ipopt) {
  SetStats ip;
  const SetStats s = run_set<Ocp>(kind, starts, seed, exp_settings(), ipopt ? &ip : nullptr, print_failure);
  std::printf("%s %-10s sqp %3d/%3d = %5.1f%%  best %3d  wrong_claims %d  mean_iter %.1f |", name,
              to_string(kind), s.converged, s.starts, 100.0 * s.converged / s.starts, s.best, s.wrong_claims,
              s.converged ? double(s.iterations) / s.converged : 0.0);
  for (int k = 1; k < 7; ++k) {
    if (s.by_status[k]) std::printf(" %s %d", to_string(static_cast<SqpStatus>(k)), s.by_status[k]);
  }
  if (ipopt) std::printf(" | ipopt %3d/%3d = %5.1f%% best %3d", ip.converged, ip.starts, 100.0 * ip.converged / ip.starts, ip.best);
  std::printf("\n");
  std::fflush(stdout);
}
}  // namespace

template <class Ocp>
int trace(StartKind kind, int start, std::uint64_t seed) {
  Ocp ocp(0.3);
  typename Ocp::Vector guess, x0;
  if (!ocp.initial_guess(guess)) return 2;
  StartGenerator g(seed);
  const MultistartOptions o = set_options(kind, start + 1, seed);
  for (int i = 0; i <= start; ++i) g.perturb(ocp, guess, o, x0);
  if (start < 0) { x0 = guess; (void)simulate_forward(ocp, x0); }
  auto sqp = std::make_unique<OcpSqp<Ocp>>(exp_settings());
  const auto& r = sqp->solve(ocp, x0);
  std::printf("%s after %d, qp %s, vmg %.6f, %d QP solves, stationarity %.1e, feasibility %.1e\n",
              to_string(r.status), r.iterations, to_string(r.qp_status), vmg(ocp, r.x), r.qp_solves,
              r.kkt.stationarity, r.kkt.feasibility);
  return 0;
}

// --set NAME=VALUE: one of the SQP's globalisation settings, for experiments.
bool set_setting(const char* arg) {
  const char* eq = std::strchr(arg, '=');
  if (!eq) return false;
  const std::string name(arg, eq);
  const double v = std::atof(eq + 1);
  if (name == "bound_push") g_settings.bound_push = v;
  else if (name == "step_limit") g_settings.step_limit = v;
  else if (name == "step_limit_growth") g_settings.step_limit_growth = v;
  else return false;
  return true;
}

int main(int argc, char** argv) {
  while (argc >= 3 && !std::strcmp(argv[argc - 2], "--set")) {
    if (!set_setting(argv[argc - 1])) return 2;
    argc -= 2;
  }
  if (argc >= 3 && !std::strcmp(argv[argc - 2], "--max-restarts")) {
    g_settings.max_restarts = std::atoi(argv[argc - 1]);
    argc -= 2;
  }
  if (argc == 5 && !std::strcmp(argv[1], "--trace")) {  // --trace tack7|tack10 consistent|infeasible START (-1: the guess)
    const StartKind kind = std::strcmp(argv[3], "infeasible") ? StartKind::kConsistent : StartKind::kInfeasible;
    const int start = std::atoi(argv[4]);
    return std::strcmp(argv[2], "tack7") ? trace<Tack10>(kind, start, 13) : trace<Tack7>(kind, start, 13);
  }
  int starts = 200;
  std::uint64_t seed = 13;
  bool ipopt = false;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--ipopt")) ipopt = true;
    else if (!std::strcmp(argv[i], "--failures")) g_failures = true;
    else if (positional++ == 0) starts = std::atoi(argv[i]);
    else seed = std::strtoull(argv[i], nullptr, 10);
  }
  for (StartKind kind : {StartKind::kConsistent, StartKind::kInfeasible}) {
    report<Tack7>("tack7 ", kind, starts, seed, ipopt);
    report<Tack10>("tack10", kind, starts, seed, ipopt);
  }
  return 0;
}
