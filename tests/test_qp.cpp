// Tests of the dense Goldfarb-Idnani QP (lib/include/sailopt/qp.hpp).
//
// The test target is compiled with -DEIGEN_RUNTIME_NO_MALLOC (never defined
// here: it must be the same in every translation unit of the executable).
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "sailopt/qp.hpp"

namespace {

using sailopt::QpProblem;
using sailopt::QpResult;
using sailopt::QpSettings;
using sailopt::QpSolver;
using sailopt::QpStatus;
using sailopt::QpWorkingSet;

constexpr double kInf = std::numeric_limits<double>::infinity();

double inf_norm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

// Options of the known-optimum generator.
struct GenOptions {
  double cond = 1.0;        // condition number of H
  double h_scale = 1.0;     // largest eigenvalue of H
  double row_scale = 1.0;   // C rows are N(0,1) * row_scale
  int min_active = 0;       // at least this many active rows/bounds (if room)
  int weakly_active = 0;    // extra constraints at x* with zero multiplier (degenerate)
  double p_fixed = 0.1;     // probability that an active row/bound is fixed (cl == cu)
  double p_infinite = 0.3;  // probability that an inactive side is infinite
};

template <int kVars, int kEq, int kIneq>
struct Generated {
  QpProblem<kVars, kEq, kIneq> qp;
  Eigen::Matrix<double, kVars, 1> x_star;
  Eigen::Matrix<double, kEq, 1> y_eq;
  Eigen::Matrix<double, kIneq, 1> y_ineq;
  Eigen::Matrix<double, kVars, 1> y_bound;
  QpWorkingSet<kVars, kIneq> ws_star;
};

// QP with a known optimum, built from the KKT conditions (DAQP-style): choose
// x*, an active set of independent rows/bounds with multipliers of the right
// sign, H = Q diag(lambda) Q' (lambda log-spaced over [h_scale/cond, h_scale]),
// then g = -(H x* + A'y + C'y_ineq + y_bound), b = A x*, and bounds so that
// active constraints hold with equality and inactive ones have slack in
// [0.1, 1] (or are absent). H positive definite makes x* the unique optimum.
template <int kVars, int kEq, int kIneq>
Generated<kVars, kEq, kIneq> make_qp(unsigned seed, const GenOptions& opt = {}) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Generated<kVars, kEq, kIneq> out;
  auto& qp = out.qp;

  Eigen::Matrix<double, kVars, kVars> M;
  for (int i = 0; i < kVars; ++i)
    for (int j = 0; j < kVars; ++j) M(i, j) = normal(rng);
  Eigen::HouseholderQR<Eigen::Matrix<double, kVars, kVars>> qr(M);
  const Eigen::Matrix<double, kVars, kVars> Q = qr.householderQ();
  Eigen::Matrix<double, kVars, 1> lambda;
  for (int i = 0; i < kVars; ++i)
    lambda[i] = opt.h_scale * std::pow(opt.cond, kVars == 1 ? 0.0 : -double(i) / (kVars - 1));
  qp.H = Q * lambda.asDiagonal() * Q.transpose();
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();

  for (int i = 0; i < kVars; ++i) out.x_star[i] = uniform(-1.0, 1.0);
  const auto& x = out.x_star;
  for (int i = 0; i < kEq; ++i)
    for (int j = 0; j < kVars; ++j) qp.A(i, j) = normal(rng);
  for (int i = 0; i < kIneq; ++i)
    for (int j = 0; j < kVars; ++j) qp.C(i, j) = opt.row_scale * normal(rng);
  qp.b = qp.A * x;
  for (int i = 0; i < kEq; ++i) out.y_eq[i] = normal(rng);

  // Active set: a random subset of rows and bounds, at most kVars - kEq of
  // them (random rows/unit vectors are independent with probability one).
  std::vector<int> cand(static_cast<std::size_t>(kIneq + kVars));
  std::iota(cand.begin(), cand.end(), 0);
  std::shuffle(cand.begin(), cand.end(), rng);
  const int room = std::min<int>(kVars - kEq, kIneq + kVars);
  int n_active = std::uniform_int_distribution<int>(0, room)(rng);
  n_active = std::max(n_active, std::min(opt.min_active, room));
  std::vector<int> kind(cand.size(), 0);  // 0 inactive, 1 active, 2 weakly active
  for (int k = 0; k < n_active; ++k) kind[static_cast<std::size_t>(cand[static_cast<std::size_t>(k)])] = 1;
  for (int k = n_active; k < std::min<int>(n_active + opt.weakly_active, int(cand.size())); ++k)
    kind[static_cast<std::size_t>(cand[static_cast<std::size_t>(k)])] = 2;

