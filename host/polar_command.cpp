// SPDX-License-Identifier: BSD-2-Clause
// `sailopt polar`: the sweep (sweep_polar) and its output (command_polar).
#include "polar_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "solvers.hpp"

namespace sailopt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
double to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

// A steady state has no acceleration: |f(x)| of (7) below this (m/s^2). A
// solved NLP has |F(x) - x| <= 1e-9 (SqpSettings), i.e. |f| ~ 1e-8 over
// dt = 0.1 s; the spurious RK4 fixed points (README) have |f| > 1.
constexpr double kSteadyAcceleration = 1e-6;
// Ipopt agrees when the objectives differ by at most this, relative.
constexpr double kAgreement = 1e-8;

ModelParams params_in(const Wind& w) {
  ModelParams p = kPaperParams;
  p.wind_x = w.x;
  p.wind_y = w.y;
  return p;
}

// The velocity made good against the wind: v . (-w) / |w|.
double vmg_against(double vx, double vy, const Wind& w) {
  return -(vx * w.x + vy * w.y) / std::hypot(w.x, w.y);
}

// |dv/dt| of the model at a state and control, in the wind w.
double acceleration(const State<double>& x, const Control<double>& u, const Wind& w) {
  State<double> xdot{};
  if (dynamics(x, u, kPaperParams, w, xdot) != ModelStatus::kOk) return INFINITY;
  return std::hypot(xdot[kVx], xdot[kVy]);
}

// The SQP (reused across points: its workspace is large) and Ipopt on one
// steady-state problem.
template <SteadyGoal kGoal>
class SteadySolver {
 public:
  using Nlp = SteadyNlp<kGoal>;
  using Point = PrimalDual<Nlp>;

  std::optional<Point> cold_start(const Wind& w) const {
    Nlp nlp(SteadyStateProblem<kGoal>{params_in(w)});
    Point p{Nlp::Vector::Zero(), Nlp::ConVector::Zero(), Nlp::Vector::Zero()};
    if (!nlp.initial_guess(p.x)) return std::nullopt;
    return p;
  }

  // The SQP from `start` in the wind w: fills `out`, returns the solution.
  Point solve(const Wind& w, const Point& start, SteadyPoint& out, PolarResult& totals) {
    Nlp nlp(SteadyStateProblem<kGoal>{params_in(w)});
    const auto t0 = Clock::now();
    const auto& r = sqp_->solve(nlp, start.x, start.y, start.y_bound);
    out.solve_time_us = 1e6 * seconds_since(t0);
    totals.sqp_seconds += out.solve_time_us * 1e-6;
    out.true_wind = w;
    out.iterations = r.iterations;
    out.objective = r.objective;
    out.status = to_string(r.status);
    if (r.status == SqpStatus::kEvaluationFailure) out.status += std::string(":") + to_string(r.eval_status);
    fill(r.x, out);
    if (r.solved() && !(out.acceleration <= kSteadyAcceleration)) out.status = "spurious_rk4_fixed_point";
    return {r.x, r.y, r.y_bound};
  }

  // Ipopt from the same start as the SQP; its objective against the SQP's.
  // Where it ends elsewhere (a cold Ipopt from a rough guess can), Ipopt
  // warm-started from the SQP's primal-dual solution: then it confirms the
  // SQP's point as a KKT point of the same NLP (ipopt.start says which).
  void crosscheck(const Wind& w, const Point& start, const Point& solution, SteadyPoint& out,
                  PolarResult& totals) const {
    Nlp nlp(SteadyStateProblem<kGoal>{params_in(w)});
    run_ipopt_check(solve_with_ipopt(nlp, start.x), "same_start", out, totals);
    if (out.ipopt.agrees || !out.solved()) return;
    run_ipopt_check(solve_with_ipopt(nlp, solution.x, solution.y, solution.y_bound), "sqp_solution", out, totals);
  }

