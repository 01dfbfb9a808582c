// SPDX-License-Identifier: BSD-2-Clause
// libFuzzer target for the SQP (sqp.hpp) on the paper's close-hauled problem
// (N = 1, 12 variables: cheap enough for ~100 solves a second under the
// sanitizers). Build and run: tests/fuzz/run.sh.
//
// The input bytes change (the first byte selects the groups; then each
// field with probability 1/8; all-zero bytes are the paper's problem from
// the paper's guess): every SqpSettings and QpSettings field, every
// ModelParams field, dt and the wind of the problem data, the initial guess
// and the warm-start multipliers. Asserted,
// on every input:
//  - the solve returns (libFuzzer's -timeout catches a hang);
//  - settings that check_settings refuses give invalid_input naming that
//    field; a model value outside its documented range (params.hpp:
//    judged here from the value itself), a bad dt or a non-finite wind give
//    invalid_input / problem_data; a non-finite guess gives initial_guess;
//  - valid input is never refused, and the QP never refuses settings that
//    the SQP accepted (no qp_failure with invalid_settings);
//  - solved only at a point that passes the independent KKT check of
//    host/kkt.hpp within the settings' tolerances.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "bytes.hpp"
#include "host/kkt.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace {

using namespace sailopt;
using fuzz::Bytes;
using Nlp = CloseHauled;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool chosen(Bytes& in) { return (in.byte() & 7) == 7; }

// A setting: its default, or (1/8) one of the values at and beyond the edges
// of the documented ranges, in (0, 1) and (0, inf) alike.
double setting(Bytes& in, double d) {
  if (!chosen(in)) return d;
  const std::uint8_t k = in.byte();
  const double values[] = {kNan, -d, 0.0, kInf, 1.0, std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0), 0.5,
                           1e-300, d * 1e-4, d * 1e4, d * (0.5 + (k >> 4) / 8.0)};
  return values[k % 12];
}
int count(Bytes& in, int d) {
  if (!chosen(in)) return d;
  const int values[] = {-1, 0, 1, 2, d / 2, 2 * d, 1000, 1001};
  return values[in.byte() % 8];
}

SqpSettings decode_settings(Bytes& in) {
  SqpSettings s;
  if (chosen(in)) s.max_iterations = in.byte() % 3 == 0 ? -1 : in.byte() % 101;  // >100: slow, not new
  if (chosen(in)) s.hessian = static_cast<HessianMode>(in.byte() % 3);           // 2: out of range
  for (double* v : {&s.stationarity_tol, &s.feasibility_tol, &s.complementarity_tol, &s.armijo, &s.backtrack,
                    &s.min_step, &s.regularisation_start, &s.regularisation_growth, &s.regularisation_max,
                    &s.elastic_weight, &s.infeasible_xi})
    *v = setting(in, *v);
  s.max_step_trials = count(in, s.max_step_trials);
  s.max_convexify_attempts = count(in, s.max_convexify_attempts);
  if (chosen(in)) s.second_order_correction = !s.second_order_correction;
  QpSettings& q = s.qp;
  q.max_iterations = count(in, q.max_iterations);
  for (double* v : {&q.feasibility_tol, &q.multiplier_tol, &q.dependency_tol, &q.hessian_pivot_tol,
                    &q.refinement_sign_tol, &q.certify_tol, &q.semidefinite_tol, &q.proximal_weight, &q.ray_tol})
    *v = setting(in, *v);
  q.refinement_steps = count(in, q.refinement_steps);
  if (chosen(in)) q.definite_only = !q.definite_only;
  return s;
}

// A physical value: its default, or (1/8) NaN, +-inf, 0, its negative, or a
// rescaling of it. `ok` is cleared when the value leaves its range, judged
// here by the field's kind as params.hpp documents it.
enum class Kind { kPositive, kLimit, kFinite };  // finite > 0; >= 0 or +inf; finite
double physical(Bytes& in, double d, Kind kind, bool& ok) {
  if (!chosen(in)) return d;
  const std::uint8_t k = in.byte();
  const double values[] = {kNan, kInf, -kInf, 0.0, -d, d * 0.5, d * 2.0, d * (0.75 + (k >> 3) / 64.0)};
  const double v = values[k % 8];
  const bool valid = kind == Kind::kPositive ? std::isfinite(v) && v > 0.0
                     : kind == Kind::kLimit  ? v >= 0.0
                                             : std::isfinite(v);
  ok = ok && valid;
  return v;
}

ModelParams decode_params(Bytes& in, bool& ok) {
  ModelParams p = kPaperParams;
  for (double* v : {&p.rho_air, &p.rho_water, &p.mass, &p.sail_area, &p.lateral_area, &p.lift_threshold,
                    &p.min_boat_speed, &p.min_apparent_wind})
    *v = physical(in, *v, Kind::kPositive, ok);
  p.wind_x = physical(in, p.wind_x, Kind::kFinite, ok);
  p.wind_y = physical(in, p.wind_y, Kind::kFinite, ok);
  p.angle_limit = physical(in, p.angle_limit, Kind::kLimit, ok);
  p.turn_rate_limit = physical(in, p.turn_rate_limit, Kind::kLimit, ok);
  return p;
}

