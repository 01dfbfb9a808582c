// SPDX-License-Identifier: BSD-2-Clause
// Tests of the QP on positive semidefinite Hessians and LPs, the
// certified statuses and the settings validation, and sizes past
// Eigen's stack limit. Published test problems carry their source and
// reference objective; constructed ones their known solution.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "sailopt/core/qp.hpp"

namespace {

using sailopt::QpProblem;
using sailopt::QpSettings;
using sailopt::QpSolver;
using sailopt::QpStatus;
using sailopt::InputError;
using sailopt::check_settings;
using sailopt::to_string;

constexpr double kInf = std::numeric_limits<double>::infinity();

template <int kN, int kE, int kI>
void clear(QpProblem<kN, kE, kI>& qp) {
  qp.H.setZero();
  qp.g.setZero();
  qp.A.setZero();
  qp.b.setZero();
  qp.C.setZero();
  qp.cl.setConstant(-kInf);
  qp.cu.setConstant(kInf);
  qp.xl.setConstant(-kInf);
  qp.xu.setConstant(kInf);
}

// Relative objective error against a published optimum, the tolerance the
// issue asks for: 1e-6 (the published values have 7-10 digits).
void check_objective(double f, double f_ref) { CHECK(std::fabs(f - f_ref) <= 1e-6 * std::max(1.0, std::fabs(f_ref))); }

// Hock & Schittkowski, "Test Examples for Nonlinear Programming Codes",
// Lecture Notes in Economics and Mathematical Systems 187, Springer 1981.
// Each QP's objective differs from the published f by the constant term
// dropped here, noted beside it.
TEST_CASE("qp: Hock-Schittkowski HS21 (definite, inequality and bounds)", "[qp]") {
  static QpProblem<2, 0, 1> qp;
  static QpSolver<2, 0, 1> s;
  clear(qp);
  qp.H.diagonal() << 0.02, 2.0;  // f = 0.01 x1^2 + x2^2 - 100
  qp.C << 10, -1;
  qp.cl << 10;
  qp.xl << 2, -50;
  qp.xu << 50, 50;
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  check_objective(r.objective - 100.0, -99.96);  // f* = -99.96 at (2, 0)
}

TEST_CASE("qp: Hock-Schittkowski HS35 (definite, one row)", "[qp]") {
  static QpProblem<3, 0, 1> qp;
  static QpSolver<3, 0, 1> s;
  clear(qp);
  qp.H << 4, 2, 2, 2, 4, 0, 2, 0, 2;  // f = 9 - 8x1 - 6x2 - 4x3 + 2x1^2 + 2x2^2 + x3^2 + 2x1x2 + 2x1x3
  qp.g << -8, -6, -4;
  qp.C << 1, 1, 2;
  qp.cu << 3;
  qp.xl.setZero();
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  check_objective(r.objective + 9.0, 1.0 / 9.0);  // f* = 1/9 at (4/3, 7/9, 4/9)
}

// HS51, HS52, HS53 share the structure (x_a - x2)^2 + (x2 + x3 - 2)^2 +
// (x4 - 1)^2 + (x5 - 1)^2 (constant 6); HS51 and HS53 have a = x1 - x2,
// singular H (rank 4 of 5): only the equalities make the solution unique.
template <int kN, int kE, int kI>
void hs5x_objective(QpProblem<kN, kE, kI>& qp, double a) {  // (a x1 - x2)^2 + ...
  qp.H.setZero();
  qp.H(0, 0) = 2 * a * a;
  qp.H(1, 0) = qp.H(0, 1) = -2 * a;
  qp.H(1, 1) = 2 + 2;
  qp.H(2, 1) = qp.H(1, 2) = 2;
  qp.H(2, 2) = 2;
  qp.H(3, 3) = 2;
  qp.H(4, 4) = 2;
  qp.g << 0, -4, -4, -2, -2;
}

TEST_CASE("qp: Hock-Schittkowski HS51, HS52, HS53 (HS51, HS53 singular H)", "[qp]") {
  static QpProblem<5, 3, 0> qp;
  static QpSolver<5, 3, 0> s;
  clear(qp);
  SECTION("HS51") {
    hs5x_objective(qp, 1.0);
    qp.A << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
    qp.b << 4, 0, 0;
    const auto& r = s.solve(qp);
    REQUIRE(r.status == QpStatus::kOptimal);
    check_objective(r.objective + 6.0, 0.0);  // f* = 0 at (1, 1, 1, 1, 1)
    CHECK((r.x.array() - 1.0).abs().maxCoeff() <= 1e-8);  // unique solution; cond ~1e2
  }
  SECTION("HS52") {
    hs5x_objective(qp, 4.0);
    qp.A << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
    qp.b << 0, 0, 0;
    const auto& r = s.solve(qp);
    REQUIRE(r.status == QpStatus::kOptimal);
    check_objective(r.objective + 6.0, 1859.0 / 349.0);  // f* = 1859/349 = 5.326647564
  }
  SECTION("HS53") {
    hs5x_objective(qp, 1.0);
    qp.A << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
    qp.b << 0, 0, 0;
    qp.xl.setConstant(-10);
    qp.xu.setConstant(10);
    const auto& r = s.solve(qp);
    REQUIRE(r.status == QpStatus::kOptimal);
    check_objective(r.objective + 6.0, 176.0 / 43.0);  // f* = 176/43 = 4.093023256
  }
}

TEST_CASE("qp: Hock-Schittkowski HS76 (definite, three rows)", "[qp]") {
  static QpProblem<4, 0, 3> qp;
  static QpSolver<4, 0, 3> s;
  clear(qp);
  // f = x1^2 + 0.5x2^2 + x3^2 + 0.5x4^2 - x1x3 + x3x4 - x1 - 3x2 + x3 - x4
  qp.H << 2, 0, -1, 0, 0, 1, 0, 0, -1, 0, 2, 1, 0, 0, 1, 1;
  qp.g << -1, -3, 1, -1;
  qp.C << 1, 2, 1, 1, 3, 1, 2, -1, 0, 1, 4, 0;
  qp.cu << 5, 4, kInf;
  qp.cl << -kInf, -kInf, 1.5;
  qp.xl.setZero();
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  check_objective(r.objective, -4.681818181);  // f* = -4.681818181 (= -103/22)
}

TEST_CASE("qp: Hock-Schittkowski HS118 (15 variables, 17 rows)", "[qp]") {
  static QpProblem<15, 0, 17> qp;
  static QpSolver<15, 0, 17> s;
  clear(qp);
  for (int k = 0; k < 5; ++k) {  // sum 2.3x + 1e-4 x^2 + 1.7y + 1e-4 y^2 + 2.2z + 1.5e-4 z^2
    qp.H(3 * k, 3 * k) = 2e-4;
    qp.H(3 * k + 1, 3 * k + 1) = 2e-4;
    qp.H(3 * k + 2, 3 * k + 2) = 3e-4;
    qp.g.segment<3>(3 * k) << 2.3, 1.7, 2.2;
  }
  const double up[3] = {13, 14, 13};
  for (int j = 0; j < 4; ++j)  // 0 <= x_{3j+i+3} - x_{3j+i} + 7 <= 13, 14, 13
    for (int i = 0; i < 3; ++i) {
      const int row = 3 * j + i;
      qp.C(row, 3 * j + i + 3) = 1;
      qp.C(row, 3 * j + i) = -1;
      qp.cl[row] = -7;
      qp.cu[row] = up[i] - 7;
    }
  const double demand[5] = {60, 50, 70, 85, 100};
  for (int k = 0; k < 5; ++k) {
    qp.C.block<1, 3>(12 + k, 3 * k).setOnes();
    qp.cl[12 + k] = demand[k];
  }
  qp.xl << 8, 43, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  qp.xu << 21, 57, 16, 90, 120, 60, 90, 120, 60, 90, 120, 60, 90, 120, 60;
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  check_objective(r.objective, 664.8204500);  // f* = 664.8204500
}

// Maros & Meszaros, "A repository of convex quadratic programming problems",
// Optimization Methods and Software 11-12 (1999), and its objective table.
TEST_CASE("qp: Maros-Meszaros TAME (singular H, equality and bounds)", "[qp]") {
  static QpProblem<2, 1, 0> qp;
  static QpSolver<2, 1, 0> s;
  clear(qp);
  qp.H << 2, -2, -2, 2;  // (x - y)^2: rank 1
  qp.A << 1, 1;
  qp.b << 1;
  qp.xl.setZero();
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(std::fabs(r.objective) <= 1e-9);  // published optimum 0.0 at (1/2, 1/2)
  CHECK(std::fabs(r.x[0] - 0.5) <= 1e-8);  // unique: x = y and x + y = 1
}

TEST_CASE("qp: Maros-Meszaros GENHS28 (singular H, 8 equalities)", "[qp]") {
  static QpProblem<10, 8, 0> qp;
  static QpSolver<10, 8, 0> s;
  clear(qp);
  for (int i = 0; i < 9; ++i) {  // sum (x_i + x_{i+1})^2: rank 9 of 10
    qp.H(i, i) += 2;
    qp.H(i + 1, i + 1) += 2;
    qp.H(i + 1, i) += 2;
    qp.H(i, i + 1) += 2;
  }
  for (int i = 0; i < 8; ++i) {  // x_i + 2 x_{i+1} + 3 x_{i+2} = 1
    qp.A(i, i) = 1;
    qp.A(i, i + 1) = 2;
    qp.A(i, i + 2) = 3;
    qp.b[i] = 1;
  }
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  check_objective(r.objective, 0.9271736900);  // published 9.2717369e-01
}

// ---- constructed problems with known solutions

// LP with a unique vertex optimum: x* random, n active bounds/rows chosen,
// g = -(N y) with y of the right sign; inactive constraints have slack.
TEST_CASE("qp: LPs with a unique vertex optimum (H = 0)", "[qp]") {
  static QpProblem<6, 1, 8> qp;
  static QpSolver<6, 1, 8> s;
  std::mt19937 rng(14);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.1, 1.0);
  double worst_x = 0, worst_kkt = 0;
  for (int trial = 0; trial < 50; ++trial) {
    clear(qp);
    Eigen::Matrix<double, 6, 1> x;
    for (int i = 0; i < 6; ++i) x[i] = normal(rng);
    for (int j = 0; j < 6; ++j) qp.A(0, j) = normal(rng);
    qp.b[0] = qp.A.row(0).dot(x);
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 6; ++j) qp.C(i, j) = normal(rng);
    Eigen::Matrix<double, 6, 1> stat = -qp.A.row(0).transpose() * normal(rng);
    // rows 0..4 active (5 + the equality = 6 = n: a vertex), the rest inactive
    for (int i = 0; i < 8; ++i) {
      const double v = qp.C.row(i).dot(x);
      const bool lower = (trial + i) % 2 == 0;
      if (i < 5) {
        const double y = unit(rng);
        if (lower) {
          qp.cl[i] = v;
          stat -= -y * qp.C.row(i).transpose();  // y_lower <= 0
        } else {
          qp.cu[i] = v;
          stat -= y * qp.C.row(i).transpose();
        }
      } else {
        qp.cl[i] = v - unit(rng);
        qp.cu[i] = v + unit(rng);
      }
    }
    qp.g = stat;  // g + A'y + C'y = 0
    qp.xl = x.array() - 1.0;
    qp.xu = x.array() + 1.0;
    const auto& r = s.solve(qp);
    INFO("trial " << trial);
    REQUIRE(r.status == QpStatus::kOptimal);
    worst_x = std::max(worst_x, (r.x - x).lpNorm<Eigen::Infinity>());
    worst_kkt = std::max({worst_kkt, r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity});
  }
  // Unique nondegenerate vertex of O(1) random rows: cond of the active
  // normals is ~1e2 at worst here, so 1e-8 / 1e-9 leave margins of 1e5.
  CHECK(worst_x <= 1e-8);
  CHECK(worst_kkt <= 1e-9);
}