 private:
  static void run_ipopt_check(const IpoptOutcome<Nlp>& ip, const char* start, SteadyPoint& out, PolarResult& totals) {
    totals.ipopt_seconds += ip.solve_time_us * 1e-6;
    IpoptCheck& c = out.ipopt;
    c.run = true;
    c.start = start;
    c.solved = ip.success;
    c.status = ip.status;
    c.iterations = ip.iterations;
    c.objective = ip.objective;
    c.agrees = ip.success && std::abs(ip.objective - out.objective) <= kAgreement * std::abs(out.objective);
  }
  static void fill(const typename Nlp::Vector& x, SteadyPoint& out) {
    for (int k = 0; k < kStateDim; ++k) out.state[k] = x[Nlp::state_index(0, k)];
    for (int k = 0; k < kControlDim; ++k) out.control[k] = x[Nlp::control_index(0, k)];
    out.speed = std::hypot(out.state[kVx], out.state[kVy]);
    out.vmg = vmg_against(out.state[kVx], out.state[kVy], out.true_wind);
    out.alpha = out.control[kAlpha];
    out.gamma = out.state[kGamma];
    out.acceleration = acceleration(out.state, out.control, out.true_wind);
  }

  std::unique_ptr<OcpSqp<Nlp>> sqp_ = std::make_unique<OcpSqp<Nlp>>();
};

// A solution for wind speed `from` as a start for wind speed `to`: every
// steady state scales with the wind (forces are quadratic in s and v), so
// velocities and positions scale by to/from.
template <class Nlp>
PrimalDual<Nlp> scaled(PrimalDual<Nlp> p, double from, double to) {
  for (int node = 0; node <= Nlp::kN; ++node) {
    for (int k : {kPx, kPy, kVx, kVy}) p.x[Nlp::state_index(node, k)] *= to / from;
  }
  return p;
}

std::string course_theorem_reason(double twa_deg, const ModelParams& p) {
  char text[256];
  std::snprintf(text, sizeof text,
                "course theorem: a steady state needs twa > 2 eps_min = %.4f deg, eps_min = %.4f deg the least "
                "drag angle atan(C_D/C_L) of sail and keel by (14), (20) within |alpha|, |gamma| <= %.0f deg; "
                "twa = %g deg",
                to_deg(min_steady_true_wind_angle(p)), to_deg(min_drag_angle(p)), to_deg(p.angle_limit), twa_deg);
  return text;
}

std::string failure_reason(const SteadyPoint& pt) {
  std::string r = "not converged (sqp: " + pt.status;
  if (pt.ipopt.run) r += ", ipopt: " + pt.ipopt.status;
  return r + "); the course theorem allows a steady state here";
}

// One course point: the SQP from the neighbour, else from the cold guess;
// then Ipopt from the start the SQP used.
using CourseSolver = SteadySolver<SteadyGoal::kCourseSpeed>;
std::optional<CourseSolver::Point> solve_course_point(CourseSolver& solver, const PolarOptions& o,
                                                       const std::optional<CourseSolver::Point>& neighbour,
                                                       SteadyPoint& pt, PolarResult& totals) {
  const Wind w = course_wind(pt.wind, pt.twa_deg * std::numbers::pi / 180.0, o.side);
  std::optional<CourseSolver::Point> start = neighbour;
  pt.start = "neighbour";
  CourseSolver::Point solution;
  if (start) solution = solver.solve(w, *start, pt, totals);
  if (!start || !pt.solved()) {
    start = solver.cold_start(w);
    pt.start = "cold";
    if (!start) {
      pt.status = "bad_initial_guess";
      return std::nullopt;
    }
    solution = solver.solve(w, *start, pt, totals);
  }
  if (o.crosscheck) solver.crosscheck(w, *start, solution, pt, totals);
  if (!pt.solved()) return std::nullopt;
  return solution;
}

// A best-VMG point: the free-course problem from its cold guess (for
// upwind the paper's appendix A, scaled to the wind speed).
template <SteadyGoal kGoal>
SteadyPoint best_vmg(double wind, const PolarOptions& o, PolarResult& totals) {
  SteadySolver<kGoal> solver;
  SteadyPoint pt;
  pt.wind = wind;
  pt.start = "cold";
  const Wind w = paper_frame_wind(wind);
  const auto start = solver.cold_start(w);
  if (!start) {
    pt.status = "bad_initial_guess";
    return pt;
  }
  const auto solution = solver.solve(w, *start, pt, totals);
  if (o.crosscheck) solver.crosscheck(w, *start, solution, pt, totals);
  pt.twa_deg = to_deg(true_wind_angle(pt.state[kVx], pt.state[kVy], w));
  if (!pt.solved()) pt.reason = "not converged";
  return pt;
}