  out.ws_star.clear();
  Eigen::Matrix<double, kIneq, 1> cx = qp.C * x;
  auto set_side = [&](int c, double v, double& lo, double& up, double& y, signed char& ws) {
    const int k = kind[static_cast<std::size_t>(c)];
    y = 0.0;
    ws = 0;
    if (k == 0) {
      lo = unit(rng) < opt.p_infinite ? -kInf : v - uniform(0.1, 1.0);
      up = unit(rng) < opt.p_infinite ? kInf : v + uniform(0.1, 1.0);
      return;
    }
    const double mag = k == 2 ? 0.0 : uniform(0.1, 1.0);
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
  for (int i = 0; i < kIneq; ++i)
    set_side(i, cx[i], qp.cl[i], qp.cu[i], out.y_ineq[i], out.ws_star.rows[static_cast<std::size_t>(i)]);
  for (int i = 0; i < kVars; ++i)
    set_side(kIneq + i, x[i], qp.xl[i], qp.xu[i], out.y_bound[i], out.ws_star.bounds[static_cast<std::size_t>(i)]);
  qp.g = -(qp.H * x + qp.A.transpose() * out.y_eq + qp.C.transpose() * out.y_ineq + out.y_bound);
  return out;
}

// Independent checks of a returned point: stationarity with the published
// sign convention, feasibility, complementarity and multiplier signs.
template <int kVars, int kEq, int kIneq>
struct Check {
  double stationarity = 0, feasibility = 0, complementarity = 0;
  bool signs_ok = true;
};
template <int kVars, int kEq, int kIneq>
Check<kVars, kEq, kIneq> check(const QpProblem<kVars, kEq, kIneq>& qp, const QpResult<kVars, kEq, kIneq>& r) {
  Check<kVars, kEq, kIneq> c;
  // Dynamic copies: plain reference arithmetic, no fixed-size corner cases.
  const Eigen::MatrixXd H = qp.H.template selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd A = qp.A, C = qp.C;
  const Eigen::VectorXd x = r.x, ye = r.y_eq, yi = r.y_ineq, yb = r.y_bound;
  Eigen::VectorXd st = H * x + Eigen::VectorXd(qp.g) + yb;
  if (kEq > 0) st += A.transpose() * ye;
  if (kIneq > 0) st += C.transpose() * yi;
  c.stationarity = inf_norm(st);
  auto side = [&](double v, double lo, double up, double y, signed char ws) {
    c.feasibility = std::max({c.feasibility, lo - v, v - up});
    if (lo == up) return;  // fixed: either sign
    if (ws == 0 && y != 0.0) c.signs_ok = false;
    if (ws == -1 && y > 0.0) c.signs_ok = false;
    if (ws == 1 && y < 0.0) c.signs_ok = false;
    if (y < 0.0) c.complementarity = std::max(c.complementarity, -y * std::fabs(v - lo));
    if (y > 0.0) c.complementarity = std::max(c.complementarity, y * std::fabs(up - v));
  };
  for (int i = 0; i < kEq; ++i) c.feasibility = std::max(c.feasibility, std::fabs(A.row(i).dot(x) - qp.b[i]));
  for (int i = 0; i < kIneq; ++i)
    side(C.row(i).dot(x), qp.cl[i], qp.cu[i], yi[i], r.working_set.rows[static_cast<std::size_t>(i)]);
  for (int i = 0; i < kVars; ++i)
    side(x[i], qp.xl[i], qp.xu[i], yb[i], r.working_set.bounds[static_cast<std::size_t>(i)]);
  return c;
}

// Tolerances of the known-optimum tests.
//  - KKT residuals are backward errors: computed in double they are
//    ~ n*eps*(|H||x| + |g| + |C||y|) ~ 1e-14 for these O(1) data, whatever
//    cond(H) is; 1e-9 leaves a margin of 1e5.
//  - |x - x*|: the data itself is rounded (g = -(H x* + ...) carries a
//    relative error ~eps), which moves the exact optimum by up to
//    cond(H) * eps * |x*| ~ 1e8 * 1.1e-16 = 1.1e-8 in the worst direction; the
//    rounding has a random projection on the weakest eigenvector, so the
//    observed error is a few 1e-9 at cond 1e8 and 1e-8 (1 + |x*|) holds.
constexpr double kXTol = 1e-8;
constexpr double kKktTol = 1e-9;

template <int kVars, int kEq, int kIneq>
void run_known_optimum(const char* label, int seeds, unsigned seed0) {
  static QpSolver<kVars, kEq, kIneq> solver;  // static: keeps the test's stack small
  const double conds[] = {1.0, 1e4, 1e8};
  double worst_x = 0, worst_kkt = 0;
  int total_iter = 0, max_iter = 0;
  for (double cond : conds) {
    for (int s = 0; s < seeds; ++s) {
      GenOptions opt;
      opt.cond = cond;
      const unsigned seed = seed0 + unsigned(s) * 7919u + unsigned(std::log10(cond)) * 104729u;
      const auto gen = make_qp<kVars, kEq, kIneq>(seed, opt);
      const auto& r = solver.solve(gen.qp);
      INFO(label << " cond " << cond << " seed " << seed << " status " << sailopt::to_string(r.status));
      REQUIRE(r.status == QpStatus::kOptimal);
      const double ex = (r.x - gen.x_star).template lpNorm<Eigen::Infinity>();
      const double xs = gen.x_star.template lpNorm<Eigen::Infinity>();
      CHECK(ex <= kXTol * (1.0 + xs));
      CHECK(r.kkt.stationarity <= kKktTol);
      CHECK(r.kkt.feasibility <= kKktTol);
      CHECK(r.kkt.complementarity <= kKktTol);
      const auto c = check(gen.qp, r);  // independent of the solver's own kkt
      CHECK(c.stationarity <= kKktTol);
      CHECK(c.feasibility <= kKktTol);
      CHECK(c.complementarity <= kKktTol);
      CHECK(c.signs_ok);
      // Multipliers are unique here (independent active normals, strictly
      // complementary): they must match the construction.
      const double ey = std::max({inf_norm(r.y_eq - gen.y_eq), inf_norm(r.y_ineq - gen.y_ineq),
                                  inf_norm(r.y_bound - gen.y_bound)});
      CHECK(ey <= 1e-6);
      worst_x = std::max(worst_x, ex / (1.0 + xs));
      worst_kkt = std::max({worst_kkt, r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity});
      total_iter += r.iterations;
      max_iter = std::max(max_iter, r.iterations);
    }
  }
  WARN(label << ": worst |x-x*|/(1+|x*|) " << worst_x << ", worst KKT " << worst_kkt << ", iterations mean "
             << double(total_iter) / (3 * seeds) << " max " << max_iter);
}

template <int kVars, int kEq, int kIneq>
QpProblem<kVars, kEq, kIneq> unconstrained_box(double g0) {
  QpProblem<kVars, kEq, kIneq> qp;
  qp.H.setIdentity();
  qp.g.setConstant(g0);
  qp.A.setZero();
  qp.b.setZero();
  qp.C.setZero();
  qp.cl.setConstant(-kInf);
  qp.cu.setConstant(kInf);
  qp.xl.setConstant(-kInf);
  qp.xu.setConstant(kInf);
  return qp;
}

}  // namespace

