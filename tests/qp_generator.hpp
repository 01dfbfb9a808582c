// SPDX-License-Identifier: BSD-2-Clause
// The QP tests' problems with a known optimum (DAQP-style, from chosen KKT
// data) and an independent check of a returned point, shared by the double
// and the float tests (test_qp.cpp, test_qp_float.cpp).
#pragma once

// GCC 12 reports a false -Wuse-after-free inside Eigen 3.4's aligned_free
// when dynamic-size temporaries are inlined at -O2; the warning is Eigen's.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuse-after-free"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#else
#include <Eigen/Dense>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "sailopt/core/qp.hpp"

namespace qp_test {

using sailopt::QpStatus;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Test-side data are dynamic-size Eigen objects: each fixed-size Eigen
// expression type costs GCC compile time superlinearly, so only the solver
// and the copies into and out of it are instantiated per size.
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct DynQp {
  MatrixXd H, A, C;
  VectorXd g, b, cl, cu, xl, xu;
};
struct DynWs {
  std::vector<signed char> rows, bounds;
};
struct DynResult {
  QpStatus status = QpStatus::kNumericalFailure;
  int iterations = 0;
  VectorXd x, y_eq, y_ineq, y_bound;
  DynWs ws;
  sailopt::QpKkt kkt{};
  double objective = 0;
};
struct DynGen {
  DynQp qp;
  VectorXd x_star, y_eq, y_ineq, y_bound;
  DynWs ws_star;
};

inline double dinf(const VectorXd& a, const VectorXd& b) { return a.size() == 0 ? 0.0 : (a - b).lpNorm<Eigen::Infinity>(); }
inline double ninf(const VectorXd& a) { return a.size() == 0 ? 0.0 : a.lpNorm<Eigen::Infinity>(); }

// Options of the known-optimum generator.
struct GenOptions {
  double cond = 1.0;        // condition number of H
  double h_scale = 1.0;     // largest eigenvalue of H
  double row_scale = 1.0;   // C rows are N(0,1) * row_scale
  int min_active = 0;       // at least this many active rows/bounds (if room)
  int weakly_active = 0;    // extra constraints at x* with zero multiplier (degenerate)
  double p_fixed = 0.1;     // probability that an active row/bound is fixed (cl == cu)
  double p_infinite = 0.3;  // probability that an inactive side is infinite
  int negative_eigenvalue = -1;  // >= 0: flip this eigenvalue of H to -1e-3 (non-convex)
};

// QP with a known optimum, built from the KKT conditions (DAQP-style): choose
// x*, an active set of independent rows/bounds with multipliers of the right
// sign, H = Q diag(lambda) Q' (lambda log-spaced over [h_scale/cond, h_scale]),
// then g = -(H x* + A'y + C'y_ineq + y_bound), b = A x*, and bounds so that
// active constraints hold with equality and inactive ones have slack in
// [0.1, 1] (or are absent). H positive definite makes x* the unique optimum.
inline DynGen make_qp(int n, int me, int mi, unsigned seed, const GenOptions& opt = {}) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  DynGen out;
  DynQp& qp = out.qp;
  MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  MatrixXd Q = M;  // random orthogonal: Gram-Schmidt, twice for orthogonality to eps
  for (int j = 0; j < n; ++j) {
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < j; ++k) Q.col(j) -= Q.col(k).dot(Q.col(j)) * Q.col(k);
    Q.col(j).normalize();
  }
  VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda[i] = opt.h_scale * std::pow(opt.cond, n == 1 ? 0.0 : -double(i) / (n - 1));
  if (opt.negative_eigenvalue >= 0) lambda[opt.negative_eigenvalue % n] = -1e-3 * opt.h_scale;
  qp.H = Q * lambda.asDiagonal() * Q.transpose();
  qp.H = (0.5 * (qp.H + qp.H.transpose())).eval();

  out.x_star.resize(n);
  for (int i = 0; i < n; ++i) out.x_star[i] = uniform(-1.0, 1.0);
  const VectorXd& x = out.x_star;
  qp.A.resize(me, n);
  qp.C.resize(mi, n);
  for (int i = 0; i < me; ++i)
    for (int j = 0; j < n; ++j) qp.A(i, j) = normal(rng);
  for (int i = 0; i < mi; ++i)
    for (int j = 0; j < n; ++j) qp.C(i, j) = opt.row_scale * normal(rng);
  qp.b = qp.A * x;
  out.y_eq.resize(me);
  // Multipliers scaled so that every term of g = -(Hx* + A'y + C'y + y_b)
  // is of the size of |H||x*|: otherwise rounding the larger terms alone
  // moves x* by cond(H) * eps * |term| / |H|, far beyond the tolerance.
  const double y_scale = opt.h_scale, yc_scale = opt.h_scale / opt.row_scale;
  for (int i = 0; i < me; ++i) out.y_eq[i] = y_scale * normal(rng);

  // Active set: a random subset of rows and bounds, at most n - me of them
  // (random rows and unit vectors are independent with probability one).
  std::vector<int> cand(static_cast<std::size_t>(mi + n));
  std::iota(cand.begin(), cand.end(), 0);
  std::shuffle(cand.begin(), cand.end(), rng);
  const int room = std::min(n - me, mi + n);
  int n_active = std::uniform_int_distribution<int>(0, room)(rng);
  n_active = std::max(n_active, std::min(opt.min_active, room));
  std::vector<int> kind(cand.size(), 0);  // 0 inactive, 1 active, 2 weakly active
  for (int k = 0; k < n_active; ++k) kind[static_cast<std::size_t>(cand[static_cast<std::size_t>(k)])] = 1;
  for (int k = n_active; k < std::min(n_active + opt.weakly_active, int(cand.size())); ++k)
    kind[static_cast<std::size_t>(cand[static_cast<std::size_t>(k)])] = 2;

  const VectorXd cx = qp.C * x;
  qp.cl.resize(mi);
  qp.cu.resize(mi);
  qp.xl.resize(n);
  qp.xu.resize(n);
  out.y_ineq.setZero(mi);
  out.y_bound.setZero(n);
  out.ws_star.rows.assign(static_cast<std::size_t>(mi), 0);
  out.ws_star.bounds.assign(static_cast<std::size_t>(n), 0);
  auto set_side = [&](int c, double v, double& lo, double& up, double& y, signed char& ws) {
    const int k = kind[static_cast<std::size_t>(c)];
    const double ys = c < mi ? yc_scale : y_scale;
    if (k == 0) {
      lo = unit(rng) < opt.p_infinite ? -kInf : v - uniform(0.1, 1.0);
      up = unit(rng) < opt.p_infinite ? kInf : v + uniform(0.1, 1.0);
      return;
    }
    const double mag = k == 2 ? 0.0 : ys * uniform(0.1, 1.0);
    if (k == 1 && unit(rng) < opt.p_fixed) {  // fixed row: either sign
      lo = up = v;
      y = unit(rng) < 0.5 ? -mag : mag;
      ws = y > 0.0 ? 1 : -1;
      return;
    }
    const bool at_lower = unit(rng) < 0.5;
    const double other = unit(rng) < opt.p_infinite ? kInf : uniform(0.1, 1.0);
    if (at_lower) {
      lo = v;
      up = v + other;
      y = -mag;
      ws = -1;
    } else {
      up = v;
      lo = v - other;
      y = mag;
      ws = 1;
    }
    if (k == 2) ws = 0;  // zero multiplier: either membership is optimal
  };
  for (int i = 0; i < mi; ++i)
    set_side(i, cx[i], qp.cl[i], qp.cu[i], out.y_ineq[i], out.ws_star.rows[static_cast<std::size_t>(i)]);
  for (int i = 0; i < n; ++i)
    set_side(mi + i, x[i], qp.xl[i], qp.xu[i], out.y_bound[i], out.ws_star.bounds[static_cast<std::size_t>(i)]);
  qp.g = -(qp.H * x + qp.A.transpose() * out.y_eq + qp.C.transpose() * out.y_ineq + out.y_bound);
  return out;
}