TEST_CASE("qp: degenerate LP vertex (three rows through a 2-D vertex)", "[qp]") {
  static QpProblem<2, 0, 3> qp;
  static QpSolver<2, 0, 3> s;
  clear(qp);
  qp.g << -1, -1;  // max x + y
  qp.C << 1, 0, 0, 1, 1, 1;  // x <= 1, y <= 1, x + y <= 2: all active at (1, 1)
  qp.cu << 1, 1, 2;
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK((r.x.array() - 1.0).abs().maxCoeff() <= 1e-9);  // exact data, exact vertex
  CHECK(r.objective == Approx(-2.0).epsilon(1e-12));
}

// Singular H = B'B (rank 3 of 6) made unique by 3 equalities whose null
// space meets null(H) only at 0, plus active bounds with multipliers.
TEST_CASE("qp: singular PSD QPs made unique by the equalities", "[qp]") {
  static QpProblem<6, 3, 2> qp;
  static QpSolver<6, 3, 2> s;
  std::mt19937 rng(28);
  std::normal_distribution<double> normal;
  double worst_x = 0, worst_kkt = 0;
  for (int trial = 0; trial < 40; ++trial) {
    clear(qp);
    Eigen::Matrix<double, 3, 6> B;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) B(i, j) = normal(rng);
    qp.H = B.transpose() * B;
    Eigen::Matrix<double, 6, 1> x, y_bound = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < 6; ++i) x[i] = normal(rng);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) qp.A(i, j) = normal(rng);
    qp.b = qp.A * x;
    Eigen::Matrix<double, 3, 1> y_eq;
    for (int i = 0; i < 3; ++i) y_eq[i] = normal(rng);
    qp.xl = x.array() - 1.0;
    qp.xu = x.array() + 1.0;
    qp.xl[0] = x[0];  // active lower bound, multiplier -0.5
    y_bound[0] = -0.5;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 6; ++j) qp.C(i, j) = normal(rng);
    qp.cl = qp.C * x - Eigen::Matrix<double, 2, 1>::Constant(0.5);  // inactive
    qp.g = -(qp.H * x + qp.A.transpose() * y_eq + y_bound);
    const auto& r = s.solve(qp);
    INFO("trial " << trial);
    REQUIRE(r.status == QpStatus::kOptimal);
    worst_x = std::max(worst_x, (r.x - x).lpNorm<Eigen::Infinity>());
    worst_kkt = std::max({worst_kkt, r.kkt.stationarity, r.kkt.feasibility, r.kkt.complementarity});
  }
  // Random O(1) data: the reduced Hessian's condition is ~1e2-1e3; the
  // proximal iteration stops on the certificate (1e-9 relative), which
  // bounds the error in x by ~cond * 1e-9 / |H|: 1e-8 / 1e-9 as the issue asks.
  CHECK(worst_x <= 1e-8);
  CHECK(worst_kkt <= 1e-9);
}