TEST_CASE("qp: random known-optimum problems", "[qp]") {
  run_known_optimum<8, 3, 0>("<8,3,0>", 40, 1u);
  run_known_optimum<20, 4, 7>("<20,4,7>", 40, 2u);
  run_known_optimum<26, 4, 10>("<26,4,10>", 40, 3u);
  run_known_optimum<4, 1, 1>("<4,1,1>", 40, 4u);
  run_known_optimum<2, 0, 2>("<2,0,2>", 40, 5u);
  run_known_optimum<1, 0, 0>("<1,0,0>", 10, 6u);
  run_known_optimum<6, 0, 15>("<6,0,15>", 40, 7u);  // more rows than variables
  run_known_optimum<5, 5, 3>("<5,5,3>", 20, 8u);    // equalities fix x
}

TEST_CASE("qp: status names", "[qp]") {
  CHECK(std::string(sailopt::to_string(QpStatus::kOptimal)) == "optimal");
  CHECK(std::string(sailopt::to_string(QpStatus::kInfeasible)) == "infeasible");
  CHECK(std::string(sailopt::to_string(QpStatus::kNonConvex)) == "non_convex");
  CHECK(std::string(sailopt::to_string(QpStatus::kIterationLimit)) == "iteration_limit");
  CHECK(std::string(sailopt::to_string(QpStatus::kNumericalFailure)) == "numerical_failure");
}

TEST_CASE("qp: unconstrained and box problems", "[qp]") {
  QpSolver<3, 0, 1> solver;
  auto qp = unconstrained_box<3, 0, 1>(-2.0);
  const auto& r = solver.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK((r.x - Eigen::Vector3d(2, 2, 2)).norm() < 1e-14);
  CHECK(r.iterations == 0);
  CHECK(r.objective == Approx(-6.0));
  qp.xu.setConstant(1.0);
  qp.xl << -kInf, 1.0, -kInf;  // x1 fixed at 1 by xl == xu
  qp.C << 1, 1, 1;
  qp.cl[0] = -kInf;
  qp.cu[0] = 2.5;
  const auto& r2 = solver.solve(qp);
  REQUIRE(r2.status == QpStatus::kOptimal);
  // x1 = 1 fixed; x0 + x2 <= 1.5 with x0 = x2 by symmetry
  CHECK((r2.x - Eigen::Vector3d(0.75, 1.0, 0.75)).norm() < 1e-14);
  CHECK(r2.y_ineq[0] == Approx(1.25));  // >= 0 at the upper side
  CHECK(r2.working_set.rows[0] == 1);
  CHECK(r2.working_set.bounds[1] != 0);  // fixed bound reported active
  CHECK(r2.working_set.bounds[0] == 0);
  CHECK(r2.kkt.stationarity < 1e-14);
}

