// SPDX-License-Identifier: BSD-2-Clause
// The QP in float: known-optimum problems (qp_generator.hpp) rounded to
// float and solved by QpSolver<..., float> with the float defaults of
// settings.hpp, checked in double by the independent check against the
// tolerances those defaults state; an LP (the semidefinite path) and an
// infeasible problem (the Farkas certificate) in float.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "qp_generator.hpp"
#include "qp_kkt_check.hpp"
#include "sailopt/core/null_space_qp.hpp"
#include "sailopt/core/qp.hpp"

namespace {

using namespace qp_test;
using sailopt::BasicQpSettings;
using sailopt::QpProblem;
using sailopt::QpSolver;
using sailopt::QpStatus;

constexpr double kEpsF = std::numeric_limits<float>::epsilon();

// The solvers: the dense QP, and the null-space one (equality rows eliminated first).
template <int kVars, int kEq, int kIneq, class Scalar = float>
using Dense = QpSolver<kVars, kEq, kIneq, sailopt::NoProbe, sailopt::QpHessian::kSemidefinite, Scalar>;
template <int kVars, int kEq, int kIneq, class Scalar = float>
using NullSpace = sailopt::NullSpaceQpSolver<kVars, kEq, kIneq, sailopt::NoProbe, sailopt::QpHessian::kDefinite, Scalar>;

// d rounded to Scalar and solved by Solver, the result in double.
template <int kVars, int kEq, int kIneq, template <int, int, int, class> class Solver = Dense, class Scalar = float>
DynResult solve_float(const DynQp& d) {
  static Solver<kVars, kEq, kIneq, Scalar> solver;
  static QpProblem<kVars, kEq, kIneq, Scalar> qp;
  qp.H = d.H.cast<Scalar>();
  qp.g = d.g.cast<Scalar>();
  qp.A = d.A.cast<Scalar>();
  qp.b = d.b.cast<Scalar>();
  qp.C = d.C.cast<Scalar>();
  qp.cl = d.cl.cast<Scalar>();
  qp.cu = d.cu.cast<Scalar>();
  qp.xl = d.xl.cast<Scalar>();
  qp.xu = d.xu.cast<Scalar>();
  const auto& r = solver.solve(qp);
  DynResult out;
  out.status = r.status;
  out.iterations = r.iterations;
  out.x = r.x.template cast<double>();
  out.y_eq = r.y_eq.template cast<double>();
  out.y_ineq = r.y_ineq.template cast<double>();
  out.y_bound = r.y_bound.template cast<double>();
  out.ws.rows.assign(r.working_set.rows.begin(), r.working_set.rows.end());
  out.ws.bounds.assign(r.working_set.bounds.begin(), r.working_set.bounds.end());
  return out;
}

// The float data are the double problem rounded (relative eps_f / 2 per
// entry), which moves the optimum by up to ~cond(H) eps_f |x*|, and the
// certificate accepts a point whose residuals are up to certify_tol of the
// terms, a further cond(H) certify_tol: x is checked at cond (10 eps_f +
// certify_tol) (1 + |x*|). The KKT residuals, recomputed in double from
// the float point and the double data, are at most the float certificate
// (certify_tol relative to the terms, ~O(1) here, times a margin of 10 for
// the terms' size) plus that rounding of the data times the terms' size.
template <int kVars, int kEq, int kIneq, template <int, int, int, class> class Solver = Dense>
void known_optimum_in_float(unsigned seed0, int seeds) {
  const double certify = BasicQpSettings<float>{}.certify_tol;
  for (double cond : {1.0, 1e2, 1e3}) {
    for (int s = 0; s < seeds; ++s) {
      GenOptions opt;
      opt.cond = cond;
      const unsigned seed = seed0 + unsigned(s) * 7919u + unsigned(std::log10(cond)) * 104729u;
      const DynGen gen = make_qp(kVars, kEq, kIneq, seed, opt);
      const DynResult r = solve_float<kVars, kEq, kIneq, Solver>(gen.qp);
      INFO("<" << kVars << "," << kEq << "," << kIneq << "> cond " << cond << " seed " << seed << " status "
               << sailopt::to_string(r.status));
      REQUIRE(r.status == QpStatus::kOptimal);
      const double xs = ninf(gen.x_star);
      CHECK(dinf(r.x, gen.x_star) <= cond * (10 * kEpsF + certify) * (1 + xs));
      const Check c = check(gen.qp, r);
      const double kkt_tol = 10 * (certify + 64 * kEpsF) * (1 + xs);
      CHECK(c.stationarity <= kkt_tol);
      CHECK(c.feasibility <= kkt_tol);
      CHECK(c.complementarity <= kkt_tol);
    }
  }
}

}  // namespace

TEST_CASE("qp float: random known-optimum problems solve to the float tolerances", "[qp][float]") {
  known_optimum_in_float<8, 3, 0>(11u, 20);
  known_optimum_in_float<20, 4, 7>(12u, 20);
  known_optimum_in_float<26, 4, 10>(13u, 20);
}