std::vector<double> angle_grid(const PolarOptions& o) {
  std::vector<double> a;
  for (int k = 0;; ++k) {
    const double deg = o.from_deg + k * o.step_deg;
    if (deg > o.to_deg + 1e-9 * o.step_deg) break;
    a.push_back(deg);
  }
  return a;
}

}  // namespace

PolarResult sweep_polar(const PolarOptions& o) {
  const auto t0 = Clock::now();
  PolarResult res;
  CourseSolver course;
  std::optional<CourseSolver::Point> anchor;  // the first solved point of the previous wind speed
  double anchor_wind = 0.0;
  const double limit_deg = to_deg(min_steady_true_wind_angle(kPaperParams));
  for (const double wind : o.winds) {
    res.best_upwind.push_back(best_vmg<SteadyGoal::kUpwindVmg>(wind, o, res));
    res.best_downwind.push_back(best_vmg<SteadyGoal::kDownwindVmg>(wind, o, res));
    std::optional<CourseSolver::Point> neighbour;
    if (anchor) neighbour = scaled(*anchor, anchor_wind, wind);
    bool first = true;
    for (const double twa : angle_grid(o)) {
      SteadyPoint pt;
      pt.wind = wind;
      pt.twa_deg = twa;
      if (twa <= limit_deg) {
        pt.status = "no_steady_state";
        pt.reason = course_theorem_reason(twa, kPaperParams);
        res.points.push_back(pt);
        continue;
      }
      const auto solution = solve_course_point(course, o, neighbour, pt, res);
      if (solution) {
        neighbour = solution;
        if (first) {
          anchor = solution;
          anchor_wind = wind;
          first = false;
        }
      } else {
        pt.reason = failure_reason(pt);
        ++res.failures;
      }
      res.points.push_back(pt);
    }
  }
  for (const auto* list : {&res.points, &res.best_upwind, &res.best_downwind}) {
    for (const SteadyPoint& p : *list) {
      if (p.solved() && p.ipopt.run && !p.ipopt.agrees) ++res.ipopt_disagreements;
    }
  }
  for (const SteadyPoint& p : res.best_upwind) res.failures += p.solved() ? 0 : 1;
  for (const SteadyPoint& p : res.best_downwind) res.failures += p.solved() ? 0 : 1;
  res.sweep_seconds = seconds_since(t0);
  return res;
}

}  // namespace sailopt


// ---- output --------------------------------------------------------------
namespace sailopt {
namespace {

constexpr const char* kPolarUsage =
    "usage: sailopt polar [--wind LIST] [--angles FROM:TO:STEP] [--json] [--csv FILE]\n"
    "  --wind    true wind speeds, m/s, comma-separated (default 3,5,7,9)\n"
    "  --angles  true wind angles, deg, 0 <= FROM <= TO <= 180, STEP > 0 (default 30:180:5)\n";

int polar_usage_error(const std::string& message) {
  std::fprintf(stderr, "sailopt: polar: %s\n%s", message.c_str(), kPolarUsage);
  return 2;
}

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

bool parse_winds(const std::string& text, std::vector<double>& winds) {
  winds.clear();
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t comma = std::min(text.find(',', begin), text.size());
    double w;
    if (!parse_number(text.substr(begin, comma - begin), w) || !(w > 0.0)) return false;
    winds.push_back(w);
    begin = comma + 1;
  }
  return !winds.empty();
}

bool parse_angles(const std::string& text, PolarOptions& o) {
  const std::size_t a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) return false;
  return parse_number(text.substr(0, a), o.from_deg) && parse_number(text.substr(a + 1, b - a - 1), o.to_deg) &&
         parse_number(text.substr(b + 1), o.step_deg) && o.from_deg >= 0.0 && o.from_deg <= o.to_deg &&
         o.to_deg <= 180.0 && o.step_deg > 0.0;
}