TEST_CASE("qp: iteration limit", "[qp]") {
  QpSolver<2, 0, 0> solver;
  auto qp = unconstrained_box<2, 0, 0>(-10.0);
  qp.xu.setConstant(1.0);  // two bounds to add: needs 2 iterations
  QpSettings s;
  s.max_iterations = 1;
  const auto& r = solver.solve(qp, s);
  CHECK(r.status == QpStatus::kIterationLimit);
  CHECK(r.iterations == 1);
  s.max_iterations = 2;
  CHECK(solver.solve(qp, s).status == QpStatus::kOptimal);
  // A bigger one: every seed that needs >= 2 iterations stops at 1.
  QpSolver<26, 4, 10> big;
  GenOptions opt;
  opt.min_active = 8;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const auto gen = make_qp<26, 4, 10>(100 + seed, opt);
    const int cold = big.solve(gen.qp).iterations;
    REQUIRE(cold >= 2);
    s.max_iterations = 1;
    CHECK(big.solve(gen.qp, s).status == QpStatus::kIterationLimit);
    s.max_iterations = cold;
    CHECK(big.solve(gen.qp, s).status == QpStatus::kOptimal);
  }
}

TEST_CASE("qp: infeasible problems are detected", "[qp]") {
  QpSolver<2, 0, 1> s01;
  SECTION("contradictory bounds and row") {
    auto qp = unconstrained_box<2, 0, 1>(0.0);
    qp.xu.setZero();  // x <= 0
    qp.C << 1, 1;     // x0 + x1 >= 1
    qp.cl[0] = 1;
    CHECK(s01.solve(qp).status == QpStatus::kInfeasible);
    qp.cl[0] = 0;  // touching: feasible, x = 0
    const auto& r = s01.solve(qp);
    CHECK(r.status == QpStatus::kOptimal);
    CHECK(r.x.norm() < 1e-14);
  }
  SECTION("bound interval empty, row interval empty") {
    auto qp = unconstrained_box<2, 0, 1>(0.0);
    qp.xl[0] = 1;
    qp.xu[0] = 0;
    CHECK(s01.solve(qp).status == QpStatus::kInfeasible);
    qp = unconstrained_box<2, 0, 1>(0.0);
    qp.C << 1, 0;
    qp.cl[0] = 2;
    qp.cu[0] = 1;
    CHECK(s01.solve(qp).status == QpStatus::kInfeasible);
    qp.cl[0] = kInf;  // lower side at +inf cannot hold
    qp.cu[0] = kInf;
    CHECK(s01.solve(qp).status == QpStatus::kInfeasible);
  }
  SECTION("inconsistent equalities") {
    QpSolver<3, 2, 0> s;
    auto qp = unconstrained_box<3, 2, 0>(1.0);
    qp.A << 1, 1, 0, 2, 2, 0;
    qp.b << 1, 3;
    CHECK(s.solve(qp).status == QpStatus::kInfeasible);
    qp.b << 1, 2;  // consistent
    const auto& r = s.solve(qp);
    CHECK(r.status == QpStatus::kOptimal);
    CHECK(r.kkt.feasibility < 1e-14);
  }
  SECTION("equality against bounds") {
    QpSolver<2, 1, 0> s;
    auto qp = unconstrained_box<2, 1, 0>(0.0);
    qp.A << 1, 1;
    qp.b << 3;
    qp.xu.setConstant(1.0);
    CHECK(s.solve(qp).status == QpStatus::kInfeasible);
  }
  SECTION("contradictory fixed rows") {
    QpSolver<3, 0, 2> s;
    auto qp = unconstrained_box<3, 0, 2>(0.0);
    qp.C << 1, 2, 3, 2, 4, 6;
    qp.cl << 1, 3;  // 2*(row 0) = 2 != 3
    qp.cu = qp.cl;
    CHECK(s.solve(qp).status == QpStatus::kInfeasible);
    qp.cl << 1, 2;
    qp.cu = qp.cl;
    CHECK(s.solve(qp).status == QpStatus::kOptimal);
  }
  SECTION("random: a generated problem plus a row cutting off its feasible set") {
    QpSolver<6, 1, 4> s;
    for (unsigned seed = 0; seed < 30; ++seed) {
      const auto gen = make_qp<6, 1, 3>(200 + seed);
      QpProblem<6, 1, 4> qp;
      qp.H = gen.qp.H;
      qp.g = gen.qp.g;
      qp.A = gen.qp.A;
      qp.b = gen.qp.b;
      qp.xl = gen.qp.xl;
      qp.xu = gen.qp.xu;
      qp.C.topRows<3>() = gen.qp.C;
      qp.cl.head<3>() = gen.qp.cl;
      qp.cu.head<3>() = gen.qp.cu;
      // Box -2 <= x <= 2 in rows would not cut; instead: x0 >= 10 and the
      // equality row, with x bounded by [-5, 5].
      qp.xl = qp.xl.cwiseMax(-5.0);
      qp.xu = qp.xu.cwiseMin(5.0);
      qp.C.row(3).setZero();
      qp.C(3, 0) = 1;
      qp.cl[3] = 10;
      qp.cu[3] = kInf;
      CHECK(s.solve(qp).status == QpStatus::kInfeasible);
    }
  }
}

