// SPDX-License-Identifier: BSD-2-Clause
#include "mpc_command.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sailopt/models/sailboat/closed_loop.hpp"

namespace sailopt_host {
namespace {

using namespace sailopt;

struct MpcArgs {
  ControllerSettings controller{};
  ClosedLoopSettings loop{};
  bool rti = false, json = false;
  std::string csv;
};

WarmStartCounts warm_starts(const std::vector<StepRecord>& steps) {
  WarmStartCounts w;
  for (std::size_t k = 1; k < steps.size(); ++k) w.add(steps[k - 1], steps[k]);
  return w;
}

std::uint64_t now_ns() {
  using namespace std::chrono;
  return static_cast<std::uint64_t>(duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count());
}

void print_json(const ClosedLoopSummary& s, const WarmStartCounts& w, bool rti) {
  std::printf("{\"mode\":\"%s\",\"steps\":%d,\"tacks\":%d,\"distance_to_windward_m\":%.6f,"
              "\"average_vmg\":%.6f,\"max_channel_excursion_m\":%.6f,",
              rti ? "rti" : "sqp", s.steps, s.tacks, s.distance_to_windward_m, s.average_vmg,
              s.max_channel_excursion_m);
  std::printf("\"iterations\":{\"median\":%d,\"max\":%d},", s.iterations_median, s.iterations_max);
  std::printf("\"solve_time_us\":{\"median\":%.1f,\"max\":%.1f},", s.cost_median / 1e3, s.cost_max / 1e3);
  std::printf("\"feedback_time_us\":{\"median\":%.1f,\"max\":%.1f},", s.feedback_cost_median / 1e3,
              s.feedback_cost_max / 1e3);
  std::printf("\"status_counts\":{");
  bool first = true;
  for (int k = 0; k < kControlStatusCount; ++k) {
    if (s.status_counts[k] == 0) continue;
    std::printf("%s\"%s\":%d", first ? "" : ",", to_string(static_cast<ControlStatus>(k)), s.status_counts[k]);
    first = false;
  }
  std::printf("},\"fallbacks\":%d,\"unsafe\":%d,\"tack_starts_taken\":%d", s.fallbacks, s.unsafe,
              s.alternatives);
  if (rti) {  // no warm solve to convergence: one QP step per period
    std::printf("}\n");
    return;
  }
  std::printf(",\"steady_warm_starts\":{\"steps\":%d,\"within_3_iterations\":%d,\"by_iterations\":{", w.steady,
              w.within_three);
  first = true;
  for (int k = 0; k <= WarmStartCounts::kMax; ++k) {
    if (w.counts[static_cast<std::size_t>(k)] == 0) continue;
    std::printf("%s\"%d\":%d", first ? "" : ",", k, w.counts[static_cast<std::size_t>(k)]);
    first = false;
  }
  std::printf("}}}\n");
}

void print_text(const ClosedLoopSummary& s, const WarmStartCounts& w, bool rti) {
  std::printf("channel beat, %s, %d steps of 0.3 s: %d tacks, %.2f m to windward, average vmg %.4f m/s\n",
              rti ? "real-time iteration" : "SQP", s.steps, s.tacks, s.distance_to_windward_m, s.average_vmg);
  std::printf("  largest channel excursion beyond W/2: %.3f m; fallbacks %d; unsafe controls %d; tack starts taken %d\n",
              s.max_channel_excursion_m, s.fallbacks, s.unsafe, s.alternatives);
  std::printf("  iterations per step: median %d, max %d; solve time: median %.0f us, max %.0f us\n",
              s.iterations_median, s.iterations_max, s.cost_median / 1e3, s.cost_max / 1e3);
  if (rti) return;  // no warm solve to convergence: one QP step per period
  std::printf("  warm starts in steady sailing (|v_y| > %.0f m/s, from a converged step): %d of %d within 3 iterations;"
              " steps by iterations",
              kSteadySpeed, w.within_three, w.steady);
  const char* separator = " ";
  for (int k = 0; k <= WarmStartCounts::kMax; ++k) {
    if (w.counts[static_cast<std::size_t>(k)] == 0) continue;
    std::printf("%s%d%s: %d", separator, k, k == WarmStartCounts::kMax ? "+" : "", w.counts[static_cast<std::size_t>(k)]);
    separator = ", ";
  }
  std::printf("\n");
}

bool write_csv(const std::string& path, const std::vector<StepRecord>& steps) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "step,t,gamma,px,py,vx,vy,omega,alpha,wind_x,wind_y,status,iterations,warm_iterations,tack_start,fallback,safe,time_us\n");
  for (const StepRecord& r : steps) {
    std::fprintf(f, "%d,%.3f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%d,%d,%d,%d,%d,%.1f\n", r.step,
                 r.t, r.x[0], r.x[1], r.x[2], r.x[3], r.x[4], r.u[0], r.u[1], r.wind.x, r.wind.y,
                 to_string(r.status), r.iterations, r.warm_iterations, r.alternative ? 1 : 0, r.fallback ? 1 : 0,
                 r.safe ? 1 : 0, r.cost / 1e3);
  }
  return std::fclose(f) == 0;
}