TEST_CASE("qp: unbounded LP and singular QP give unbounded", "[qp]") {
  static QpProblem<2, 0, 1> qp;
  static QpSolver<2, 0, 1> s;
  clear(qp);
  qp.g << -1, -1;
  qp.C << 1, -1;  // x - y >= -1, x, y >= 0: the ray (1, 1) descends forever
  qp.cl << -1;
  qp.xl.setZero();
  const auto& lp = s.solve(qp);
  CHECK(lp.status == QpStatus::kUnbounded);
  CHECK(std::isnan(lp.x[0]));  // documented: no point is returned
  CHECK(lp.kkt.stationarity == kInf);
  qp.H << 1, -1, -1, 1;  // (x - y)^2 / 2: flat along (1, 1)
  CHECK(s.solve(qp).status == QpStatus::kUnbounded);
  qp.xu << 5, kInf;  // now bounded: x = 5, y = 6 (the row), objective -11 + 0.5
  const auto& b = s.solve(qp);
  REQUIRE(b.status == QpStatus::kOptimal);
  CHECK(b.objective == Approx(-10.5).epsilon(1e-9));
}

TEST_CASE("qp: indefinite H is non_convex, semidefinite is not", "[qp]") {
  static QpProblem<3, 0, 0> qp;
  static QpSolver<3, 0, 0> s;
  clear(qp);
  qp.xl.setConstant(-1);
  qp.xu.setConstant(1);
  qp.H << 1, 0, 0, 0, -1e-6, 0, 0, 0, 1;  // lambda_min -1e-6 |H|: beyond semidefinite_tol
  CHECK(s.solve(qp).status == QpStatus::kNonConvex);
  qp.H << 1, 2, 0, 2, 1, 0, 0, 0, 0;  // eigenvalues 3, -1, 0
  const auto& r = s.solve(qp);
  CHECK(r.status == QpStatus::kNonConvex);
  CHECK(std::isnan(r.x[0]));
  CHECK(std::isnan(r.objective));
  qp.H << 1, 1, 0, 1, 1, 0, 0, 0, 0;  // eigenvalues 2, 0, 0: semidefinite
  qp.g << 1, 0, -1;
  CHECK(s.solve(qp).status == QpStatus::kOptimal);
}

