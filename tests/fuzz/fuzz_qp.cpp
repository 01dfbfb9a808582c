// SPDX-License-Identifier: BSD-2-Clause
// libFuzzer target for the dense QP (qp.hpp). Build and run: tests/fuzz/run.sh.
//
// The input bytes become one QP of size <2,1,3> (with a finite box, so that
// its feasibility is decided exactly) or <5,2,4>, a settings choice and a
// warm-start working set. Asserted, on every input:
//  - the solve returns (libFuzzer's -timeout catches a hang);
//  - kOptimal only at a point that passes an independent scaled KKT check,
//    its feasibility relative to the data (|side| + |row|_1), never to |x|;
//  - kInfeasible on <2,1,3> only if the problem is infeasible in exact
//    rational arithmetic (no vertex of the boxed feasible set exists);
//  - kUnbounded only with a ray (QpSolver::ray) that passes an independent
//    check, from a point feasible to the data's scale;
//  - the reported iterations never exceed the cap, the attempts 1..3;
//  - a non-optimal status keeps the last iterate or NaN, and its reported
//    feasibility is that of the point returned (the documented contract):
//    finite, or infinite only where the point's terms overflow the precision.
// Each input runs in double, then again in float: the problem rounded to
// float (whose values are then exact in double, for the checks), solved with
// the float defaults, checked at 100x the float certify_tol (the exact
// infeasibility oracle in double only, see run). Each also runs through the
// null-space QP (null_space_qp.hpp, definite Hessians only), in both
// scalars, under the same assertions.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include <gmpxx.h>

#include "sailopt/core/null_space_qp.hpp"
#include "sailopt/core/qp.hpp"
#include "bytes.hpp"

