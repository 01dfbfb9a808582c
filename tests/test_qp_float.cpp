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
#include "sailopt/core/qp.hpp"

namespace {

using namespace qp_test;
using sailopt::BasicQpSettings;
using sailopt::QpProblem;
using sailopt::QpSolver;
using sailopt::QpStatus;

constexpr double kEpsF = std::numeric_limits<float>::epsilon();

template <int kVars, int kEq, int kIneq>
DynResult solve_float(const DynQp& d) {
  static QpSolver<kVars, kEq, kIneq, sailopt::NoProbe, sailopt::QpHessian::kSemidefinite, float> solver;
  static QpProblem<kVars, kEq, kIneq, float> qp;
  qp.H = d.H.cast<float>();
  qp.g = d.g.cast<float>();
  qp.A = d.A.cast<float>();
  qp.b = d.b.cast<float>();
  qp.C = d.C.cast<float>();
  qp.cl = d.cl.cast<float>();
  qp.cu = d.cu.cast<float>();
  qp.xl = d.xl.cast<float>();
  qp.xu = d.xu.cast<float>();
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
template <int kVars, int kEq, int kIneq>
void known_optimum_in_float(unsigned seed0, int seeds) {
  const double certify = BasicQpSettings<float>{}.certify_tol;
  for (double cond : {1.0, 1e2, 1e3}) {
    for (int s = 0; s < seeds; ++s) {
      GenOptions opt;
      opt.cond = cond;
      const unsigned seed = seed0 + unsigned(s) * 7919u + unsigned(std::log10(cond)) * 104729u;
      const DynGen gen = make_qp(kVars, kEq, kIneq, seed, opt);
      const DynResult r = solve_float<kVars, kEq, kIneq>(gen.qp);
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
