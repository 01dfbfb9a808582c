// SPDX-License-Identifier: BSD-2-Clause
// sailopt: the command-line program (docs/getting-started.md lists its commands).
//   sailopt solve SCENARIO [--solver sqp|ipopt] [--hessian exact|bfgs] [--json] [--csv FILE]
//   sailopt paper [--float]
//   sailopt crosscheck [SCENARIO]
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "mpc_command.hpp"
#include "paper_float.hpp"
#include "paper_sqps.hpp"
#if SAILOPT_HAVE_IPOPT
#include "polar_command.hpp"
#endif
#include "solvers.hpp"

using namespace sailopt;

namespace {

constexpr const char* kUsage =
    "usage: sailopt solve SCENARIO [--solver sqp|ipopt] [--hessian exact|bfgs] [--json] [--csv FILE]\n"
    "       sailopt paper [--float]\n"
    "       sailopt mpc [--rti] [--json] [--csv FILE] [--max-iterations N] [--tack-iterations N]\n"
    "                   [--wind-seed N] [--gust F] [--shift DEG] [--plant-substeps N] [--noise M M/S]\n"
    "                   [--noise-seed N]\n"
    "       sailopt crosscheck [SCENARIO]\n"
    "       sailopt polar [--wind LIST] [--angles FROM:TO:STEP] [--json] [--csv FILE]\n"
    "scenarios: close-hauled, tack7, tack10\n";

// Every error is one line on stderr; the usage text only on --help or a
// bare call.
int usage_error(const std::string& message) {
  std::fprintf(stderr, "sailopt: %s (sailopt --help for usage)\n", message.c_str());
  return 2;
}

#if SAILOPT_HAVE_IPOPT
constexpr bool kHaveIpopt = true;
#else
constexpr bool kHaveIpopt = false;
#endif
constexpr const char* kNoIpopt = "this sailopt was built without Ipopt (SAILOPT_WITH_IPOPT=OFF or not installed)";

// Output already written to stdout may still sit in its buffer: flush it
// and report a write error (e.g. a full disk) with the system's reason.
int finish(int status) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "sailopt: cannot write standard output: %s\n", std::strerror(errno));
    return status == 0 ? 1 : status;
  }
  return status;
}

bool known_scenario(const std::string& name) {
  bool found = false;
  for_each_scenario([&]<class Ocp>(const Scenario& s) { found = found || name == s.name; });
  return found;
}

void print_summary(const SolveReport& r) {
  std::printf("%s (N=%d, dt=%g s) with %s: %s after %d iterations\n", r.scenario.c_str(), r.intervals,
              r.dt, r.solver.c_str(), r.status.c_str(), r.iterations);
  std::printf("  objective %.10f, vmg %.6f m/s, solve time %.0f us\n", r.objective, r.vmg, r.solve_time_us);
  std::printf("  KKT residuals (inf-norm): stationarity %.2e, feasibility %.2e, complementarity %.2e\n",
              r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity);
}

struct SolveArgs {
  std::string scenario, solver = "sqp", csv;
  bool json = false;
  HessianMode hessian = HessianMode::kExact;
  bool hessian_given = false;
};

SolveReport solve_scenario(const SolveArgs& a, bool& simulated) {
  SolveReport report;
  simulated = true;
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    if (a.scenario != s.name) return;
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    if (!start) {
      simulated = false;
      return;
    }
#if SAILOPT_HAVE_IPOPT
    if (a.solver == "ipopt") {
      report = run_ipopt<Ocp>(s, *start, false).report;
      return;
    }
#endif
    SqpSettings settings;
    settings.hessian = a.hessian;
    report = run_sqp<Ocp>(s, *start, 1, settings).report;
  });
  return report;
}