// Independent checks of a returned point: stationarity with the published
// sign convention, feasibility, complementarity and multiplier signs.
struct Check {
  double stationarity = 0, feasibility = 0, complementarity = 0;
  bool signs_ok = true;
};
inline Check check(const DynQp& qp, const DynResult& r) {
  Check c;
  const MatrixXd H = qp.H.selfadjointView<Eigen::Lower>();
  const VectorXd st = H * r.x + qp.g + qp.A.transpose() * r.y_eq + qp.C.transpose() * r.y_ineq + r.y_bound;
  c.stationarity = ninf(st);
  auto side = [&](double v, double lo, double up, double y, signed char ws) {
    c.feasibility = std::max({c.feasibility, lo - v, v - up});
    if (lo == up) return;  // fixed: either sign
    if (ws == 0 && y != 0.0) c.signs_ok = false;
    if (ws == -1 && y > 0.0) c.signs_ok = false;
    if (ws == 1 && y < 0.0) c.signs_ok = false;
    if (y < 0.0) c.complementarity = std::max(c.complementarity, -y * std::fabs(v - lo));
    if (y > 0.0) c.complementarity = std::max(c.complementarity, y * std::fabs(up - v));
  };
  for (Eigen::Index i = 0; i < qp.A.rows(); ++i)
    c.feasibility = std::max(c.feasibility, std::fabs(qp.A.row(i).dot(r.x) - qp.b[i]));
  for (Eigen::Index i = 0; i < qp.C.rows(); ++i)
    side(qp.C.row(i).dot(r.x), qp.cl[i], qp.cu[i], r.y_ineq[i], r.ws.rows[static_cast<std::size_t>(i)]);
  for (Eigen::Index i = 0; i < qp.H.rows(); ++i)
    side(r.x[i], qp.xl[i], qp.xu[i], r.y_bound[i], r.ws.bounds[static_cast<std::size_t>(i)]);
  return c;
}

}  // namespace qp_test
