// libFuzzer target for the dense QP (qp.hpp). Build and run: tests/fuzz/run.sh.
//
// The input bytes become one QP of size <2,1,3> (checked for feasibility by
// vertex enumeration) or <5,2,4>, a settings choice and a warm-start working
// set. Asserted, on every input:
//  - the solve returns (libFuzzer's -timeout catches a hang);
//  - kOptimal only at a point that passes an independent scaled KKT check;
//  - kInfeasible on <2,1,3> only if no vertex of the (boxed) feasible set
//    exists, to a tolerance;
//  - every non-optimal status returns NaN for x (the documented contract).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "sailopt/core/qp.hpp"

namespace {

using namespace sailopt;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  // A value from a small alphabet that reaches the edge cases (0, tiny,
  // huge, integers, +-inf for bounds) more often than raw doubles would.
  double value(bool bound) {
    const std::uint8_t k = byte(), m = byte();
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
};

template <int N, int ME, int MI>
void decode(Bytes& in, QpProblem<N, ME, MI>& qp, bool box) {
  for (int j = 0; j < N; ++j)
    for (int i = j; i < N; ++i) qp.H(i, j) = qp.H(j, i) = in.value(false);
  if (in.byte() % 2) qp.H = (qp.H * qp.H.transpose()).eval();  // often PSD (or definite)
  for (int j = 0; j < N; ++j) qp.g[j] = in.value(false);
  for (int i = 0; i < ME; ++i) {
    for (int j = 0; j < N; ++j) qp.A(i, j) = in.value(false);
    qp.b[i] = in.value(false);
  }
  for (int i = 0; i < MI; ++i) {
    for (int j = 0; j < N; ++j) qp.C(i, j) = in.value(false);
    const double a = in.value(true), b = in.value(true);
    qp.cl[i] = std::fmin(a, b);
    qp.cu[i] = in.byte() % 4 == 0 ? qp.cl[i] : std::fmax(a, b);
  }
  for (int j = 0; j < N; ++j) {
    double a = in.value(true), b = in.value(true);
    if (box) {  // finite box: the feasible set is a polytope, checked by its vertices
      a = std::isfinite(a) ? a : -100.0;
      b = std::isfinite(b) ? b : 100.0;
    }
    qp.xl[j] = std::fmin(a, b);
    qp.xu[j] = std::fmax(a, b);
  }
}

// Independent KKT check (the solver's certify_tol is 1e-9; this is 1e-7).
template <int N, int ME, int MI, class R>
bool kkt_ok(const QpProblem<N, ME, MI>& qp, const R& r) {
  const double tol = 1e-7;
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
  if (!(res <= tol * scale)) {
    std::fprintf(stderr, "stationarity %g vs terms %g\n", res, scale);
    return false;
  }
  auto side = [&](double v, double av, double lo, double up, double y) {
    const bool low = lo > -kInf && !(lo - v <= tol * (av + std::fabs(lo)));
    const bool high = up < kInf && !(v - up <= tol * (av + std::fabs(up)));
    const bool comp = (y < 0 && !(v - lo <= tol * (av + std::fabs(lo)))) || (y > 0 && !(up - v <= tol * (av + std::fabs(up))));
    if (low || high || comp) std::fprintf(stderr, "side: v %g lo %g up %g y %g (%d%d%d)\n", v, lo, up, y, low, high, comp);
    return !(low || high || comp);
  };
  for (int k = 0; k < ME; ++k)
    if (!side(qp.A.row(k).dot(r.x), qp.A.row(k).cwiseAbs().dot(r.x.cwiseAbs()) + qp.A.row(k).template lpNorm<1>(), qp.b[k],
              qp.b[k], 0.0))
      return false;
  for (int k = 0; k < MI; ++k)
    if (!side(qp.C.row(k).dot(r.x), qp.C.row(k).cwiseAbs().dot(r.x.cwiseAbs()) + qp.C.row(k).template lpNorm<1>(), qp.cl[k],
              qp.cu[k], r.y_ineq[k]))
      return false;
  for (int j = 0; j < N; ++j)
    if (!side(r.x[j], std::fabs(r.x[j]) + 1.0, qp.xl[j], qp.xu[j], r.y_bound[j])) return false;
  return true;
}

// Feasibility of <2,1,3> with a finite box by vertex enumeration: a nonempty
// polytope has a vertex, the intersection of two of its boundary lines.
bool feasible_2d(const QpProblem<2, 1, 3>& qp) {
  double a[11][2], c[11];  // 1 equality, 3 two-sided rows, 2 two-sided bounds
  int m = 0;
  auto line = [&](double u, double v, double w) {
    if (std::isfinite(w) && (u != 0 || v != 0)) a[m][0] = u, a[m][1] = v, c[m++] = w;
  };
  line(qp.A(0, 0), qp.A(0, 1), qp.b[0]);
  for (int i = 0; i < 3; ++i) {
    line(qp.C(i, 0), qp.C(i, 1), qp.cl[i]);
    line(qp.C(i, 0), qp.C(i, 1), qp.cu[i]);
  }
  for (int j = 0; j < 2; ++j) {
    line(j == 0, j == 1, qp.xl[j]);
    line(j == 0, j == 1, qp.xu[j]);
  }
  auto ok = [&](double x, double y) {  // relative 1e-6, 1e3 x looser than the certificate
    const double t = 1e-6;
    auto in = [&](double v, double s, double lo, double up) {
      return (lo == -kInf || v >= lo - t * (s + std::fabs(lo))) && (up == kInf || v <= up + t * (s + std::fabs(up)));
    };
    bool f = in(qp.A(0, 0) * x + qp.A(0, 1) * y, std::fabs(qp.A(0, 0) * x) + std::fabs(qp.A(0, 1) * y), qp.b[0], qp.b[0]);
    for (int i = 0; i < 3; ++i)
      f = f && in(qp.C(i, 0) * x + qp.C(i, 1) * y, std::fabs(qp.C(i, 0) * x) + std::fabs(qp.C(i, 1) * y), qp.cl[i], qp.cu[i]);
    return f && in(x, std::fabs(x), qp.xl[0], qp.xu[0]) && in(y, std::fabs(y), qp.xl[1], qp.xu[1]);
  };
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      const double det = a[i][0] * a[j][1] - a[i][1] * a[j][0];
      if (det == 0) continue;
      const double x = (c[i] * a[j][1] - a[i][1] * c[j]) / det, y = (a[i][0] * c[j] - c[i] * a[j][0]) / det;
      if (ok(x, y)) return true;
    }
  return false;
}