int command_solve(const SolveArgs& a) {
  // Opened before the solve, so that an unwritable path costs no solve.
  std::FILE* csv = nullptr;
  if (!a.csv.empty() && (csv = std::fopen(a.csv.c_str(), "w")) == nullptr) {
    std::fprintf(stderr, "sailopt: cannot open %s: %s\n", a.csv.c_str(), std::strerror(errno));
    return 1;
  }
  bool simulated = true;
  const SolveReport report = solve_scenario(a, simulated);
  if (!simulated) {
    if (csv) std::fclose(csv);
    std::fprintf(stderr, "sailopt: the initial guess of %s cannot be simulated\n", a.scenario.c_str());
    return 1;
  }
  if (a.json) {
    print_json(stdout, report);
  } else {
    print_summary(report);
  }
  if (csv) {
    const bool written = write_csv(csv, report);
    const int error = errno;
    if (std::fclose(csv) != 0 || !written) {
      std::fprintf(stderr, "sailopt: cannot write %s: %s\n", a.csv.c_str(), std::strerror(written ? errno : error));
      return 1;
    }
  }
  if (!report.solved) {
    std::fprintf(stderr, "sailopt: %s: %s did not solve: %s\n", report.scenario.c_str(),
                 report.solver.c_str(), report.status.c_str());
    return 1;
  }
  return 0;
}

int command_paper() {
  std::printf("%-13s %8s %9s %6s %7s %9s %9s %9s  %s\n", "scenario", "vmg", "", "iter.", "", "KKT:", "", "",
              "status");
  std::printf("%-13s %8s %9s %6s %7s %9s %9s %9s\n", "", "paper", "sailopt", "paper", "sailopt",
              "station.", "feasib.", "compl.");
  bool all = true;
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    if (!start) {
      all = false;
      return;
    }
    const SolveReport r = run_sqp<Ocp>(s, *start).report;
    all = all && r.solved;
    std::printf("%-13s %8.4f %9.4f %6d %7d %9.1e %9.1e %9.1e  %s\n", s.name, s.paper_vmg, r.vmg,
                s.paper_iterations, r.iterations, r.kkt.stationarity, r.kkt.feasibility,
                r.kkt.complementarity, r.status.c_str());
  });
  std::printf("vmg in m/s: v_x,N (close-hauled), p_x,N / (N dt) (tacks); paper: fmincon SQP, MATLAB R2013b\n");
  if (!all) std::fprintf(stderr, "sailopt: a scenario was not solved\n");
  return all ? 0 : 1;
}

#if SAILOPT_HAVE_IPOPT
template <class Ocp>
double max_difference(const PrimalDual<Ocp>& a, const PrimalDual<Ocp>& b) {
  return (a.x - b.x).template lpNorm<Eigen::Infinity>();
}

void print_run(const char* label, const SolveReport& r) {
  std::printf("  %-26s %-16s %5d %15.10f %9.6f %9.1e %9.1e %9.1e %11.0f\n", label, r.status.c_str(),
              r.iterations, r.objective, r.vmg, r.kkt.stationarity, r.kkt.feasibility,
              r.kkt.complementarity, r.solve_time_us);
}

int command_crosscheck(const std::string& only) {
  constexpr int kSqpRepeats = 51, kIpoptRepeats = 5;
  constexpr double kSameSolution = 1e-6;  // |x_a - x_b|inf for "the same point"
  bool pass = true;
  std::printf("  %-26s %-16s %5s %15s %9s %9s %9s %9s %11s\n", "run", "status", "iter", "objective", "vmg",
              "station.", "feasib.", "compl.", "median us");
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    if (!only.empty() && only != s.name) return;
    Ocp ocp(s.dt);
    const auto start = paper_initial_guess(ocp);
    if (!start) {
      pass = false;
      return;
    }
    std::printf("%s (N=%d, dt=%g s)\n", s.name, Ocp::kN, s.dt);
    const auto sqp = run_sqp<Ocp>(s, *start, kSqpRepeats);
    const auto ipopt = run_ipopt<Ocp>(s, *start, false, kIpoptRepeats);
    print_run("sqp from the paper's guess", sqp.report);
    print_run("ipopt from the paper's guess", ipopt.report);
    const auto ipopt_at_sqp = run_ipopt<Ocp>(s, sqp.solution, true);
    const auto sqp_at_ipopt = run_sqp<Ocp>(s, ipopt.solution);
    print_run("ipopt from sqp's solution", ipopt_at_sqp.report);
    print_run("sqp from ipopt's solution", sqp_at_ipopt.report);
    const double gap = max_difference(sqp.solution, ipopt.solution);
    const double stay_ipopt = max_difference(ipopt_at_sqp.solution, sqp.solution);
    const double stay_sqp = max_difference(sqp_at_ipopt.solution, ipopt.solution);
    const double objective_gap = std::abs(sqp.report.objective - ipopt.report.objective);
    const char* verdict = gap <= kSameSolution ? "the same local optimum"
                          : objective_gap <= 1e-8 * (1.0 + std::abs(sqp.report.objective))
                              ? "the same objective at a different point: another optimum of equal value"
                              : "different local optima (both checked as KKT points)";
    std::printf("  |x_sqp - x_ipopt|inf = %.2e, |f_sqp - f_ipopt| = %.2e: %s\n", gap, objective_gap, verdict);
    std::printf("  ipopt started at sqp's solution moves %.2e; sqp started at ipopt's moves %.2e\n",
                stay_ipopt, stay_sqp);
    std::printf("  median time per solve: sqp %.0f us, ipopt %.0f us (%.1fx)\n", sqp.report.solve_time_us,
                ipopt.report.solve_time_us, ipopt.report.solve_time_us / sqp.report.solve_time_us);
    const bool ok = sqp.report.solved && ipopt.report.solved && ipopt_at_sqp.report.solved &&
                    sqp_at_ipopt.report.solved && stay_ipopt <= kSameSolution && stay_sqp <= kSameSolution;
    std::printf("  %s\n", ok ? "check passed" : "CHECK FAILED");
    pass = pass && ok;
  });
  if (!pass) std::fprintf(stderr, "sailopt: cross-check failed\n");
  return pass ? 0 : 1;
}
#else
int command_crosscheck(const std::string&) {
  std::fprintf(stderr, "sailopt: crosscheck needs Ipopt: %s\n", kNoIpopt);
  return 2;
}
#endif