// The guess: the paper's (appendix A, simulated) with some entries moved,
// scaled or made non-finite; the warm-start multipliers zero or fuzzed.
bool decode_start(Bytes& in, const Nlp::Vector& paper, Nlp::Vector& x0, Nlp::ConVector& y0) {
  bool finite = true;
  x0 = paper;
  for (int j = 0; j < Nlp::kVars; ++j) {
    if (!chosen(in)) continue;
    const std::uint8_t k = in.byte(), m = in.byte();
    const double small = (int(m) - 128) / 32.0;
    const double values[] = {x0[j] + small, x0[j] * small, small, x0[j] + small * 1e-6, kNan, kInf};
    x0[j] = values[k % 6];
    finite = finite && std::isfinite(x0[j]);
  }
  y0.setZero();
  for (int i = 0; i < Nlp::kCons; ++i) {
    if (!chosen(in)) continue;
    const std::uint8_t m = in.byte();
    y0[i] = m == 255 ? kNan : (int(m) - 128) / 8.0;
    finite = finite && std::isfinite(y0[i]);
  }
  return finite;
}

using Result = OcpSqp<Nlp>::Result;

[[noreturn]] void finding(const char* what, const Result& r) {
  std::fprintf(stderr, "SQP fuzz finding: %s (status %s, input %s, qp %s, model %s, %d iterations)\n", what,
               to_string(r.status), to_string(r.invalid_input), to_string(r.qp_status), to_string(r.eval_status),
               r.iterations);
  std::abort();
}

// The independent check of a solved point: host/kkt.hpp's residuals from the
// NLP's own functions, within the settings' tolerances; the slack is the
// rounding of a residual summed in another order than the SQP's (~1e3 eps
// of the largest term, the multipliers' size).
void check_solved(Nlp& nlp, const SqpSettings& s, const Result& r) {
  const NlpKkt k = kkt_residuals(nlp, r.x, r.y, r.y_bound);
  const double terms = 1.0 + r.y.lpNorm<Eigen::Infinity>() + r.y_bound.lpNorm<Eigen::Infinity>() +
                       r.x.lpNorm<Eigen::Infinity>();
  const double slack = 1e3 * std::numeric_limits<double>::epsilon() * terms;
  if (!(k.stationarity <= s.stationarity_tol + slack && k.feasibility <= s.feasibility_tol + slack &&
        k.complementarity <= s.complementarity_tol + slack)) {
    std::fprintf(stderr, "independent KKT: %g %g %g, tolerances %g %g %g, slack %g\n", k.stationarity,
                 k.feasibility, k.complementarity, s.stationarity_tol, s.feasibility_tol, s.complementarity_tol,
                 slack);
    finding("solved at a point failing the independent KKT check", r);
  }
}

// What the solve must say about its input, in the order Sqp::solve checks it.
void check_status(Nlp& nlp, const SqpSettings& s, bool problem_ok, bool start_ok, const Result& r) {
  const InputError setting = check_settings(s);
  const InputError expected = setting != InputError::kNone ? setting
                              : !problem_ok                ? InputError::kProblemData
                              : !start_ok                  ? InputError::kInitialGuess
                                                           : InputError::kNone;
  if (expected != InputError::kNone) {
    if (r.status != SqpStatus::kInvalidInput || r.invalid_input != expected) finding("bad input not refused as such", r);
    return;
  }
  if (r.status == SqpStatus::kInvalidInput) finding("valid input refused", r);
  if (r.status == SqpStatus::kQpFailure && r.qp_status == QpStatus::kInvalidSettings)
    finding("the QP refused settings the SQP accepted", r);
  if (r.iterations > s.max_iterations) finding("more iterations than max_iterations", r);
  if (r.solved()) check_solved(nlp, s, r);
}

const Nlp::Vector& paper_guess() {
  static Nlp::Vector x;
  static const bool ok = [] {
    Nlp nlp;
    return nlp.initial_guess(x);
  }();
  if (!ok) std::abort();  // the paper's own guess must simulate
  return x;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static OcpSqp<Nlp> sqp;  // large: static storage
  Bytes in{data, size};
  const std::uint8_t mode = in.byte();  // which groups change: the settings, the model, or neither
  const SqpSettings settings = mode & 1 ? decode_settings(in) : SqpSettings{};
  bool problem_ok = true;
  const ModelParams params = mode & 2 ? decode_params(in, problem_ok) : kPaperParams;
  bool dt_ok = true;
  const double dt = physical(in, 0.1, Kind::kPositive, dt_ok);
  Nlp nlp{Nlp::Problem(dt, params)};
  for (double& w : nlp.data().parameters) w = physical(in, w, Kind::kFinite, problem_ok);
  problem_ok = problem_ok && dt_ok;
  Nlp::Vector x0;
  Nlp::ConVector y0;
  const bool start_ok = decode_start(in, paper_guess(), x0, y0);
  sqp.set_settings(settings);
  const Result& r = sqp.solve(nlp, x0, y0, Nlp::Vector::Zero());
  check_status(nlp, settings, problem_ok, start_ok, r);
  return 0;
}
