// SPDX-License-Identifier: BSD-2-Clause
// sailopt's header-only library from a project that adds its source tree:
// min 1/2 |x|^2 - x1 - x2 subject to x1 + x2 = 1, whose optimum is
// x = (0.5, 0.5): stationarity x_i = 1 - y and x1 + x2 = 1 give y = 1/2.
#include <cmath>
#include <cstdio>
#include <limits>

#include "sailopt/core/qp.hpp"

int main() {
  sailopt::QpProblem<2, 1, 0> qp;
  const double inf = std::numeric_limits<double>::infinity();
  qp.H.setIdentity();
  qp.g.setConstant(-1.0);
  qp.A << 1.0, 1.0;
  qp.b << 1.0;
  qp.xl.setConstant(-inf);
  qp.xu.setConstant(inf);
  static sailopt::QpSolver<2, 1, 0> solver;
  const auto& r = solver.solve(qp);
  std::printf("%s: x = (%.6f, %.6f)\n", sailopt::to_string(r.status), r.x[0], r.x[1]);
  const bool ok = r.status == sailopt::QpStatus::kOptimal && std::abs(r.x[0] - 0.5) <= 1e-12 &&
                  std::abs(r.x[1] - 0.5) <= 1e-12;  // a 2x2 solve: to rounding
  return ok ? 0 : 1;
}