TEST_CASE("qp: a warm start from the optimal working set of an LP needs at most one iteration", "[qp]") {
  static QpProblem<3, 0, 2> qp;
  static QpSolver<3, 0, 2> s;
  clear(qp);
  qp.g << -1, -2, -3;
  qp.C << 1, 1, 1, 1, -1, 0;
  qp.cu << 4, 1;
  qp.xl.setZero();
  qp.xu.setConstant(2);
  const auto& cold = s.solve(qp);
  REQUIRE(cold.status == QpStatus::kOptimal);
  CHECK(cold.objective == Approx(-1 * 0 - 2 * 2 - 3 * 2).epsilon(1e-12));  // x = (0, 2, 2)
  const auto ws = cold.working_set;
  const auto& warm = s.solve(qp, {}, &ws);
  REQUIRE(warm.status == QpStatus::kOptimal);
  CHECK(warm.iterations <= 1);
}

// ---- sizes past Eigen's stack limit: 150 x 150 H (176 KiB) and 200 x 150 C
// (234 KiB), each beyond EIGEN_STACK_ALLOCATION_LIMIT (128 KiB), in static storage.
static_assert(!sailopt::kQpFitsEigenLimit<150, 150>, "the test must exceed Eigen's limit");
QpProblem<150, 0, 200> g_big_qp;
QpSolver<150, 0, 200> g_big_solver;

