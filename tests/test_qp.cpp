// SPDX-License-Identifier: BSD-2-Clause
// Tests of the dense Goldfarb-Idnani QP (lib/include/sailopt/core/qp.hpp).
//
// The test target is compiled with -DEIGEN_RUNTIME_NO_MALLOC (never defined
// here: it must be the same in every translation unit of the executable).
#include <catch2/catch.hpp>


#include <fcntl.h>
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

#include "qp_generator.hpp"
#include "sailopt/core/qp.hpp"

namespace {

using sailopt::QpHessian;
using sailopt::QpProblem;
using sailopt::QpSettings;
using sailopt::QpSolver;
using sailopt::QpStatus;
using sailopt::QpWorkingSet;
using namespace qp_test;

// Unconstrained problem min 1/2|x|^2 + g0 sum x, all rows and bounds absent.
DynQp unconstrained_box(int n, int me, int mi, double g0) {
  DynQp qp;
  qp.H = MatrixXd::Identity(n, n);
  qp.g = VectorXd::Constant(n, g0);
  qp.A = MatrixXd::Zero(me, n);
  qp.b = VectorXd::Zero(me);
  qp.C = MatrixXd::Zero(mi, n);
  qp.cl = VectorXd::Constant(mi, -kInf);
  qp.cu = VectorXd::Constant(mi, kInf);
  qp.xl = VectorXd::Constant(n, -kInf);
  qp.xu = VectorXd::Constant(n, kInf);
  return qp;
}

// Append rows to the inequality block.
void append_rows(DynQp& qp, const MatrixXd& C, const VectorXd& cl, const VectorXd& cu) {
  const Eigen::Index m = qp.C.rows(), k = C.rows();
  MatrixXd Cn(m + k, qp.C.cols());
  Cn << qp.C, C;
  VectorXd ln(m + k), un(m + k);
  ln << qp.cl, cl;
  un << qp.cu, cu;
  qp.C = Cn;
  qp.cl = ln;
  qp.cu = un;
}

template <int kVars, int kEq, int kIneq>
void to_fixed(const DynQp& d, QpProblem<kVars, kEq, kIneq>& qp) {
  REQUIRE(d.H.rows() == kVars);
  REQUIRE(d.A.rows() == kEq);
  REQUIRE(d.C.rows() == kIneq);
  qp.H = d.H;
  qp.g = d.g;
  qp.A = d.A;
  qp.b = d.b;
  qp.C = d.C;
  qp.cl = d.cl;
  qp.cu = d.cu;
  qp.xl = d.xl;
  qp.xu = d.xu;
}

// Solve a dynamic problem with the solver of the matching size (static
// objects: a <26,4,10> solver is ~10 KiB, the test's stack stays small).
template <int kVars, int kEq, int kIneq, QpHessian kHessian = QpHessian::kSemidefinite>
DynResult solve(const DynQp& d, const QpSettings& settings = {}, const DynWs* warm = nullptr) {
  static QpSolver<kVars, kEq, kIneq, sailopt::NoProbe, kHessian> solver;
  static QpProblem<kVars, kEq, kIneq> qp;
  static QpWorkingSet<kVars, kIneq> ws;
  to_fixed(d, qp);
  if (warm != nullptr) {
    for (int i = 0; i < kIneq; ++i) ws.rows[static_cast<std::size_t>(i)] = warm->rows[static_cast<std::size_t>(i)];
    for (int i = 0; i < kVars; ++i) ws.bounds[static_cast<std::size_t>(i)] = warm->bounds[static_cast<std::size_t>(i)];
  }
  const auto& r = solver.solve(qp, settings, warm != nullptr ? &ws : nullptr);
  DynResult out;
  out.status = r.status;
  out.iterations = r.iterations;
  out.x = r.x;
  out.y_eq = r.y_eq;
  out.y_ineq = r.y_ineq;
  out.y_bound = r.y_bound;
  out.ws.rows.assign(r.working_set.rows.begin(), r.working_set.rows.end());
  out.ws.bounds.assign(r.working_set.bounds.begin(), r.working_set.bounds.end());
  out.kkt = r.kkt;
  out.objective = r.objective;
  return out;
}

using Solve = DynResult (*)(const DynQp&, const QpSettings&, const DynWs*);

// Small hand-written problems run on a few padded sizes (absent rows
// [-inf, inf], zero equality rows 0 = 0) to keep the number of solver
// instantiations, and so the compile time, down. The result is cut back.
DynResult solve_small(const DynQp& qp, const QpSettings& settings = {}, const DynWs* warm = nullptr) {
  const int n = int(qp.H.rows()), me = int(qp.A.rows()), mi = int(qp.C.rows());
  int pe = 0, pi = 0;
  Solve fn = nullptr;
  if (n == 2 && me <= 1 && mi <= 3) {
    pe = 1, pi = 3, fn = solve<2, 1, 3>;
  } else if (n == 3 && me <= 2 && mi <= 2) {
    pe = 2, pi = 2, fn = solve<3, 2, 2>;
  } else if (n == 6 && me <= 1 && mi <= 9) {
    pe = 1, pi = 9, fn = solve<6, 1, 9>;
  }
  REQUIRE(fn != nullptr);
  DynQp p = qp;
  p.A = MatrixXd::Zero(pe, n);
  p.A.topRows(me) = qp.A;
  p.b = VectorXd::Zero(pe);
  p.b.head(me) = qp.b;
  p.C = MatrixXd::Zero(pi, n);
  p.C.topRows(mi) = qp.C;
  p.cl = VectorXd::Constant(pi, -kInf);
  p.cu = VectorXd::Constant(pi, kInf);
  p.cl.head(mi) = qp.cl;
  p.cu.head(mi) = qp.cu;
  DynWs w;
  if (warm != nullptr) {
    w = *warm;
    w.rows.resize(static_cast<std::size_t>(pi), 0);
  }
  DynResult r = fn(p, settings, warm != nullptr ? &w : nullptr);
  r.y_eq = r.y_eq.head(me).eval();
  r.y_ineq = r.y_ineq.head(mi).eval();
  r.ws.rows.resize(static_cast<std::size_t>(mi));
  return r;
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

void run_known_optimum(int n, int me, int mi, Solve solve_fn, int seeds, unsigned seed0) {
  const double conds[] = {1.0, 1e4, 1e8};
  double worst_x = 0, worst_kkt = 0;
  int total_iter = 0, max_iter = 0;
  for (double cond : conds) {
    for (int s = 0; s < seeds; ++s) {
      GenOptions opt;
      opt.cond = cond;
      const unsigned seed = seed0 + unsigned(s) * 7919u + unsigned(std::log10(cond)) * 104729u;
      const DynGen gen = make_qp(n, me, mi, seed, opt);
      const DynResult r = solve_fn(gen.qp, {}, nullptr);
      INFO("<" << n << "," << me << "," << mi << "> cond " << cond << " seed " << seed << " status "
               << sailopt::to_string(r.status));
      REQUIRE(r.status == QpStatus::kOptimal);
      const double ex = dinf(r.x, gen.x_star);
      const double xs = ninf(gen.x_star);
      CHECK(ex <= kXTol * (1.0 + xs));
      CHECK(r.kkt.stationarity <= kKktTol);
      CHECK(r.kkt.feasibility <= kKktTol);
      CHECK(r.kkt.complementarity <= kKktTol);
      const Check c = check(gen.qp, r);  // independent of the solver's own kkt
      CHECK(c.stationarity <= kKktTol);
      CHECK(c.feasibility <= kKktTol);
      CHECK(c.complementarity <= kKktTol);
      CHECK(c.signs_ok);
      // Multipliers are unique here (independent active normals, strictly
      // complementary): they must match the construction.
      const double ey = std::max({dinf(r.y_eq, gen.y_eq), dinf(r.y_ineq, gen.y_ineq), dinf(r.y_bound, gen.y_bound)});
      CHECK(ey <= 1e-6);
      worst_x = std::max(worst_x, ex / (1.0 + xs));
      worst_kkt = std::max({worst_kkt, r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity});
      total_iter += r.iterations;
      max_iter = std::max(max_iter, r.iterations);
    }
  }
  WARN("<" << n << "," << me << "," << mi << ">: worst |x-x*|/(1+|x*|) " << worst_x << ", worst KKT " << worst_kkt
           << ", iterations mean " << double(total_iter) / (3 * seeds) << " max " << max_iter);
}

}  // namespace

TEST_CASE("qp: random known-optimum problems", "[qp]") {
  run_known_optimum(8, 3, 0, solve<8, 3, 0>, 40, 1u);
  run_known_optimum(20, 4, 7, solve<20, 4, 7>, 40, 2u);
  run_known_optimum(26, 4, 10, solve<26, 4, 10>, 40, 3u);
  run_known_optimum(4, 1, 1, solve<4, 1, 1>, 40, 4u);
  run_known_optimum(2, 0, 2, solve<2, 0, 2>, 40, 5u);
  run_known_optimum(1, 0, 0, solve<1, 0, 0>, 10, 6u);
  run_known_optimum(6, 0, 15, solve<6, 0, 15>, 40, 7u);  // more rows than variables
  run_known_optimum(5, 5, 3, solve<5, 5, 3>, 20, 8u);    // equalities fix x
}

TEST_CASE("qp: status names", "[qp]") {
  CHECK(std::string(sailopt::to_string(QpStatus::kOptimal)) == "optimal");
  CHECK(std::string(sailopt::to_string(QpStatus::kInfeasible)) == "infeasible");
  CHECK(std::string(sailopt::to_string(QpStatus::kNonConvex)) == "non_convex");
  CHECK(std::string(sailopt::to_string(QpStatus::kIterationLimit)) == "iteration_limit");
  CHECK(std::string(sailopt::to_string(QpStatus::kNumericalFailure)) == "numerical_failure");
}

TEST_CASE("qp: unconstrained and box problems", "[qp]") {
  DynQp qp = unconstrained_box(3, 0, 1, -2.0);
  const DynResult r = solve_small(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(dinf(r.x, Eigen::Vector3d(2, 2, 2)) < 1e-14);
  CHECK(r.iterations == 0);
  CHECK(r.objective == Approx(-6.0));
  qp.xu.setConstant(1.0);
  qp.xl << -kInf, 1.0, -kInf;  // x1 fixed at 1 by xl == xu
  qp.C << 1, 1, 1;
  qp.cu[0] = 2.5;
  const DynResult r2 = solve_small(qp);
  REQUIRE(r2.status == QpStatus::kOptimal);
  // x1 = 1 fixed; x0 + x2 <= 1.5 with x0 = x2 by symmetry
  CHECK(dinf(r2.x, Eigen::Vector3d(0.75, 1.0, 0.75)) < 1e-14);
  CHECK(r2.y_ineq[0] == Approx(1.25));  // >= 0 at the upper side
  CHECK(r2.ws.rows[0] == 1);
  CHECK(r2.ws.bounds[1] != 0);  // fixed bound reported active
  CHECK(r2.ws.bounds[0] == 0);
  CHECK(r2.kkt.stationarity < 1e-14);
}

TEST_CASE("qp: iteration limit", "[qp]") {
  DynQp qp = unconstrained_box(2, 0, 0, -10.0);
  qp.xu.setConstant(1.0);  // two bounds to add: needs 2 iterations
  QpSettings s;
  s.max_iterations = 1;
  const DynResult r = solve_small(qp, s);
  CHECK(r.status == QpStatus::kIterationLimit);
  CHECK(r.iterations == 1);
  s.max_iterations = 2;
  CHECK(solve_small(qp, s).status == QpStatus::kOptimal);
  // A bigger one: every seed needs >= 2 iterations and stops at 1.
  GenOptions opt;
  opt.min_active = 8;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const DynGen gen = make_qp(26, 4, 10, 100 + seed, opt);
    const int cold = solve<26, 4, 10>(gen.qp).iterations;
    REQUIRE(cold >= 2);
    s.max_iterations = 1;
    CHECK(solve<26, 4, 10>(gen.qp, s).status == QpStatus::kIterationLimit);
    s.max_iterations = cold;
    CHECK(solve<26, 4, 10>(gen.qp, s).status == QpStatus::kOptimal);
  }
}

TEST_CASE("qp: infeasible problems are detected", "[qp]") {
  SECTION("contradictory bounds and row") {
    DynQp qp = unconstrained_box(2, 0, 1, 0.0);
    qp.xu.setZero();  // x <= 0
    qp.C << 1, 1;     // x0 + x1 >= 1
    qp.cl[0] = 1;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    qp.cl[0] = 0;  // touching: feasible, x = 0
    const DynResult r = solve_small(qp);
    CHECK(r.status == QpStatus::kOptimal);
    CHECK(r.x.norm() < 1e-14);
  }
  SECTION("empty bound or row interval") {
    DynQp qp = unconstrained_box(2, 0, 1, 0.0);
    qp.xl[0] = 1;
    qp.xu[0] = 0;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    qp = unconstrained_box(2, 0, 1, 0.0);
    qp.C << 1, 0;
    qp.cl[0] = 2;
    qp.cu[0] = 1;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    qp.cl[0] = kInf;  // lower side at +inf cannot hold
    qp.cu[0] = kInf;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
  }
  SECTION("inconsistent equalities") {
    DynQp qp = unconstrained_box(3, 2, 0, 1.0);
    qp.A << 1, 1, 0, 2, 2, 0;
    qp.b << 1, 3;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    qp.b << 1, 2;  // consistent
    const DynResult r = solve_small(qp);
    CHECK(r.status == QpStatus::kOptimal);
    CHECK(r.kkt.feasibility < 1e-14);
  }
  SECTION("equality against bounds") {
    DynQp qp = unconstrained_box(2, 1, 0, 0.0);
    qp.A << 1, 1;
    qp.b << 3;
    qp.xu.setConstant(1.0);
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
  }
  SECTION("contradictory fixed rows") {
    DynQp qp = unconstrained_box(3, 0, 2, 0.0);
    qp.C << 1, 2, 3, 2, 4, 6;
    qp.cl << 1, 3;  // 2*(row 0) = 2 != 3
    qp.cu = qp.cl;
    CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    qp.cl << 1, 2;
    qp.cu = qp.cl;
    CHECK(solve_small(qp).status == QpStatus::kOptimal);
  }
  SECTION("random problems plus a row beyond the box") {
    for (unsigned seed = 0; seed < 30; ++seed) {
      DynQp qp = make_qp(6, 1, 3, 200 + seed).qp;
      qp.xl = qp.xl.cwiseMax(-5.0);
      qp.xu = qp.xu.cwiseMin(5.0);
      MatrixXd row = MatrixXd::Zero(1, 6);
      row(0, seed % 6) = seed % 2 ? 1.0 : -1.0;  // +-x_k >= 10
      append_rows(qp, row, VectorXd::Constant(1, 10.0), VectorXd::Constant(1, kInf));
      CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    }
  }
}

// definite_only (the SQP's convexity test, settings.hpp): H's Cholesky
// factorisation comes first. Eigenvalues 1 and 3: definite; 3 and -1:
// indefinite; 2 and 0: singular (its second pivot is 0, not above the
// tolerance). A NaN in H's lower triangle fails the factorisation as a
// numerical failure, and an indefinite H is kNonConvex whatever else is
// wrong (here crossed bounds).
TEST_CASE("qp: definite_only tells definite from indefinite and singular H before the input checks", "[qp]") {
  QpSettings s;
  s.definite_only = true;
  DynQp qp = unconstrained_box(2, 0, 1, 1.0);
  qp.H << 2, 1, 1, 2;
  CHECK(solve_small(qp, s).status == QpStatus::kOptimal);
  qp.H << 1, 2, 2, 1;
  CHECK(solve_small(qp, s).status == QpStatus::kNonConvex);
  qp.H << 1, 1, 1, 1;
  CHECK(solve_small(qp, s).status == QpStatus::kNonConvex);
  CHECK(solve_small(qp).status != QpStatus::kNonConvex);  // semidefinite H is allowed without it
  qp.H << 1, 0, std::numeric_limits<double>::quiet_NaN(), 1;
  CHECK(solve_small(qp, s).status == QpStatus::kNumericalFailure);
  qp.H << 1, 2, 2, 1;
  qp.xl[0] = 1.0;
  qp.xu[0] = -1.0;
  CHECK(solve_small(qp, s).status == QpStatus::kNonConvex);
}

// A solver type of QpHessian::kDefinite (the SQP's and the RTI
// controller's) has the definite_only contract on every solve, without the
// semidefinite code. On definite H it runs the same operations as the
// semidefinite type with definite_only, so its result is bitwise that one
// (and the generator's known optimum, to the QP's certify tolerance over
// cond(H) = 1e3); on a singular H it is kNonConvex even without
// definite_only, where the semidefinite type solves (H = diag(1, 0), g = 0,
// x_2 in [-1, 1]: optimum 0).
TEST_CASE("qp: a kDefinite solver is definite_only on every solve", "[qp]") {
  QpSettings definite;
  definite.definite_only = true;
  GenOptions opt;
  opt.cond = 1e3;
  for (unsigned seed = 0; seed < 5; ++seed) {
    const DynGen k = make_qp(20, 4, 7, 900 + seed, opt);
    const DynResult a = solve<20, 4, 7>(k.qp, definite);
    const DynResult b = solve<20, 4, 7, QpHessian::kDefinite>(k.qp);
    REQUIRE(a.status == QpStatus::kOptimal);
    CHECK(b.status == QpStatus::kOptimal);
    CHECK(b.iterations == a.iterations);
    CHECK(dinf(b.x, a.x) == 0.0);
    CHECK(dinf(b.y_ineq, a.y_ineq) == 0.0);
    CHECK(dinf(b.x, k.x_star) <= 1e-6 * (1.0 + ninf(k.x_star)));
  }
  DynQp singular = unconstrained_box(2, 1, 3, 0.0);
  singular.H << 1, 0, 0, 0;
  singular.xl[1] = -1.0;
  singular.xu[1] = 1.0;
  const DynResult semidefinite = solve<2, 1, 3>(singular);
  REQUIRE(semidefinite.status == QpStatus::kOptimal);
  CHECK(ninf(semidefinite.x) <= 1e-9);
  CHECK(solve<2, 1, 3, QpHessian::kDefinite>(singular).status == QpStatus::kNonConvex);
}

TEST_CASE("qp: non-convex Hessian", "[qp]") {
  DynQp qp = unconstrained_box(2, 0, 1, 1.0);
  qp.H << 1, 0, 0, -1;
  CHECK(solve_small(qp).status == QpStatus::kNonConvex);
  qp.H << 1, 2, 2, 1;  // eigenvalues 3, -1
  CHECK(solve_small(qp).status == QpStatus::kNonConvex);
  qp.H.setZero();  // LP with g = (1, 1) and no constraints: unbounded, not non-convex
  CHECK(solve_small(qp).status == QpStatus::kUnbounded);
  qp.H << 1, 0, 0, 0;  // singular semidefinite, g_2 = 1 along the null space: unbounded
  CHECK(solve_small(qp).status == QpStatus::kUnbounded);
  qp.H << 1, 0, 0, 1e-9;  // ill-conditioned but definite: fine
  CHECK(solve_small(qp).status == QpStatus::kOptimal);
  for (unsigned seed = 0; seed < 10; ++seed) {  // one negative eigenvalue in 20
    GenOptions opt;
    opt.cond = 1e3;
    opt.negative_eigenvalue = int(seed) * 2;
    const DynQp g = make_qp(20, 4, 7, 250 + seed, opt).qp;
    CHECK(solve<20, 4, 7>(g).status == QpStatus::kNonConvex);
  }
}

TEST_CASE("qp: NaN or inf in the data is a numerical failure", "[qp]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DynQp base = unconstrained_box(2, 1, 1, 1.0);
  base.A << 1, 1;
  base.C << 1, -1;
  base.cl[0] = -1;
  CHECK(solve_small(base).status == QpStatus::kOptimal);
  DynQp qp = base;
  qp.g[1] = nan;
  const DynResult r = solve_small(qp);
  CHECK(r.status == QpStatus::kNumericalFailure);
  CHECK(std::isnan(r.x[0]));  // documented: no point for a non-optimal status
  qp = base;
  qp.H(1, 0) = kInf;  // the lower triangle is read (the upper one is not)
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.A(0, 0) = nan;
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.b[0] = kInf;
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.C(0, 1) = nan;
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.cu[0] = nan;
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
  qp = base;
  qp.xl[1] = nan;
  CHECK(solve_small(qp).status == QpStatus::kNumericalFailure);
}

TEST_CASE("qp: all-zero rows never yield an infeasible point marked optimal", "[qp]") {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const DynGen gen = make_qp(6, 1, 3, 300 + seed);
    DynQp qp = gen.qp;
    append_rows(qp, MatrixXd::Zero(1, 6), VectorXd::Zero(1), VectorXd::Zero(1));
    const double ok[][2] = {{-1, 2}, {0, 0}, {-kInf, 0}, {0, kInf}, {-kInf, kInf}};
    for (const auto& b : ok) {
      qp.cl[3] = b[0];
      qp.cu[3] = b[1];
      const DynResult r = solve_small(qp);
      INFO("seed " << seed << " [" << b[0] << ", " << b[1] << "]");
      REQUIRE(r.status == QpStatus::kOptimal);
      CHECK(dinf(r.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
      CHECK(r.kkt.feasibility <= kKktTol);
      CHECK(r.y_ineq[3] == 0.0);
    }
    const double bad[][2] = {{1, 2}, {-2, -1}, {1, 1}, {-kInf, -1e-3}, {1e-3, kInf}};
    for (const auto& b : bad) {
      qp.cl[3] = b[0];
      qp.cu[3] = b[1];
      CHECK(solve_small(qp).status == QpStatus::kInfeasible);
    }
  }
  // All-zero equality row: 0 = 0 is fine, 0 = 1 is not.
  DynQp qp = unconstrained_box(3, 2, 0, 1.0);
  qp.A << 1, 2, 3, 0, 0, 0;
  qp.b << 1, 0;
  CHECK(solve_small(qp).status == QpStatus::kOptimal);
  qp.b << 1, 1;
  CHECK(solve_small(qp).status == QpStatus::kInfeasible);
}

TEST_CASE("qp: duplicated and opposite-sign duplicated rows", "[qp]") {
  for (unsigned seed = 0; seed < 40; ++seed) {
    GenOptions opt;
    opt.min_active = 2;
    const DynGen gen = make_qp(6, 1, 3, 400 + seed, opt);
    DynQp qp = gen.qp;
    append_rows(qp, -gen.qp.C, -gen.qp.cu, -gen.qp.cl);      // opposite sign, same set
    append_rows(qp, gen.qp.C, gen.qp.cl, gen.qp.cu);         // exact duplicate
    const DynResult r = solve_small(qp);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK(dinf(r.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
    CHECK(r.kkt.feasibility <= kKktTol);
    CHECK(r.kkt.stationarity <= kKktTol);
    const Check c = check(qp, r);
    CHECK(c.signs_ok);
    CHECK(c.feasibility <= kKktTol);
    // The three copies of each row together carry the original multiplier.
    for (int i = 0; i < 3; ++i)
      CHECK(r.y_ineq[i] - r.y_ineq[i + 3] + r.y_ineq[i + 6] == Approx(gen.y_ineq[i]).margin(1e-7));
    // Make the opposite copy of each row contradict the original.
    for (int i = 0; i < 3; ++i) {
      DynQp bad = qp;
      if (gen.qp.cu[i] < kInf) {  // c x <= cu; copy: -c x <= -cu - 0.5, i.e. c x >= cu + 0.5
        bad.cl[i + 3] = -kInf;
        bad.cu[i + 3] = -gen.qp.cu[i] - 0.5;
      } else if (gen.qp.cl[i] > -kInf) {  // c x >= cl; copy: -c x >= -cl + 0.5, i.e. c x <= cl - 0.5
        bad.cl[i + 3] = -gen.qp.cl[i] + 0.5;
        bad.cu[i + 3] = kInf;
      } else {
        continue;
      }
      const DynResult rb = solve_small(bad);
      CHECK(rb.status == QpStatus::kInfeasible);
    }
  }
}

TEST_CASE("qp: linearly dependent consistent equalities", "[qp]") {
  for (unsigned seed = 0; seed < 40; ++seed) {
    const DynGen gen = make_qp(7, 2, 3, 500 + seed);
    DynQp qp = gen.qp;
    qp.A.resize(5, 7);
    qp.b.resize(5);
    qp.A.topRows(2) = gen.qp.A;
    qp.b.head(2) = gen.qp.b;
    qp.A.row(2) = gen.qp.A.row(0) + gen.qp.A.row(1);  // sum
    qp.b[2] = gen.qp.b[0] + gen.qp.b[1];
    qp.A.row(3) = -3.0 * gen.qp.A.row(0);  // multiple
    qp.b[3] = -3.0 * gen.qp.b[0];
    qp.A.row(4) = gen.qp.A.row(1);  // duplicate
    qp.b[4] = gen.qp.b[1];
    const DynResult r = solve<7, 5, 3>(qp);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK(dinf(r.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
    CHECK(r.kkt.feasibility <= kKktTol);
    CHECK(r.kkt.stationarity <= kKktTol);
    CHECK(dinf(r.y_ineq, gen.y_ineq) <= 1e-6);
    DynQp bad = qp;
    bad.b[3] += 1e-3;  // inconsistent
    CHECK(solve<7, 5, 3>(bad).status == QpStatus::kInfeasible);
  }
}

TEST_CASE("qp: H and C with norms 1e6 return feasible optimal points", "[qp]") {
  const double scales[][2] = {{1e6, 1e6}, {1e6, 1.0}, {1.0, 1e6}, {1e-6, 1e-6}};
  for (unsigned seed = 0; seed < 80; ++seed) {
    GenOptions opt;
    opt.h_scale = scales[seed % 4][0];
    opt.row_scale = scales[seed % 4][1];
    opt.cond = 1e4;
    opt.min_active = 6;
    const DynGen gen = make_qp(20, 4, 7, 600 + seed, opt);
    const DynResult r = solve<20, 4, 7>(gen.qp);
    INFO("seed " << seed << " |H| " << opt.h_scale << " |C| " << opt.row_scale);
    REQUIRE(r.status == QpStatus::kOptimal);
    const double xs = ninf(gen.x_star);
    CHECK(dinf(r.x, gen.x_star) <= kXTol * (1 + xs));
    // No inequality violated beyond the rounding of c'x (~1e-16 |c||x| per
    // term): checked relative to the row's norm, i.e. as a distance.
    for (int i = 0; i < 7; ++i) {
      const double v = gen.qp.C.row(i).dot(r.x);
      const double scale = gen.qp.C.row(i).norm() * (1 + ninf(r.x));
      CHECK(gen.qp.cl[i] - v <= 1e-13 * scale);
      CHECK(v - gen.qp.cu[i] <= 1e-13 * scale);
    }
    // The reported (absolute) feasibility agrees: |C rows| ~ row_scale * sqrt(20);
    // stationarity is ~eps times the largest term |H||x|, |g|, |C'y|.
    const double big = std::max({opt.h_scale, opt.row_scale, 1.0});
    CHECK(r.kkt.feasibility <= 1e-13 * 5 * std::max(opt.row_scale, 1.0) * (1 + xs));
    CHECK(r.kkt.stationarity <= 1e-13 * (1 + ninf(gen.qp.g) + big));
  }
  // A single steep row violated by a tiny absolute amount at the
  // unconstrained minimum must still be brought in.
  DynQp qp = unconstrained_box(2, 0, 1, 0.0);
  qp.H *= 1e6;
  qp.C << 1e6, 1e6;
  qp.cl[0] = 1e-3;  // distance 7e-10 from x = 0
  const DynResult r = solve_small(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(qp.C.row(0).dot(r.x) >= 1e-3 * (1 - 1e-12));
  CHECK(r.ws.rows[0] == -1);
  CHECK(r.y_ineq[0] < 0.0);
}

TEST_CASE("qp: ties in the ratio test and degenerate vertices", "[qp]") {
  // Five constraints through (1,1), the optimum: x0 <= 1, x1 <= 1,
  // x0 + x1 <= 2, 2x0 + x1 <= 3, x0 + 2x1 <= 3.
  DynQp qp = unconstrained_box(2, 0, 3, -2.0);
  qp.xu << 1, 1;
  qp.C << 1, 1, 2, 1, 1, 2;
  qp.cu << 2, 3, 3;
  const DynResult r = solve_small(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(dinf(r.x, Eigen::Vector2d(1, 1)) < 1e-14);
  CHECK(check(qp, r).signs_ok);
  CHECK(r.kkt.stationarity < 1e-14);
  // Same with symmetric g: equal ratios u/r in the dual step.
  qp.g << -3, -3;
  const DynResult r3 = solve_small(qp);
  REQUIRE(r3.status == QpStatus::kOptimal);
  CHECK(dinf(r3.x, Eigen::Vector2d(1, 1)) < 1e-14);
  CHECK(check(qp, r3).signs_ok);
  // Random problems with extra constraints active at x* with zero multiplier.
  for (unsigned seed = 0; seed < 60; ++seed) {
    GenOptions opt;
    opt.weakly_active = 4;
    opt.cond = seed % 2 ? 1e6 : 1.0;
    const DynGen gen = make_qp(20, 4, 7, 700 + seed, opt);
    const DynResult rr = solve<20, 4, 7>(gen.qp);
    INFO("seed " << seed);
    REQUIRE(rr.status == QpStatus::kOptimal);
    CHECK(dinf(rr.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
    CHECK(rr.kkt.stationarity <= kKktTol);
    CHECK(rr.kkt.feasibility <= kKktTol);
    CHECK(rr.kkt.complementarity <= kKktTol);
    CHECK(check(gen.qp, rr).signs_ok);
  }
}

TEST_CASE("qp: warm start with the optimal working set", "[qp]") {
  GenOptions opt;
  opt.min_active = 10;
  for (unsigned seed = 0; seed < 30; ++seed) {
    opt.cond = seed % 3 == 0 ? 1e6 : 10.0;
    const DynGen gen = make_qp(26, 4, 10, 800 + seed, opt);
    const DynResult cold = solve<26, 4, 10>(gen.qp);
    REQUIRE(cold.status == QpStatus::kOptimal);
    REQUIRE(cold.iterations >= 2);
    const DynResult w1 = solve<26, 4, 10>(gen.qp, {}, &cold.ws);
    INFO("seed " << seed);
    CHECK(w1.status == QpStatus::kOptimal);
    CHECK(w1.iterations <= 1);
    CHECK(dinf(w1.x, cold.x) <= 1e-9);
    const DynResult w2 = solve<26, 4, 10>(gen.qp, {}, &gen.ws_star);  // the constructed one
    CHECK(w2.status == QpStatus::kOptimal);
    CHECK(w2.iterations <= 1);
    CHECK(dinf(w2.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
  }
}

TEST_CASE("qp: warm start on a perturbed problem needs fewer iterations", "[qp]") {
  GenOptions opt;
  opt.min_active = 10;
  int cold_total = 0, warm_total = 0;
  for (unsigned seed = 0; seed < 30; ++seed) {
    const DynGen gen = make_qp(26, 4, 10, 900 + seed, opt);
    const DynResult base = solve<26, 4, 10>(gen.qp);
    REQUIRE(base.status == QpStatus::kOptimal);
    // Perturb g, b and the row bounds (as between two SQP iterations).
    DynQp qp = gen.qp;
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1e-3);
    for (int i = 0; i < 26; ++i) qp.g[i] += normal(rng);
    for (int i = 0; i < 10; ++i) {
      const double shift = normal(rng);
      qp.cl[i] += shift;
      qp.cu[i] += shift;
    }
    for (int i = 0; i < 4; ++i) qp.b[i] += normal(rng);
    const DynResult cold = solve<26, 4, 10>(qp);
    REQUIRE(cold.status == QpStatus::kOptimal);
    const DynResult warm = solve<26, 4, 10>(qp, {}, &base.ws);
    INFO("seed " << seed << " cold " << cold.iterations << " warm " << warm.iterations);
    REQUIRE(warm.status == QpStatus::kOptimal);
    CHECK(warm.iterations < cold.iterations);
    CHECK(dinf(warm.x, cold.x) <= 1e-9);
    cold_total += cold.iterations;
    warm_total += warm.iterations;
  }
  WARN("perturbed <26,4,10>: iterations cold " << cold_total << ", warm " << warm_total << " (30 problems)");
}

TEST_CASE("qp: warm start from a wrong working set still solves", "[qp]") {
  for (unsigned seed = 0; seed < 40; ++seed) {
    const DynGen gen = make_qp(20, 4, 7, 1000 + seed);
    std::mt19937 rng(seed);
    DynWs ws;
    for (int i = 0; i < 7; ++i) ws.rows.push_back(static_cast<signed char>(int(rng() % 3) - 1));
    for (int i = 0; i < 20; ++i) ws.bounds.push_back(static_cast<signed char>(int(rng() % 3) - 1));
    ws.rows[0] = 7;  // garbage values are ignored
    const DynResult r = solve<20, 4, 7>(gen.qp, {}, &ws);
    INFO("seed " << seed);
    REQUIRE(r.status == QpStatus::kOptimal);
    CHECK(dinf(r.x, gen.x_star) <= kXTol * (1 + ninf(gen.x_star)));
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
  if (pid == 0) {                   // child: a dynamic allocation with malloc forbidden
    std::signal(SIGABRT, SIG_DFL);  // bypass Catch's fatal-signal handler
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, 2);  // the expected assertion message would look like a failure
    Eigen::internal::set_is_malloc_allowed(false);
    MatrixXd m(10, 10);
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
  static QpProblem<26, 4, 10> p26;
  static QpProblem<8, 3, 0> p8;
  static QpProblem<20, 4, 7> p20, bad;
  GenOptions opt;
  opt.min_active = 8;
  to_fixed(make_qp(26, 4, 10, 1100, opt).qp, p26);
  to_fixed(make_qp(8, 3, 0, 1101).qp, p8);
  to_fixed(make_qp(20, 4, 7, 1102, opt).qp, p20);
  bad = p20;
  bad.xl[0] = 1;
  bad.xu[0] = -1;
  QpStatus st[6];
  int iters = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  st[0] = s26.solve(p26).status;
  const QpWorkingSet<26, 10> ws = s26.result().working_set;
  st[1] = s26.solve(p26, {}, &ws).status;
  iters = s26.result().iterations;
  st[2] = s8.solve(p8).status;
  st[3] = s20.solve(p20).status;
  st[4] = s20.solve(bad).status;
  QpSettings lim;
  lim.max_iterations = 1;
  st[5] = s26.solve(p26, lim).status;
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