[[noreturn]] void finding(const char* what, QpStatus status) {
  std::fprintf(stderr, "QP fuzz finding: %s (status %s)\n", what, to_string(status));
  std::abort();
}

template <int N, int ME, int MI>
void run(Bytes& in, bool check_feasibility) {
  static QpProblem<N, ME, MI> qp;
  static QpSolver<N, ME, MI> solver;
  decode(in, qp, check_feasibility);
  QpSettings set;
  if (in.byte() % 8 == 0) set.max_iterations = 1 + in.byte() % 8;
  QpWorkingSet<N, MI> ws;
  for (auto& w : ws.rows) w = static_cast<signed char>(int(in.byte() % 3) - 1);
  for (auto& w : ws.bounds) w = static_cast<signed char>(int(in.byte() % 3) - 1);
  const bool warm = in.byte() % 2;
  const auto& r = solver.solve(qp, set, warm ? &ws : nullptr);
  if (r.status == QpStatus::kOptimal) {
    if (!kkt_ok(qp, r)) finding("optimal at a point failing the independent KKT check", r.status);
  } else if (!std::isnan(r.x[0])) {
    finding("a non-optimal status returned a point", r.status);
  }
  if constexpr (N == 2 && ME == 1 && MI == 3) {
    if (check_feasibility && r.status == QpStatus::kInfeasible && feasible_2d(qp))
      finding("infeasible, but a vertex of the feasible set exists", r.status);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  if (in.byte() % 2)
    run<2, 1, 3>(in, true);
  else
    run<5, 2, 4>(in, false);
  return 0;
}