TEST_CASE("qp: a 150-variable 200-row QP in static storage compiles and solves", "[qp]") {
  std::mt19937 rng(150);
  std::normal_distribution<double> normal;
  clear(g_big_qp);
  // H = I + 0.1 * (M + M') / 2 shifted definite; x* = 0.5 * ones with rows
  // 0..49 active at their upper side (multiplier 1): g = -(H x* + C_act' y).
  g_big_qp.H.setIdentity();
  for (int j = 0; j < 150; ++j)
    for (int i = j + 1; i < 150; ++i) g_big_qp.H(i, j) = g_big_qp.H(j, i) = 0.01 * normal(rng);
  Eigen::Matrix<double, 150, 1> x = Eigen::Matrix<double, 150, 1>::Constant(0.5), y = x;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 150; ++j) g_big_qp.C(i, j) = normal(rng);
  g_big_qp.g.setZero();
  for (int i = 0; i < 200; ++i) {
    const double v = g_big_qp.C.row(i).dot(x);
    g_big_qp.cu[i] = i < 50 ? v : v + 1.0;
    if (i < 50) g_big_qp.g -= g_big_qp.C.row(i).transpose();
  }
  for (int j = 0; j < 150; ++j) y[j] = g_big_qp.H.row(j).dot(x);
  g_big_qp.g -= y;
  const auto& r = g_big_solver.solve(g_big_qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  // cond(H) <= (1 + 0.01*2*sqrt(150)) / (1 - 0.25) ~ 1.7 and 50 random
  // active rows: x* is unique and well conditioned, 1e-8 is 1e6 x rounding.
  CHECK((r.x - x).lpNorm<Eigen::Infinity>() <= 1e-8);
}

