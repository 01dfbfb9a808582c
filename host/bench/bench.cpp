// SPDX-License-Identifier: BSD-2-Clause
// sailopt_bench: sailopt's SQP against its peers on the same NLP object
// with the same exact derivatives: Ipopt as a user sets it (its defaults,
// see ipopt_user_options) and with the cross-check's settings, and NLopt
// SLSQP (nlopt_solver.hpp's tolerances).
//
//   sailopt_bench [--sqp-repeats N] [--peer-repeats N]   per scenario, from the paper's guess
//   sailopt_bench --robustness STARTS [--seed S]         the seeded robustness table
//
// One JSON line per scenario, or per robustness set; host/bench/run_benchmark.sh
// runs both and writes the report.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "multistart.hpp"
#include "solvers.hpp"

using namespace sailopt;

namespace {

// Ipopt as its users would set it: its defaults (IpoptOptions{}: tol 1e-8,
// mu_init 0.1, bound relaxation, acceptable exit), except where a problem
// needs otherwise (ipopt_options_for, solvers.hpp: tack10's mu_init).
template <class Ocp>
IpoptOptions ipopt_user_options() {
  return ipopt_options_for<Ocp>(IpoptOptions{});
}

void print_entry(const char* key, const SolveReport& r, int repeats) {
  std::printf("\"%s\":{\"status\":\"%s\",\"solved\":%s,\"iterations\":%d,\"function_evaluations\":%d,"
              "\"derivative_evaluations\":%d,\"objective\":%.17g,\"vmg\":%.17g,\"repeats\":%d,"
              "\"median_wall_us\":%.3f,\"median_cpu_us\":%.3f,\"kkt\":{\"stationarity\":%.3e,"
              "\"feasibility\":%.3e,\"complementarity\":%.3e}}",
              key, r.status.c_str(), r.solved ? "true" : "false", r.iterations, r.function_evaluations,
              r.derivative_evaluations, r.objective, r.vmg, repeats, r.solve_time_us, r.solve_cpu_us,
              r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity);
}

bool timing(int sqp_repeats, int peer_repeats) {
  bool ok = true;
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    if (!start) {
      std::fprintf(stderr, "sailopt_bench: the initial guess of %s cannot be simulated\n", s.name);
      ok = false;
      return;
    }
    const SolveReport sqp = run_sqp<Ocp>(s, *start, sqp_repeats).report;
    const SolveReport ipopt = run_ipopt<Ocp>(s, *start, false, peer_repeats, ipopt_user_options<Ocp>()).report;
    const SolveReport tight = run_ipopt<Ocp>(s, *start, false, peer_repeats).report;
    const SolveReport nlopt = run_nlopt<Ocp>(s, *start, peer_repeats).report;
    std::printf("{\"scenario\":\"%s\",\"N\":%d,\"dt\":%g,", s.name, Ocp::kN, s.dt);
    print_entry("sqp", sqp, sqp_repeats);
    std::putchar(',');
    print_entry("ipopt", ipopt, peer_repeats);
    std::putchar(',');
    print_entry("ipopt_crosscheck", tight, peer_repeats);
    std::putchar(',');
    print_entry("nlopt_slsqp", nlopt, peer_repeats);
    std::printf(",\"ipopt_mu_init\":%s}\n", std::isnan(ipopt_user_options<Ocp>().mu_init) ? "\"default\"" : "0.01");
    std::fflush(stdout);
    ok = ok && sqp.solved;
  });
  return ok;
}

// ---- robustness (the seeded start sets) ----
// The SQP with its defaults (settings.hpp: the start pushed into its
// bounds, the first steps limited), as sqp_multistart uses it; Ipopt and
// SLSQP with their own users' options.

// Converged: the solver says so and the independent check on the dense NLP
// (kkt.hpp) agrees: for the peers, the constraint violation <= 1e-6; for
// sailopt's SQP, every KKT residual within its own tolerances (stationarity
// 1e-8, feasibility and complementarity 1e-9: the strict test).
// "Best": converged at the best-known optimum, |vmg - best| <= 1e-5 m/s (the
// optima are printed to 7 digits; SLSQP's objective is good to ~1e-9
// relative, Ipopt's to tol).
constexpr double kMaxViolation = 1e-6;
constexpr double kBestTolerance = 1e-5;