TEST_CASE("qp: non-convex Hessian", "[qp]") {
  QpSolver<2, 0, 1> s;
  auto qp = unconstrained_box<2, 0, 1>(1.0);
  qp.H << 1, 0, 0, -1;
  CHECK(s.solve(qp).status == QpStatus::kNonConvex);
  qp.H << 1, 2, 2, 1;  // eigenvalues 3, -1
  CHECK(s.solve(qp).status == QpStatus::kNonConvex);
  qp.H.setZero();  // LP: not strictly convex
  CHECK(s.solve(qp).status == QpStatus::kNonConvex);
  qp.H << 1, 0, 0, 0;  // singular semidefinite: GI needs H > 0
  CHECK(s.solve(qp).status == QpStatus::kNonConvex);
  qp.H << 1, 0, 0, 1e-9;  // ill-conditioned but definite: fine
  CHECK(s.solve(qp).status == QpStatus::kOptimal);
}

TEST_CASE("qp: NaN or inf in the data is a numerical failure", "[qp]") {
  QpSolver<2, 1, 1> s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto base = unconstrained_box<2, 1, 1>(1.0);
  base.A << 1, 1;
  base.C << 1, -1;
  base.cl[0] = -1;
  CHECK(s.solve(base).status == QpStatus::kOptimal);
  auto qp = base;
  qp.g[1] = nan;
  const auto& r = s.solve(qp);
  CHECK(r.status == QpStatus::kNumericalFailure);
  CHECK(r.x.allFinite());
  qp = base;
  qp.H(0, 1) = kInf;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.A(0, 0) = nan;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.b[0] = kInf;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.C(0, 1) = nan;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.cu[0] = nan;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.xl[1] = nan;
  CHECK(s.solve(qp).status == QpStatus::kNumericalFailure);
}

TEST_CASE("qp: all-zero rows never yield an infeasible point marked optimal", "[qp]") {
  QpSolver<6, 1, 4> s;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const auto gen = make_qp<6, 1, 3>(300 + seed);
    QpProblem<6, 1, 4> qp;
    qp.H = gen.qp.H;
    qp.g = gen.qp.g;
    qp.A = gen.qp.A;
    qp.b = gen.qp.b;
    qp.xl = gen.qp.xl;
    qp.xu = gen.qp.xu;
    qp.C.topRows<3>() = gen.qp.C;
    qp.cl.head<3>() = gen.qp.cl;
    qp.cu.head<3>() = gen.qp.cu;
    qp.C.row(3).setZero();
    const double ok[][2] = {{-1, 2}, {0, 0}, {-kInf, 0}, {0, kInf}, {-kInf, kInf}};
    for (const auto& b : ok) {
      qp.cl[3] = b[0];
      qp.cu[3] = b[1];
      const auto& r = s.solve(qp);
      REQUIRE(r.status == QpStatus::kOptimal);
      CHECK((r.x - gen.x_star).lpNorm<Eigen::Infinity>() <= 1e-8);
      CHECK(r.kkt.feasibility <= kKktTol);
      CHECK(r.y_ineq[3] == 0.0);
    }
    const double bad[][2] = {{1, 2}, {-2, -1}, {1, 1}, {-kInf, -1e-3}, {1e-3, kInf}};
    for (const auto& b : bad) {
      qp.cl[3] = b[0];
      qp.cu[3] = b[1];
      CHECK(s.solve(qp).status == QpStatus::kInfeasible);
    }
  }
  // All-zero equality row: 0 = 0 is fine, 0 = 1 is not.
  QpSolver<3, 2, 0> se;
  auto qp = unconstrained_box<3, 2, 0>(1.0);
  qp.A << 1, 2, 3, 0, 0, 0;
  qp.b << 1, 0;
  CHECK(se.solve(qp).status == QpStatus::kOptimal);
  qp.b << 1, 1;
  CHECK(se.solve(qp).status == QpStatus::kInfeasible);
}