namespace {

using namespace sailopt;
constexpr double kInf = std::numeric_limits<double>::infinity();

using fuzz::Bytes;

// A value from a small alphabet that reaches the edge cases (0, tiny, huge,
// integers, +-inf for bounds) more often than raw doubles would.
double value(Bytes& in, bool bound) {
  const std::uint8_t k = in.byte(), m = in.byte();
  const double small = (int(m) - 128) / 16.0;
  switch (k % 8) {
    case 0: return 0.0;
    case 1: return small;
    case 2: return small * 1e-10;
    case 3: return small * 1e6;
    case 4: return bound ? (m & 1 ? kInf : -kInf) : small * 1e-3;
    case 5: return std::ldexp(small, int(m % 64) - 32);
    default: return std::round(small);
  }
}

template <int N, int ME, int MI>
void decode(Bytes& in, QpProblem<N, ME, MI>& qp, bool box) {
  for (int j = 0; j < N; ++j)
    for (int i = j; i < N; ++i) qp.H(i, j) = qp.H(j, i) = value(in, false);
  if (in.byte() % 2) qp.H = (qp.H * qp.H.transpose()).eval();  // often PSD (or definite)
  for (int j = 0; j < N; ++j) qp.g[j] = value(in, false);
  for (int i = 0; i < ME; ++i) {
    for (int j = 0; j < N; ++j) qp.A(i, j) = value(in, false);
    qp.b[i] = value(in, false);
  }
  for (int i = 0; i < MI; ++i) {
    for (int j = 0; j < N; ++j) qp.C(i, j) = value(in, false);
    const double a = value(in, true), b = value(in, true);
    qp.cl[i] = std::fmin(a, b);
    qp.cu[i] = in.byte() % 4 == 0 ? qp.cl[i] : std::fmax(a, b);
  }
  for (int j = 0; j < N; ++j) {
    double a = value(in, true), b = value(in, true);
    if (box) {  // finite box: the feasible set is a polytope, checked by its vertices
      a = std::isfinite(a) ? a : -100.0;
      b = std::isfinite(b) ? b : 100.0;
    }
    qp.xl[j] = std::fmin(a, b);
    qp.xu[j] = std::fmax(a, b);
  }
}

// Each side lo <= v <= up within tol (|side| + unit), the data's scale
// (unit = |row|_1, 1 for a bound); for a nonzero multiplier y also the side
// it belongs to (y < 0: lower, y > 0: upper).
bool side_ok(double v, double unit, double lo, double up, double y, double tol) {
  const bool low = lo > -kInf && !(lo - v <= tol * (unit + std::fabs(lo)));
  const bool high = up < kInf && !(v - up <= tol * (unit + std::fabs(up)));
  const bool comp = (y < 0 && !(v - lo <= tol * (unit + std::fabs(lo)))) || (y > 0 && !(up - v <= tol * (unit + std::fabs(up))));
  if (low || high || comp) std::fprintf(stderr, "side: v %g lo %g up %g y %g (%d%d%d)\n", v, lo, up, y, low, high, comp);
  return !(low || high || comp);
}

// Every row and bound at x (long double sums), with multipliers y or none.
template <int N, int ME, int MI, class R>
bool feasible(const QpProblem<N, ME, MI>& qp, const R& r, bool with_multipliers, double tol) {
  auto dot = [&](const auto& row) {
    long double v = 0;
    for (int j = 0; j < N; ++j) v += static_cast<long double>(row[j]) * r.x[j];
    return double(v);
  };
  for (int k = 0; k < ME; ++k)
    if (!side_ok(dot(qp.A.row(k)), qp.A.row(k).template lpNorm<1>(), qp.b[k], qp.b[k], 0.0, tol)) return false;
  for (int k = 0; k < MI; ++k)
    if (!side_ok(dot(qp.C.row(k)), qp.C.row(k).template lpNorm<1>(), qp.cl[k], qp.cu[k],
                 with_multipliers ? r.y_ineq[k] : 0.0, tol))
      return false;
  for (int j = 0; j < N; ++j)
    if (!side_ok(r.x[j], 1.0, qp.xl[j], qp.xu[j], with_multipliers ? r.y_bound[j] : 0.0, tol)) return false;
  return true;
}

// Independent KKT check at tol (100x the solver's certify_tol: 1e-7 in
// double), on the data the solver saw and its point, in double.
template <int N, int ME, int MI, class R>
bool kkt_ok(const QpProblem<N, ME, MI>& qp, const R& r, double tol, double floor) {
  double res = 0.0, scale = 0.0;  // norm-wise, as qp.hpp documents its certificate
  for (int i = 0; i < N; ++i) {
    long double s = qp.g[i] + r.y_bound[i];
    double a = std::fabs(qp.g[i]);
    for (int j = 0; j < N; ++j) {
      const double h = i >= j ? qp.H(i, j) : qp.H(j, i);
      s += static_cast<long double>(h) * r.x[j];
      a += std::fabs(h * r.x[j]);
    }
    for (int k = 0; k < ME; ++k) s += static_cast<long double>(qp.A(k, i)) * r.y_eq[k];
    for (int k = 0; k < MI; ++k) s += static_cast<long double>(qp.C(k, i)) * r.y_ineq[k];
    res = std::fmax(res, std::fabs(double(s)));
    scale = std::fmax(scale, a);
  }
  // Products below the normal range lose their relative accuracy (the terms
  // themselves underflow): the smallest normal number of the precision the
  // solver ran in is the floor (a float solve cannot resolve a residual of
  // 1e-46, the size of its terms, which all round to zero there).
  if (!(res <= tol * scale + floor)) {
    std::fprintf(stderr, "stationarity %g vs terms %g\n", res, scale);
    return false;
  }
  return feasible(qp, r, true, tol);
}

// The ray of kUnbounded, checked from the data: |d|_inf = 1, H d ~ 0 and
// g'd < 0 (relative to |H|, |g|), each row and bound with a finite side in
// d's direction flat along d (1e-7 of |row|_1), and x feasible.
// Does some row's sum of |a_ij x_j| (in double) exceed half of big, the
// largest number of the solver's precision? Then its residual may overflow
// there: an infinite feasibility is the honest measure of such a point.
template <int N, int ME, int MI, class R>
bool terms_overflow(const QpProblem<N, ME, MI>& qp, const R& r, double big) {
  const Eigen::Matrix<double, N, 1> ax = r.x.cwiseAbs();
  double most = ax.template lpNorm<Eigen::Infinity>();
  if constexpr (ME > 0) most = std::fmax(most, (qp.A.cwiseAbs() * ax).template lpNorm<Eigen::Infinity>());
  if constexpr (MI > 0) most = std::fmax(most, (qp.C.cwiseAbs() * ax).template lpNorm<Eigen::Infinity>());
  return most > big / 2;
}

template <int N, int ME, int MI, class R, class V>
bool ray_ok(const QpProblem<N, ME, MI>& qp, const R& r, const V& d, double tol) {
  if (!d.allFinite() || std::fabs(d.template lpNorm<Eigen::Infinity>() - 1.0) > tol) return false;
  const double hmax = qp.H.template triangularView<Eigen::Lower>().toDenseMatrix().cwiseAbs().maxCoeff();
  const Eigen::Matrix<double, N, 1> hd = qp.H.template selfadjointView<Eigen::Lower>() * d;
  if (!(hd.template lpNorm<Eigen::Infinity>() <= tol * hmax * N)) return false;
  if (!(qp.g.dot(d) < 0.0)) return false;
  auto flat = [&](double v, double unit, double lo, double up) {
    return !((v > tol * unit && up < kInf) || (v < -tol * unit && lo > -kInf));
  };
  for (int k = 0; k < ME; ++k)
    if (!flat(qp.A.row(k).dot(d), qp.A.row(k).template lpNorm<1>(), qp.b[k], qp.b[k])) return false;
  for (int k = 0; k < MI; ++k)
    if (!flat(qp.C.row(k).dot(d), qp.C.row(k).template lpNorm<1>(), qp.cl[k], qp.cu[k])) return false;
  for (int j = 0; j < N; ++j)
    if (!flat(d[j], 1.0, qp.xl[j], qp.xu[j])) return false;
  return feasible(qp, r, false, tol);
}

// Exact feasibility of <2,1,3> with a finite box, in rational arithmetic
// (GMP): every double is a rational, so the answer has no tolerance. A
// nonempty polytope has a vertex, the intersection of two of its boundary
// lines; the problem is feasible iff one such intersection satisfies every
// constraint exactly. (A floating-point check with a relative tolerance is
// not an oracle: with cancelling terms it accepts points that miss a
// constraint by O(1): test "qp regression: fuzz, parallel equalities ...".)
// A side at infinity bounds nothing; lo = +inf or up = -inf excludes everything.
struct ExactRow {
  mpq_class a0, a1, lo, up;
  bool has_lo, has_up, empty;
};

bool satisfies(const ExactRow& r, const mpq_class& x, const mpq_class& y) {
  const mpq_class v = r.a0 * x + r.a1 * y;
  return !r.empty && (!r.has_lo || v >= r.lo) && (!r.has_up || v <= r.up);
}

void exact_rows(const QpProblem<2, 1, 3>& qp, ExactRow (&rows)[6]) {
  auto set = [](ExactRow& r, double a0, double a1, double lo, double up) {
    r = {mpq_class(a0), mpq_class(a1), mpq_class(std::isfinite(lo) ? lo : 0.0), mpq_class(std::isfinite(up) ? up : 0.0),
         std::isfinite(lo), std::isfinite(up), lo == kInf || up == -kInf};
  };
  set(rows[0], qp.A(0, 0), qp.A(0, 1), qp.b[0], qp.b[0]);
  for (int i = 0; i < 3; ++i) set(rows[1 + i], qp.C(i, 0), qp.C(i, 1), qp.cl[i], qp.cu[i]);
  set(rows[4], 1.0, 0.0, qp.xl[0], qp.xu[0]);
  set(rows[5], 0.0, 1.0, qp.xl[1], qp.xu[1]);
}

bool feasible_2d(const QpProblem<2, 1, 3>& qp) {
  ExactRow rows[6];
  exact_rows(qp, rows);
  struct Line {
    const mpq_class *a0, *a1, *c;
  };
  Line lines[12];
  int k = 0;
  for (int i = 0; i < 6; ++i) {
    if (rows[i].a0 == 0 && rows[i].a1 == 0) continue;
    if (rows[i].has_lo) lines[k++] = {&rows[i].a0, &rows[i].a1, &rows[i].lo};
    if (rows[i].has_up) lines[k++] = {&rows[i].a0, &rows[i].a1, &rows[i].up};
  }
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      const Line &p = lines[i], &q = lines[j];
      const mpq_class det = *p.a0 * *q.a1 - *p.a1 * *q.a0;
      if (det == 0) continue;
      const mpq_class x = (*p.c * *q.a1 - *p.a1 * *q.c) / det, y = (*p.a0 * *q.c - *p.c * *q.a0) / det;
      bool all = true;
      for (int r = 0; r < 6 && all; ++r) all = satisfies(rows[r], x, y);
      if (all) return true;
    }
  return false;
}