TEST_CASE("qp float: an LP (H = 0) through the proximal iterations", "[qp][float]") {
  // min -x1 - x2 s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, 0 <= x <= 10: the
  // vertex (8/5, 6/5), objective -14/5 (by hand: the two rows active).
  DynQp lp;
  lp.H = Eigen::MatrixXd::Zero(2, 2);
  lp.g = Eigen::Vector2d(-1, -1);
  lp.A = Eigen::MatrixXd::Zero(0, 2);
  lp.b = Eigen::VectorXd::Zero(0);
  lp.C.resize(2, 2);
  lp.C << 1, 2, 3, 1;
  lp.cl = Eigen::Vector2d(-kInf, -kInf);
  lp.cu = Eigen::Vector2d(4, 6);
  lp.xl = Eigen::Vector2d(0, 0);
  lp.xu = Eigen::Vector2d(10, 10);
  const DynResult r = solve_float<2, 0, 2>(lp);
  REQUIRE(r.status == QpStatus::kOptimal);
  // The proximal iterations end within certify_tol of the vertex.
  CHECK(std::abs(r.x[0] - 1.6) <= 1e-4);
  CHECK(std::abs(r.x[1] - 1.2) <= 1e-4);
}

TEST_CASE("qp float: an infeasible problem is kInfeasible (a verified Farkas combination)", "[qp][float]") {
  // x1 + x2 >= 3 with 0 <= x <= 1: no point.
  DynQp qp;
  qp.H = Eigen::MatrixXd::Identity(2, 2);
  qp.g = Eigen::Vector2d(0, 0);
  qp.A = Eigen::MatrixXd::Zero(0, 2);
  qp.b = Eigen::VectorXd::Zero(0);
  qp.C.resize(2, 2);
  qp.C << 1, 1, 0, 0;
  qp.cl = Eigen::Vector2d(3, -kInf);
  qp.cu = Eigen::Vector2d(kInf, kInf);
  qp.xl = Eigen::Vector2d(0, 0);
  qp.xu = Eigen::Vector2d(1, 1);
  CHECK(solve_float<2, 0, 2>(qp).status == QpStatus::kInfeasible);
}

TEST_CASE("qp null space float: random known-optimum problems with equality rows solve to the float tolerances",
          "[qp][float]") {
  known_optimum_in_float<8, 3, 0, NullSpace>(21u, 20);
  known_optimum_in_float<20, 4, 7, NullSpace>(22u, 20);
  known_optimum_in_float<26, 6, 10, NullSpace>(23u, 20);
}

namespace {
// A known-optimum problem whose H is indefinite but positive definite on
// the null space of A: H0 - 10 A'A with H0 positive definite (unit
// eigenvalues), g made again from the KKT conditions at x*. On A's null
// space H = H0, so x* stays the unique optimum (second-order sufficient).
DynGen indefinite_off_null_space(unsigned seed) {
  DynGen gen = make_qp(12, 4, 6, seed);
  DynQp& qp = gen.qp;
  qp.H -= 10.0 * qp.A.transpose() * qp.A;
  qp.g = -(qp.H * gen.x_star + qp.A.transpose() * gen.y_eq + qp.C.transpose() * gen.y_ineq + gen.y_bound);
  return gen;
}
}  // namespace

TEST_CASE("qp null space: H indefinite off the equality rows' null space is solved; the dense QP calls it non-convex",
          "[qp]") {
  for (unsigned seed = 31; seed < 41; ++seed) {
    const DynGen gen = indefinite_off_null_space(seed);
    INFO("seed " << seed);
    // The dense QP needs H positive definite on the whole space.
    CHECK(solve_float<12, 4, 6, Dense, double>(gen.qp).status == QpStatus::kNonConvex);
    const DynResult r = solve_float<12, 4, 6, NullSpace, double>(gen.qp);
    REQUIRE(r.status == QpStatus::kOptimal);
    // H0 has unit eigenvalues and the rows O(1) entries: x* is
    // well-conditioned, so the certificate's 1e-9 of the terms pins x to
    // ~1e-8 (the terms reach ~10 |A|^2 |x*|).
    CHECK(dinf(r.x, gen.x_star) <= 1e-7 * (1 + ninf(gen.x_star)));
    CHECK(dinf(r.y_eq, gen.y_eq) <= 1e-6 * (1 + ninf(gen.y_eq)));
    sailopt::QpProblem<12, 4, 6> qp;
    qp.H = gen.qp.H;
    qp.g = gen.qp.g;
    qp.A = gen.qp.A;
    qp.b = gen.qp.b;
    qp.C = gen.qp.C;
    qp.cl = gen.qp.cl;
    qp.cu = gen.qp.cu;
    qp.xl = gen.qp.xl;
    qp.xu = gen.qp.xu;
    CHECK(sailopt::independent_kkt(qp, r));
  }
}

TEST_CASE("qp null space: dependent equality rows are a numerical failure, not a wrong point", "[qp]") {
  DynGen gen = make_qp(6, 2, 0, 51u);
  gen.qp.A.row(1) = 2.0 * gen.qp.A.row(0);  // the second row a multiple of the first, consistent
  gen.qp.b[1] = 2.0 * gen.qp.b[0];
  const DynResult r = solve_float<6, 2, 0, NullSpace, double>(gen.qp);
  CHECK(r.status == QpStatus::kNumericalFailure);
  CHECK_FALSE(r.x.allFinite());
}