TEST_CASE("qp: duplicated and opposite-sign duplicated rows", "[qp]") {
  QpSolver<6, 1, 9> s;
  for (unsigned seed = 0; seed < 40; ++seed) {
    GenOptions opt;
    opt.min_active = 2;
    const auto gen = make_qp<6, 1, 3>(400 + seed, opt);
    QpProblem<6, 1, 9> qp;
    qp.H = gen.qp.H;
    qp.g = gen.qp.g;
    qp.A = gen.qp.A;
    qp.b = gen.qp.b;
    qp.xl = gen.qp.xl;
    qp.xu = gen.qp.xu;
    qp.C.topRows<3>() = gen.qp.C;  // original
    qp.cl.head<3>() = gen.qp.cl;
    qp.cu.head<3>() = gen.qp.cu;
    qp.C.middleRows<3>(3) = -gen.qp.C;  // opposite sign, same set
    qp.cl.segment<3>(3) = -gen.qp.cu;
    qp.cu.segment<3>(3) = -gen.qp.cl;
    qp.C.bottomRows<3>() = gen.qp.C;  // exact duplicate
    qp.cl.tail<3>() = gen.qp.cl;
    qp.cu.tail<3>() = gen.qp.cu;
    const auto& r = s.solve(qp);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK((r.x - gen.x_star).lpNorm<Eigen::Infinity>() <= 1e-8 * (1 + gen.x_star.lpNorm<Eigen::Infinity>()));
    CHECK(r.kkt.feasibility <= kKktTol);
    CHECK(r.kkt.stationarity <= kKktTol);
    const auto c = check(qp, r);
    CHECK(c.signs_ok);
    CHECK(c.feasibility <= kKktTol);
    // The three copies of each row together carry the original multiplier.
    for (int i = 0; i < 3; ++i) CHECK(r.y_ineq[i] - r.y_ineq[i + 3] + r.y_ineq[i + 6] == Approx(gen.y_ineq[i]).margin(1e-7));
    // Now make the opposite copy of an active row contradict it.
    for (int i = 0; i < 3; ++i) {
      if (gen.ws_star.rows[static_cast<std::size_t>(i)] == 0) continue;
      auto bad = qp;
      if (gen.qp.cu[i] < kInf) {  // original: c x <= cu; copy: -c x <= -cu - 0.5, i.e. c x >= cu + 0.5
        bad.cl[i + 3] = -kInf;
        bad.cu[i + 3] = -gen.qp.cu[i] - 0.5;
      } else {  // c x >= cl; copy: -c x >= -cl + 0.5, i.e. c x <= cl - 0.5
        bad.cl[i + 3] = -gen.qp.cl[i] + 0.5;
        bad.cu[i + 3] = kInf;
      }
      const auto& rb = s.solve(bad);
      CHECK(rb.status == QpStatus::kInfeasible);
      if (rb.status == QpStatus::kOptimal) CHECK(rb.kkt.feasibility <= kKktTol);
    }
  }
}

TEST_CASE("qp: linearly dependent consistent equalities", "[qp]") {
  QpSolver<7, 5, 3> s;
  for (unsigned seed = 0; seed < 40; ++seed) {
    const auto gen = make_qp<7, 2, 3>(500 + seed);
    QpProblem<7, 5, 3> qp;
    qp.H = gen.qp.H;
    qp.g = gen.qp.g;
    qp.C = gen.qp.C;
    qp.cl = gen.qp.cl;
    qp.cu = gen.qp.cu;
    qp.xl = gen.qp.xl;
    qp.xu = gen.qp.xu;
    qp.A.topRows<2>() = gen.qp.A;
    qp.b.head<2>() = gen.qp.b;
    qp.A.row(2) = gen.qp.A.row(0) + gen.qp.A.row(1);  // sum
    qp.b[2] = gen.qp.b[0] + gen.qp.b[1];
    qp.A.row(3) = -3.0 * gen.qp.A.row(0);  // multiple
    qp.b[3] = -3.0 * gen.qp.b[0];
    qp.A.row(4) = gen.qp.A.row(1);  // duplicate
    qp.b[4] = gen.qp.b[1];
    const auto& r = s.solve(qp);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK((r.x - gen.x_star).lpNorm<Eigen::Infinity>() <= 1e-8 * (1 + gen.x_star.lpNorm<Eigen::Infinity>()));
    CHECK(r.kkt.feasibility <= kKktTol);
    CHECK(r.kkt.stationarity <= kKktTol);
    CHECK(r.y_ineq.isApprox(gen.y_ineq, 1e-6));
    auto bad = qp;
    bad.b[3] += 1e-3;  // inconsistent
    CHECK(s.solve(bad).status == QpStatus::kInfeasible);
  }
}