double relative_gap(const SteadyPoint& p) {
  return std::abs(p.ipopt.objective - p.objective) / std::abs(p.objective);
}

// The polar table: one row per angle, one speed column per wind speed.
void print_table(const PolarOptions& o, const PolarResult& r) {
  std::printf("boat speed (m/s) by true wind angle and true wind speed; '-': no steady state, '?': not solved\n");
  std::printf("%8s", "twa deg");
  for (double w : o.winds) std::printf("  %7.3g m/s", w);
  std::printf("\n");
  const std::size_t per_wind = r.points.size() / o.winds.size();
  for (std::size_t i = 0; i < per_wind; ++i) {
    std::printf("%8.4g", r.points[i].twa_deg);
    for (std::size_t k = 0; k < o.winds.size(); ++k) {
      const SteadyPoint& p = r.points[k * per_wind + i];
      if (p.solved()) {
        std::printf("  %11.4f", p.speed);
      } else {
        std::printf("  %11s", p.status == "no_steady_state" ? "-" : "?");
      }
    }
    std::printf("\n");
  }
}

void print_best(const char* label, const std::vector<SteadyPoint>& best) {
  for (const SteadyPoint& p : best) {
    std::printf("best %-8s %5.3g m/s: twa %8.4f deg, speed %.4f m/s, vmg %+.4f m/s, alpha %.4f deg, "
                "gamma %+.4f deg, v = (%.4f, %+.4f) m/s  [%s, ipopt %s from %s]\n",
                label, p.wind, p.twa_deg, p.speed, p.vmg, to_deg(p.alpha), to_deg(p.gamma), p.state[kVx],
                p.state[kVy], p.status.c_str(), p.ipopt.run ? (p.ipopt.agrees ? "agrees" : "DISAGREES") : "off",
                p.ipopt.start.c_str());
  }
}

void print_summary(const PolarResult& r) {
  int solved = 0, checked = 0, from_solution = 0;
  double worst = 0.0;
  for (const SteadyPoint& p : r.points) {
    if (!p.solved()) continue;
    ++solved;
    if (!p.ipopt.run) continue;
    ++checked;
    from_solution += p.ipopt.start == "sqp_solution" ? 1 : 0;
    worst = std::max(worst, p.ipopt.solved ? relative_gap(p) : INFINITY);
  }
  std::printf("no steady state:%s\n", r.failures == 0 && solved == static_cast<int>(r.points.size()) ? " none" : "");
  for (const SteadyPoint& p : r.points) {
    if (!p.solved()) std::printf("  wind %g m/s, twa %g deg: %s: %s\n", p.wind, p.twa_deg, p.status.c_str(), p.reason.c_str());
  }
  std::printf("grid: %zu points, %d solved, %d not solved (not proven impossible); Ipopt: %d checked, %d of them "
              "warm from the SQP's solution after a cold Ipopt from the same start ended elsewhere; largest "
              "relative objective gap %.1e (tolerance %.0e); %d disagreements in all (grid and best VMG)\n",
              r.points.size(), solved, r.failures, checked, from_solution, worst, kAgreement, r.ipopt_disagreements);
  std::printf("sweep time %.2f s (SQP %.3f s, Ipopt %.2f s, wall clock)\n", r.sweep_seconds, r.sqp_seconds,
              r.ipopt_seconds);
}

void json_point(std::FILE* f, const SteadyPoint& p, bool full) {
  std::fprintf(f, "{\"wind\":");
  print_number(f, p.wind);
  std::fputs(",\"twa_deg\":", f);
  print_number(f, p.twa_deg);
  if (full) std::fprintf(f, ",\"status\":\"%s\"", p.status.c_str());
  std::fputs(",\"speed\":", f);
  print_number(f, p.solved() ? p.speed : NAN);
  std::fputs(",\"vmg\":", f);
  print_number(f, p.solved() ? p.vmg : NAN);
  if (full) {
    std::fputs(",\"alpha\":", f);
    print_number(f, p.solved() ? p.alpha : NAN);
    std::fputs(",\"gamma\":", f);
    print_number(f, p.solved() ? p.gamma : NAN);
    std::fprintf(f, ",\"iterations\":%d,\"ipopt_agrees\":%s,\"ipopt_start\":\"%s\"", p.iterations,
                 p.ipopt.agrees ? "true" : "false", p.ipopt.start.c_str());
  }
  std::fputc('}', f);
}

