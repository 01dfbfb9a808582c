// sailopt_bench: per scenario, sailopt's SQP and Ipopt (cold start), both from
// the paper's initial guess, each solved `repeats` times; prints one JSON line
// per scenario with the median wall time per solve, iterations and status,
// and the process CPU time per solve (mean over the repeats, including each
// Ipopt solve's application setup): a check on the wall times of a busy host.
//
//   sailopt_bench [--sqp-repeats N] [--ipopt-repeats N]
//
// host/bench/run_benchmark.sh runs it beside the firmware and writes the table.
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "solvers.hpp"

namespace {

double cpu_us() {
  std::timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

// Runs solve() (which repeats `repeats` times) and prints its report.
template <class Solve>
sailopt::SolveReport measure(const char* key, int repeats, Solve&& solve) {
  const double cpu0 = cpu_us();
  const sailopt::SolveReport r = solve();
  const double cpu_per_solve = (cpu_us() - cpu0) / repeats;
  std::printf("\"%s\":{\"status\":\"%s\",\"iterations\":%d,\"objective\":%.17g,\"vmg\":%.17g,"
              "\"repeats\":%d,\"median_us\":%.3f,\"cpu_us\":%.3f}",
              key, r.status.c_str(), r.iterations, r.objective, r.vmg, repeats, r.solve_time_us, cpu_per_solve);
  return r;
}

int parse_count(const char* text) {
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);
  return (*end == '\0' && n >= 1 && n <= 100000) ? static_cast<int>(n) : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int sqp_repeats = 101, ipopt_repeats = 11;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    int* target = arg == "--sqp-repeats" ? &sqp_repeats : arg == "--ipopt-repeats" ? &ipopt_repeats : nullptr;
    if (!target || i + 1 == argc || !(*target = parse_count(argv[++i]))) {
      std::fprintf(stderr, "usage: sailopt_bench [--sqp-repeats N] [--ipopt-repeats N]\n");
      return 2;
    }
  }
  bool ok = true;
  sailopt::for_each_scenario([&]<class Ocp>(const sailopt::Scenario& s) {
    Ocp ocp(s.dt);
    const auto start = sailopt::paper_initial_guess(ocp);
    if (!start) {
      std::fprintf(stderr, "sailopt_bench: the initial guess of %s cannot be simulated\n", s.name);
      ok = false;
      return;
    }
    std::printf("{\"scenario\":\"%s\",\"N\":%d,\"dt\":%g,", s.name, Ocp::kN, s.dt);
    const auto sqp = measure("sqp", sqp_repeats, [&] { return sailopt::run_sqp<Ocp>(s, *start, sqp_repeats).report; });
    std::putchar(',');
    const auto ipopt = measure("ipopt", ipopt_repeats,
                               [&] { return sailopt::run_ipopt<Ocp>(s, *start, false, ipopt_repeats).report; });
    ok = ok && sqp.solved && ipopt.solved;
    std::printf(",\"time_ratio\":%.3f}\n", ipopt.solve_time_us / sqp.solve_time_us);
    std::fflush(stdout);
  });
  return ok ? 0 : 1;
}