TEST_CASE("qp: H and C with norms 1e6 return feasible optimal points", "[qp]") {
  QpSolver<20, 4, 7> s;
  GenOptions opt;
  opt.h_scale = 1e6;
  opt.row_scale = 1e6;
  opt.cond = 1e4;
  opt.min_active = 6;
  for (unsigned seed = 0; seed < 40; ++seed) {
    const auto gen = make_qp<20, 4, 7>(600 + seed, opt);
    const auto& r = s.solve(gen.qp);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    const double xs = gen.x_star.lpNorm<Eigen::Infinity>();
    CHECK((r.x - gen.x_star).lpNorm<Eigen::Infinity>() <= kXTol * (1 + xs));
    // No inequality violated beyond the rounding of c'x: |c| |x| * 1e-15,
    // i.e. relative to the row's norm (absolute feasibility ~1e-9 here).
    for (int i = 0; i < 7; ++i) {
      const double v = gen.qp.C.row(i).dot(r.x);
      const double scale = gen.qp.C.row(i).norm() * (1 + r.x.lpNorm<Eigen::Infinity>());
      CHECK(gen.qp.cl[i] - v <= 1e-13 * scale);
      CHECK(v - gen.qp.cu[i] <= 1e-13 * scale);
    }
    CHECK(r.kkt.feasibility <= 1e-13 * 1e6 * 10 * (1 + xs));
    CHECK(r.kkt.stationarity <= 1e-14 * 1e6 * 10);
  }
  // A single steep row violated by a tiny absolute amount at the
  // unconstrained minimum must still be brought in.
  QpSolver<2, 0, 1> s1;
  auto qp = unconstrained_box<2, 0, 1>(0.0);
  qp.H *= 1e6;
  qp.C << 1e6, 1e6;
  qp.cl[0] = 1e-3;  // distance 7e-10 from x = 0
  const auto& r = s1.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(qp.C.row(0).dot(r.x) >= 1e-3 * (1 - 1e-12));
  CHECK(r.working_set.rows[0] == -1);
  CHECK(r.y_ineq[0] < 0.0);
}

TEST_CASE("qp: ties in the ratio test and degenerate vertices", "[qp]") {
  // Five constraints through (1,1), the optimum: x0 <= 1, x1 <= 1,
  // x0 + x1 <= 2, 2x0 + x1 <= 3, x0 + 2x1 <= 3.
  QpSolver<2, 0, 3> s;
  auto qp = unconstrained_box<2, 0, 3>(-2.0);
  qp.xu << 1, 1;
  qp.C << 1, 1, 2, 1, 1, 2;
  qp.cu << 2, 3, 3;
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK((r.x - Eigen::Vector2d(1, 1)).norm() < 1e-14);
  CHECK(check(qp, r).signs_ok);
  CHECK(r.kkt.stationarity < 1e-14);
  // Random problems with extra constraints active at x* with zero multiplier.
  QpSolver<20, 4, 7> s20;
  for (unsigned seed = 0; seed < 60; ++seed) {
    GenOptions opt;
    opt.weakly_active = 4;
    opt.cond = seed % 2 ? 1e6 : 1.0;
    const auto gen = make_qp<20, 4, 7>(700 + seed, opt);
    const auto& rr = s20.solve(gen.qp);
    INFO("seed " << seed);
    REQUIRE(rr.status == QpStatus::kOptimal);
    CHECK((rr.x - gen.x_star).lpNorm<Eigen::Infinity>() <= kXTol * (1 + gen.x_star.lpNorm<Eigen::Infinity>()));
    CHECK(rr.kkt.stationarity <= kKktTol);
    CHECK(rr.kkt.feasibility <= kKktTol);
    CHECK(rr.kkt.complementarity <= kKktTol);
    CHECK(check(gen.qp, rr).signs_ok);
  }
}