// ---- settings validation
TEST_CASE("qp: invalid settings are refused, exactly those check_settings names", "[qp]") {
  static QpProblem<2, 0, 0> qp;
  static QpSolver<2, 0, 0> s;
  clear(qp);
  qp.H.setIdentity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QpSettings bad[7];
  bad[0].feasibility_tol = nan;
  bad[1].multiplier_tol = -1e-12;
  bad[2].dependency_tol = 1.0;
  bad[3].certify_tol = kInf;
  bad[4].refinement_steps = -1;
  bad[5].proximal_weight = 0.0;
  bad[6].semidefinite_tol = nan;
  for (const QpSettings& b : bad) {
    const auto& r = s.solve(qp, b);
    CHECK(r.status == QpStatus::kInvalidSettings);
    CHECK(std::isnan(r.x[0]));
  }
  CHECK(std::string(sailopt::to_string(QpStatus::kInvalidSettings)) == "invalid_settings");
  CHECK(std::string(sailopt::to_string(QpStatus::kUnbounded)) == "unbounded");
  CHECK(s.solve(qp).status == QpStatus::kOptimal);  // the defaults are valid
  // Found by the SQP fuzz target: the SQP's check_settings(QpSettings) did
  // not test certify_tol, semidefinite_tol, proximal_weight and ray_tol and
  // allowed multiplier_tol = 0, so the SQP accepted settings its QP then
  // refused (qp_failure, invalid_settings). The QP's test is that check now.
  struct Case {
    void (*set)(QpSettings&);
    InputError field;
  };
  const Case cases[] = {
      {[](QpSettings& q) { q.multiplier_tol = 0.0; }, InputError::kQpMultiplierTol},
      {[](QpSettings& q) { q.refinement_sign_tol = 1.0; }, InputError::kQpRefinementSignTol},
      {[](QpSettings& q) { q.certify_tol = std::numeric_limits<double>::quiet_NaN(); }, InputError::kQpCertifyTol},
      {[](QpSettings& q) { q.semidefinite_tol = 0.0; }, InputError::kQpSemidefiniteTol},
      {[](QpSettings& q) { q.proximal_weight = 1.0; }, InputError::kQpProximalWeight},
      {[](QpSettings& q) { q.ray_tol = -1e-9; }, InputError::kQpRayTol},
  };
  for (const Case& c : cases) {
    QpSettings q;
    c.set(q);
    INFO(to_string(c.field));
    CHECK(check_settings(q) == c.field);
    CHECK(s.solve(qp, q).status == QpStatus::kInvalidSettings);
  }
}

TEST_CASE("qp: NaN in the unread upper triangle of H is ignored", "[qp]") {
  static QpProblem<2, 0, 0> qp;
  static QpSolver<2, 0, 0> s;
  clear(qp);
  qp.H << 2, std::numeric_limits<double>::quiet_NaN(), 0, 2;
  qp.g << -2, -4;
  const auto& r = s.solve(qp);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(r.x[1] == Approx(2.0).epsilon(1e-12));  // x = -H^-1 g = (1, 2)
}

}  // namespace