[[noreturn]] void finding(const char* what, QpStatus status) {
  std::fprintf(stderr, "QP fuzz finding: %s (status %s)\n", what, to_string(status));
  std::abort();
}

template <int N, int ME, int MI>
struct PointInDouble {
  Eigen::Matrix<double, N, 1> x, y_bound;
  Eigen::Matrix<double, ME, 1> y_eq;
  Eigen::Matrix<double, MI, 1> y_ineq;
};

template <int N, int ME, int MI, class Scalar>
using DenseQp = QpSolver<N, ME, MI, NoProbe, QpHessian::kSemidefinite, Scalar>;
template <int N, int ME, int MI, class Scalar>
using NullSpaceQp = NullSpaceQpSolver<N, ME, MI, NoProbe, QpHessian::kDefinite, Scalar>;

template <int N, int ME, int MI, class Scalar, template <int, int, int, class> class Solver>
void run(Bytes& in, bool check_feasibility) {
  static QpProblem<N, ME, MI> qp;
  static QpProblem<N, ME, MI, Scalar> qs;
  static Solver<N, ME, MI, Scalar> solver;
  decode(in, qp, check_feasibility);
  convert_problem(qp, qs);
  convert_problem(qs, qp);
  BasicQpSettings<Scalar> set;
  if (in.byte() % 8 == 0) set.max_iterations = 1 + in.byte() % 8;
  const int cap = set.max_iterations > 0 ? set.max_iterations : qp_auto_max_iterations(N, ME, MI);
  QpWorkingSet<N, MI> ws;
  for (auto& w : ws.rows) w = static_cast<signed char>(int(in.byte() % 3) - 1);
  for (auto& w : ws.bounds) w = static_cast<signed char>(int(in.byte() % 3) - 1);
  const bool warm = in.byte() % 2;
  const auto& r = solver.solve(qs, set, warm ? &ws : nullptr);
  if (r.iterations > cap) finding("more iterations than the cap", r.status);
  if (r.attempts > 3) finding("more than three attempts", r.status);
  const double tol = 100 * double(set.certify_tol);
  const PointInDouble<N, ME, MI> p{r.x.template cast<double>(), r.y_bound.template cast<double>(),
                                   r.y_eq.template cast<double>(), r.y_ineq.template cast<double>()};
  if (r.status == QpStatus::kOptimal) {
    if (!kkt_ok(qp, p, tol, double(std::numeric_limits<Scalar>::min()))) finding("optimal at a point failing the independent KKT check", r.status);
  } else if (r.status == QpStatus::kUnbounded) {
    if constexpr (requires { solver.ray(); }) {
      const Eigen::Matrix<double, N, 1> ray = solver.ray().template cast<double>();
      if (!ray_ok(qp, p, ray, tol)) finding("unbounded without a ray that passes the independent check", r.status);
    } else {
      finding("unbounded from a solver of definite Hessians", r.status);
    }
  } else if (r.x.allFinite() && !std::isfinite(r.kkt.feasibility) &&
             !(std::isinf(r.kkt.feasibility) && terms_overflow(qp, p, double(std::numeric_limits<Scalar>::max())))) {
    finding("a non-optimal iterate without its residuals", r.status);
  }
  // The exact oracle in double only: float's Farkas check, at its
  // certify_tol (2.3e-5 relative), also accepts a feasible set thinner than
  // that relative to its terms (found: a sliver of relative width ~1e-6
  // between an equality and a bound), which is infeasible to float's
  // rounding but not exactly.
  // The dense QP only: the null-space QP certifies infeasibility on its
  // reduced problem, whose sides carry the transformation's rounding
  // (null_space_qp.hpp), so a feasible set thinner than that may be
  // infeasible to it (found: an equality and a bound meeting in one point).
  constexpr bool kDense = std::is_same_v<Solver<N, ME, MI, Scalar>, DenseQp<N, ME, MI, Scalar>>;
  if constexpr (N == 2 && ME == 1 && MI == 3 && std::is_same_v<Scalar, double> && kDense) {
    if (check_feasibility && r.status == QpStatus::kInfeasible && feasible_2d(qp))
      finding("infeasible, but a vertex of the feasible set exists", r.status);
  }
}

template <class Scalar, template <int, int, int, class> class Solver>
void run_input(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  if (in.byte() % 2)
    run<2, 1, 3, Scalar, Solver>(in, true);
  else
    run<5, 2, 4, Scalar, Solver>(in, false);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run_input<double, DenseQp>(data, size);
  run_input<float, DenseQp>(data, size);
  run_input<double, NullSpaceQp>(data, size);
  run_input<float, NullSpaceQp>(data, size);
  return 0;
}