TEST_CASE("qp: warm start with the optimal working set", "[qp]") {
  QpSolver<26, 4, 10> s;
  GenOptions opt;
  opt.min_active = 10;
  for (unsigned seed = 0; seed < 30; ++seed) {
    opt.cond = seed % 3 == 0 ? 1e6 : 10.0;
    const auto gen = make_qp<26, 4, 10>(800 + seed, opt);
    const auto cold = s.solve(gen.qp);  // copy
    REQUIRE(cold.status == QpStatus::kOptimal);
    REQUIRE(cold.iterations >= 2);
    const auto& w1 = s.solve(gen.qp, {}, &cold.working_set);
    INFO("seed " << seed);
    CHECK(w1.status == QpStatus::kOptimal);
    CHECK(w1.iterations <= 1);
    CHECK((w1.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-9);
    const auto& w2 = s.solve(gen.qp, {}, &gen.ws_star);  // the constructed one
    CHECK(w2.status == QpStatus::kOptimal);
    CHECK(w2.iterations <= 1);
    CHECK((w2.x - gen.x_star).lpNorm<Eigen::Infinity>() <= kXTol * (1 + gen.x_star.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("qp: warm start on a perturbed problem needs fewer iterations", "[qp]") {
  QpSolver<26, 4, 10> s;
  GenOptions opt;
  opt.min_active = 10;
  int cold_total = 0, warm_total = 0;
  for (unsigned seed = 0; seed < 30; ++seed) {
    const auto gen = make_qp<26, 4, 10>(900 + seed, opt);
    const auto base = s.solve(gen.qp);
    REQUIRE(base.status == QpStatus::kOptimal);
    // Perturb g and the bounds (as between two SQP iterations).
    auto qp = gen.qp;
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1e-3);
    for (int i = 0; i < 26; ++i) qp.g[i] += normal(rng);
    for (int i = 0; i < 10; ++i) {
      const double shift = normal(rng);
      qp.cl[i] += shift;
      qp.cu[i] += shift;
    }
    qp.b += Eigen::Vector4d::Constant(normal(rng));
    const auto cold = s.solve(qp);
    REQUIRE(cold.status == QpStatus::kOptimal);
    const auto& warm = s.solve(qp, {}, &base.working_set);
    INFO("seed " << seed << " cold " << cold.iterations << " warm " << warm.iterations);
    REQUIRE(warm.status == QpStatus::kOptimal);
    CHECK(warm.iterations < cold.iterations);
    CHECK((warm.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-9);
    cold_total += cold.iterations;
    warm_total += warm.iterations;
  }
  WARN("perturbed <26,4,10>: iterations cold " << cold_total << ", warm " << warm_total << " (30 problems)");
}

TEST_CASE("qp: warm start from a wrong working set still solves", "[qp]") {
  QpSolver<20, 4, 7> s;
  for (unsigned seed = 0; seed < 40; ++seed) {
    const auto gen = make_qp<20, 4, 7>(1000 + seed);
    std::mt19937 rng(seed);
    QpWorkingSet<20, 7> ws;
    for (auto& v : ws.rows) v = static_cast<signed char>(int(rng() % 3) - 1);
    for (auto& v : ws.bounds) v = static_cast<signed char>(int(rng() % 3) - 1);
    ws.rows[0] = 7;  // garbage values are ignored
    const auto& r = s.solve(gen.qp, {}, &ws);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK((r.x - gen.x_star).lpNorm<Eigen::Infinity>() <= kXTol * (1 + gen.x_star.lpNorm<Eigen::Infinity>()));
    CHECK(r.kkt.stationarity <= kKktTol);
    CHECK(r.kkt.feasibility <= kKktTol);
    CHECK(r.kkt.complementarity <= kKktTol);
    CHECK(check(gen.qp, r).signs_ok);
  }
}

TEST_CASE("qp: positive control, the Eigen malloc hook aborts", "[qp]") {
#ifndef EIGEN_RUNTIME_NO_MALLOC
  FAIL("compile the tests with -DEIGEN_RUNTIME_NO_MALLOC");
#endif
#ifdef NDEBUG
  FAIL("NDEBUG disables eigen_assert, so the no-malloc hook cannot fire: build the tests without NDEBUG");
#endif
  REQUIRE(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(Eigen::internal::is_malloc_allowed());
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // child: a dynamic allocation with malloc forbidden
    std::signal(SIGABRT, SIG_DFL);  // bypass Catch's handler
    Eigen::internal::set_is_malloc_allowed(false);
    Eigen::MatrixXd m(10, 10);
    m.setOnes();
    _exit(m.sum() == 100.0 ? 0 : 1);
  }
  int wstatus = 0;
  REQUIRE(waitpid(pid, &wstatus, 0) == pid);
  CHECK(WIFSIGNALED(wstatus));
  CHECK(WTERMSIG(wstatus) == SIGABRT);
}

TEST_CASE("qp: no heap allocation during a solve", "[qp]") {
  static QpSolver<26, 4, 10> s26;
  static QpSolver<8, 3, 0> s8;
  static QpSolver<20, 4, 7> s20;
  GenOptions opt;
  opt.min_active = 8;
  const auto g26 = make_qp<26, 4, 10>(1100, opt);
  const auto g8 = make_qp<8, 3, 0>(1101);
  const auto g20 = make_qp<20, 4, 7>(1102, opt);
  auto bad = g20.qp;
  bad.xl[0] = 1;
  bad.xu[0] = -1;
  QpStatus st[6];
  int iters = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  st[0] = s26.solve(g26.qp).status;
  const QpWorkingSet<26, 10> ws = s26.result().working_set;
  st[1] = s26.solve(g26.qp, {}, &ws).status;
  iters = s26.result().iterations;
  st[2] = s8.solve(g8.qp).status;
  st[3] = s20.solve(g20.qp).status;
  st[4] = s20.solve(bad).status;
  QpSettings lim;
  lim.max_iterations = 1;
  st[5] = s26.solve(g26.qp, lim).status;
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(st[0] == QpStatus::kOptimal);
  CHECK(st[1] == QpStatus::kOptimal);
  CHECK(iters <= 1);
  CHECK(st[2] == QpStatus::kOptimal);
  CHECK(st[3] == QpStatus::kOptimal);
  CHECK(st[4] == QpStatus::kInfeasible);
  CHECK(st[5] == QpStatus::kIterationLimit);
}

TEST_CASE("qp: solver object size", "[qp]") {
  // Workspace: J (n x n), R packed (n(n+1)/2), ~10 n-vectors, the result.
  WARN("sizeof(QpSolver<26,4,10>) = " << sizeof(QpSolver<26, 4, 10>) << " bytes, <20,4,7> = "
                                      << sizeof(QpSolver<20, 4, 7>) << ", <8,3,0> = " << sizeof(QpSolver<8, 3, 0>));
  CHECK(sizeof(QpSolver<26, 4, 10>) < 12 * 1024);
}