template <class Each>
void json_list(std::FILE* f, const char* key, const std::vector<SteadyPoint>& list, Each&& each) {
  std::fprintf(f, ",\"%s\":[", key);
  bool first = true;
  for (const SteadyPoint& p : list) {
    if (each(p, first)) first = false;
  }
  std::fputc(']', f);
}

void print_polar_json(std::FILE* f, const PolarResult& r) {
  std::fputs("{\"points\":[", f);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    if (i) std::fputc(',', f);
    json_point(f, r.points[i], true);
  }
  std::fputc(']', f);
  const auto best = [f](const SteadyPoint& p, bool first) {
    if (!first) std::fputc(',', f);
    json_point(f, p, false);
    return true;
  };
  json_list(f, "best_upwind", r.best_upwind, best);
  json_list(f, "best_downwind", r.best_downwind, best);
  json_list(f, "no_steady_state", r.points, [f](const SteadyPoint& p, bool first) {
    if (p.solved()) return false;
    if (!first) std::fputc(',', f);
    std::fprintf(f, "{\"wind\":%.17g,\"twa_deg\":%.17g,\"status\":\"%s\",\"reason\":\"%s\"}", p.wind, p.twa_deg,
                 p.status.c_str(), p.reason.c_str());
    return true;
  });
  std::fprintf(f, ",\"sweep_seconds\":%.6g}\n", r.sweep_seconds);
}

bool write_polar_csv(const char* path, const PolarResult& r) {
  std::FILE* f = std::fopen(path, "w");
  if (!f) return false;
  std::fputs("kind,wind,twa_deg,status,speed,vmg,alpha_deg,gamma_deg,vx,vy,iterations,ipopt_objective_rel_gap\n", f);
  const auto row = [f](const char* kind, const SteadyPoint& p) {
    std::fprintf(f, "%s,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.3g\n", kind, p.wind, p.twa_deg,
                 p.status.c_str(), p.speed, p.vmg, to_deg(p.alpha), to_deg(p.gamma), p.state[kVx], p.state[kVy],
                 p.iterations, p.ipopt.run ? relative_gap(p) : NAN);
  };
  for (const SteadyPoint& p : r.points) row("point", p);
  for (const SteadyPoint& p : r.best_upwind) row("best_upwind", p);
  for (const SteadyPoint& p : r.best_downwind) row("best_downwind", p);
  return std::fclose(f) == 0;
}

}  // namespace

int command_polar(const std::vector<std::string>& args) {
  PolarOptions o;
  std::string csv;
  bool json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--json") {
      json = true;
    } else if (a == "--wind" && has_value) {
      if (!parse_winds(args[++i], o.winds)) return polar_usage_error("bad wind list '" + args[i] + "'");
    } else if (a == "--angles" && has_value) {
      if (!parse_angles(args[++i], o)) return polar_usage_error("bad angles '" + args[i] + "'");
    } else if (a == "--csv" && has_value) {
      csv = args[++i];
    } else {
      return polar_usage_error("bad argument '" + a + "'");
    }
  }
  const PolarResult r = sweep_polar(o);
  if (json) {
    print_polar_json(stdout, r);
  } else {
    print_table(o, r);
    print_best("upwind", r.best_upwind);
    print_best("downwind", r.best_downwind);
    print_summary(r);
  }
  if (!csv.empty() && !write_polar_csv(csv.c_str(), r)) {
    std::fprintf(stderr, "sailopt: polar: cannot write %s\n", csv.c_str());
    return 1;
  }
  if (r.failures > 0 || r.ipopt_disagreements > 0) {
    std::fprintf(stderr, "sailopt: polar: %d points not solved, %d Ipopt disagreements\n", r.failures,
                 r.ipopt_disagreements);
    return 1;
  }
  return 0;
}

}  // namespace sailopt