template <ControllerMode kMode>
ClosedLoopSummary run(const MpcArgs& a, std::vector<StepRecord>& steps) {
  // Large: not on the stack.
  auto controller = std::make_unique<Controller<ChannelBeat, kMode>>(ChannelBeat{}, a.controller);
  steps.reserve(ClosedLoopSettings::kMaxSteps);
  return run_channel_beat(*controller, a.loop, now_ns,
                          [&](const StepRecord& r) { steps.push_back(r); });
}

int usage(const std::string& message) {
  std::fprintf(stderr, "sailopt: %s (sailopt --help for usage)\n", message.c_str());
  return 2;
}

// A number in [lo, hi] from the whole of text, or false.
bool parse_number(const char* text, double lo, double hi, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && out >= lo && out <= hi;
}
bool parse_count(const char* text, long lo, long hi, long& out) {
  char* end = nullptr;
  out = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && out >= lo && out <= hi;
}

// The wind, plant and noise options; false with a message when the value is bad.
bool parse_loop_option(const std::string& arg, int argc, char** argv, int& i, ClosedLoopSettings& s,
                       std::string& error) {
  double v = 0.0, w = 0.0;
  long n = 0;
  const char* value = i + 1 < argc ? argv[i + 1] : "";
  const auto bad = [&error](const char* why) {
    error = why;
    return false;
  };
  if (arg == "--wind-seed") {
    if (!parse_count(value, 0, 0x7fffffffL, n)) return bad("--wind-seed needs a count from 0");
    s.wind.seed = static_cast<std::uint64_t>(n);
  } else if (arg == "--gust") {
    if (!parse_number(value, 0.0, 0.5, v)) return bad("--gust needs a relative amplitude in [0, 0.5]");
    s.wind.max_gust = v;
  } else if (arg == "--shift") {
    if (!parse_number(value, 0.0, 30.0, v)) return bad("--shift needs degrees in [0, 30]");
    s.wind.max_shift = deg_to_rad(v);
  } else if (arg == "--plant-substeps") {
    if (!parse_count(value, 1, 1000, n)) return bad("--plant-substeps needs a count in [1, 1000]");
    s.plant_substeps = static_cast<int>(n);
  } else if (arg == "--noise") {
    const char* second = i + 2 < argc ? argv[i + 2] : "";
    if (!parse_number(value, 0.0, 5.0, v) || !parse_number(second, 0.0, 5.0, w))
      return bad("--noise needs two amplitudes, in m and m/s, in [0, 5]");
    s.noise_position = v;
    s.noise_velocity = w;
    ++i;
  } else if (arg == "--noise-seed") {
    if (!parse_count(value, 0, 0x7fffffffL, n)) return bad("--noise-seed needs a count from 0");
    s.noise_seed = static_cast<std::uint64_t>(n);
  } else {
    error = "bad argument '" + arg + "'";
    return false;
  }
  ++i;
  return true;
}

}  // namespace

int command_mpc(int argc, char** argv) {
  MpcArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--rti") {
      a.rti = true;
    } else if (arg == "--json") {
      a.json = true;
    } else if (arg == "--max-iterations" || arg == "--tack-iterations") {
      long n = 0;
      if (!parse_count(i + 1 < argc ? argv[i + 1] : "", 1, 1000, n)) return usage(arg + " needs a count in [1, 1000]");
      (arg == "--max-iterations" ? a.controller.max_iterations : a.controller.alternative_max_iterations) =
          static_cast<int>(n);
      ++i;
    } else if (arg == "--csv" && i + 1 < argc) {
      a.csv = argv[++i];
    } else if (std::string error; !parse_loop_option(arg, argc, argv, i, a.loop, error)) {
      return usage(error);
    }
  }
  std::vector<StepRecord> steps;
  const ClosedLoopSummary s = a.rti ? run<ControllerMode::kRti>(a, steps) : run<ControllerMode::kSqp>(a, steps);
  const WarmStartCounts warm = warm_starts(steps);
  if (a.json) {
    print_json(s, warm, a.rti);
  } else {
    print_text(s, warm, a.rti);
  }
  if (!a.csv.empty() && !write_csv(a.csv, steps)) {
    std::fprintf(stderr, "sailopt: cannot write %s\n", a.csv.c_str());
    return 1;
  }
  if (s.plant_failed || s.steps != a.loop.steps) {
    std::fprintf(stderr, "sailopt: the closed loop stopped after %d steps: the plant failed\n", s.steps);
    return 1;
  }
  return 0;
}

}  // namespace sailopt_host