bool sqp_verified(const SolveReport& r) {
  const SqpSettings s;
  return r.kkt.stationarity <= s.stationarity_tol && r.kkt.feasibility <= s.feasibility_tol &&
         r.kkt.complementarity <= s.complementarity_tol;
}

struct Tally {
  int converged = 0, best = 0;
  std::map<std::string, int> statuses;
  void add(const SolveReport& r, bool verified, double best_vmg) {
    const bool ok = r.solved && verified;
    converged += ok;
    best += ok && std::abs(r.vmg - best_vmg) <= kBestTolerance;
    ++statuses[r.solved && !ok ? r.status + " (rejected by the check)" : r.status];
  }
  void print(const char* key, int starts) const {
    std::printf("\"%s\":{\"converged\":%d,\"converged_fraction\":%.4f,\"best\":%d,\"best_fraction\":%.4f,"
                "\"status_counts\":{", key, converged, double(converged) / starts, best, double(best) / starts);
    bool first = true;
    for (const auto& [name, count] : statuses) {
      std::printf("%s\"%s\":%d", first ? "" : ",", name.c_str(), count);
      first = false;
    }
    std::printf("}}");
  }
};

template <class Ocp>
void robustness_set(const Scenario& s, double best_vmg, bool infeasible, int starts, std::uint64_t seed) {
  StartGenerator generator(seed);
  const MultistartOptions options = robustness_options(infeasible, starts, seed);
  Tally sqp, ipopt, nlopt;
  int simulated = 0;
  for (int k = 0; k < starts; ++k) {
    Ocp ocp(s.dt);
    typename Ocp::Vector guess, x0;
    if (!ocp.initial_guess(guess) || !generator.perturb(ocp, guess, options, x0)) continue;  // counts as failed
    ++simulated;
    const PrimalDual<Ocp> start = primal_start<Ocp>(x0);
    const auto a = run_sqp<Ocp>(s, start);
    sqp.add(a.report, sqp_verified(a.report), best_vmg);
    const auto b = run_ipopt<Ocp>(s, start, false, 1, ipopt_user_options<Ocp>());
    ipopt.add(b.report, constraint_violation(ocp, b.solution.x) <= kMaxViolation, best_vmg);
    const auto c = run_nlopt<Ocp>(s, start);
    nlopt.add(c.report, constraint_violation(ocp, c.solution.x) <= kMaxViolation, best_vmg);
  }
  std::printf("{\"set\":\"%s %s\",\"scenario\":\"%s\",\"kind\":\"%s\",\"starts\":%d,\"simulated\":%d,"
              "\"seed\":%llu,\"best_known_vmg\":%.6f,", s.name, infeasible ? "infeasible start" : "consistent",
              s.name, infeasible ? "infeasible" : "consistent", starts, simulated,
              static_cast<unsigned long long>(seed), best_vmg);
  sqp.print("sqp", starts);
  std::putchar(',');
  ipopt.print("ipopt", starts);
  std::putchar(',');
  nlopt.print("nlopt_slsqp", starts);
  std::printf("}\n");
  std::fflush(stdout);
}

void robustness(int starts, std::uint64_t seed) {
  // Best-known optima (multistart of the SQP and Ipopt).
  constexpr double kBestTack7 = 4.157858, kBestTack10 = 4.345226;
  for (const bool infeasible : {false, true}) {
    robustness_set<Tack7>(kTack7Scenario, kBestTack7, infeasible, starts, seed);
    robustness_set<Tack10>(kTack10Scenario, kBestTack10, infeasible, starts, seed);
  }
}

int parse_count(const char* text) {
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  return (*end == '\0' && n >= 1 && n <= 100000) ? static_cast<int>(n) : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int sqp_repeats = 101, peer_repeats = 11, starts = 0, seed = 13;  // seed: that of tests/robustness
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    int* target = arg == "--sqp-repeats"    ? &sqp_repeats
                  : arg == "--peer-repeats" ? &peer_repeats
                  : arg == "--robustness"   ? &starts
                  : arg == "--seed"         ? &seed
                                            : nullptr;
    if (!target || i + 1 == argc || !(*target = parse_count(argv[++i]))) {
      std::fprintf(stderr, "usage: sailopt_bench [--sqp-repeats N] [--peer-repeats N] | --robustness STARTS [--seed S]\n");
      return 2;
    }
  }
  if (starts > 0) {
    robustness(starts, static_cast<std::uint64_t>(seed));
    return 0;
  }
  return timing(sqp_repeats, peer_repeats) ? 0 : 1;
}
