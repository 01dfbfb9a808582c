// SPDX-License-Identifier: BSD-2-Clause
// An independent check of a QP result's KKT conditions, from the problem's
// data alone (none of the solver's internals or its own certificate).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "sailopt/core/qp.hpp"

namespace sailopt {

// Independent check, relative to the size of the terms (the data reach
// 1e99): stationarity <= 1e-7 * (|H||x| + |g|) and each violation <= 1e-7 *
// (|bound| + |row|_1), the data's scale (not |row||x|, which a wrong x far out
// would widen): 100 x looser than the solver's own certificate (1e-9), so only
// a wrong point, not evaluation order, fails it. Each multiplier has the
// sign of its side (y < 0 at a lower side, y > 0 at an upper one, the
// published convention) and is nonzero only where that side holds with
// equality, to the same tolerance (complementarity).
template <int N, int ME, int MI, class R>
bool independent_kkt(const QpProblem<N, ME, MI>& qp, const R& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double stat = 0, scale = 0;
  for (int i = 0; i < N; ++i) {
    double s = qp.g[i] + r.y_bound[i], a = std::fabs(qp.g[i]);
    for (int j = 0; j < N; ++j) {
      const double h = i >= j ? qp.H(i, j) : qp.H(j, i);
      s += h * r.x[j];
      a += std::fabs(h * r.x[j]);
    }
    if constexpr (ME > 0)
      for (int k = 0; k < ME; ++k) s += qp.A(k, i) * r.y_eq[k];
    if constexpr (MI > 0)
      for (int k = 0; k < MI; ++k) s += qp.C(k, i) * r.y_ineq[k];
    stat = std::max(stat, std::fabs(s));
    scale = std::max(scale, a);
  }
  // + the smallest normal double: products below the normal range underflow
  // and lose their relative accuracy (a reproducer of test_qp_regressions.cpp).
  bool ok = stat <= 1e-7 * scale + std::numeric_limits<double>::min();
  auto side = [&](double v, double av, double lo, double up, double y) {
    const double lo_tol = 1e-7 * (av + std::fabs(lo)), up_tol = 1e-7 * (av + std::fabs(up));
    if (lo > -kInf) ok = ok && lo - v <= lo_tol;
    if (up < kInf) ok = ok && v - up <= up_tol;
    if (y < 0.0) ok = ok && lo > -kInf && v - lo <= lo_tol;
    if (y > 0.0) ok = ok && up < kInf && up - v <= up_tol;
  };
  if constexpr (ME > 0)
    for (int k = 0; k < ME; ++k)
      side(qp.A.row(k).dot(r.x), qp.A.row(k).template lpNorm<1>(), qp.b[k], qp.b[k], 0.0);
  if constexpr (MI > 0)
    for (int k = 0; k < MI; ++k)
      side(qp.C.row(k).dot(r.x), qp.C.row(k).template lpNorm<1>(), qp.cl[k], qp.cu[k], r.y_ineq[k]);
  for (int j = 0; j < N; ++j) side(r.x[j], 1.0, qp.xl[j], qp.xu[j], r.y_bound[j]);
  return ok;
}

}  // namespace sailopt