// Parses solve's arguments after the scenario; "" on success, else the error.
std::string parse_solve(int argc, char** argv, SolveArgs& a) {
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool takes_value = arg == "--solver" || arg == "--hessian" || arg == "--csv";
    if (takes_value && i + 1 == argc) return arg + " needs a value";
    if (arg == "--json") {
      a.json = true;
    } else if (arg == "--solver") {
      a.solver = argv[++i];
      if (a.solver != "sqp" && a.solver != "ipopt") return "unknown solver '" + a.solver + "'";
    } else if (arg == "--hessian") {
      const std::string h = argv[++i];
      if (h != "exact" && h != "bfgs") return "unknown Hessian '" + h + "'";
      a.hessian = h == "exact" ? HessianMode::kExact : HessianMode::kBfgs;
      a.hessian_given = true;
    } else if (arg == "--csv") {
      a.csv = argv[++i];
      if (a.csv.empty()) return "--csv needs a file name, not \"\"";
    } else {
      return "bad argument '" + arg + "'";
    }
  }
  if (a.solver == "ipopt" && a.hessian_given) {
    return "--hessian applies to the sqp solver only (Ipopt always uses the exact Hessian)";
  }
  if (a.solver == "ipopt" && !kHaveIpopt) return std::string("--solver ipopt: ") + kNoIpopt;
  return "";
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "mpc") return sailopt_host::command_mpc(argc - 1, argv + 1);
  if (command == "paper") {
    if (argc == 3 && std::string(argv[2]) == "--float") return sailopt_host::command_paper_float();
    if (argc > 2) return usage_error("paper takes no arguments but --float");
    return command_paper();
  }
  if (command == "crosscheck") {
    if (argc > 3) return usage_error("crosscheck takes at most one scenario");
    const std::string only = argc == 3 ? argv[2] : "";
    if (!only.empty() && !known_scenario(only)) return usage_error("unknown scenario '" + only + "'");
    return command_crosscheck(only);
  }
#if SAILOPT_HAVE_IPOPT
  if (command == "polar") return command_polar(std::vector<std::string>(argv + 2, argv + argc));
#else
  if (command == "polar") return usage_error("polar needs Ipopt (it cross-checks every point): this sailopt was built without it");
#endif
  if (command != "solve") return usage_error("unknown command '" + command + "'");
  if (argc < 3) return usage_error("solve needs a scenario");
  SolveArgs a;
  a.scenario = argv[2];
  if (!known_scenario(a.scenario)) return usage_error("unknown scenario '" + a.scenario + "'");
  if (const std::string error = parse_solve(argc, argv, a); !error.empty()) return usage_error(error);
  return command_solve(a);
}

}  // namespace

int main(int argc, char** argv) { return finish(run(argc, argv)); }
