// SPDX-License-Identifier: BSD-2-Clause
// Hock-Schittkowski test problems with known solutions, written to the
// dense-NLP interface of lib/include/sailopt/core/nlp.hpp, with exact first and
// second derivatives by hand.
//
// Source: W. Hock and K. Schittkowski, "Test Examples for Nonlinear
// Programming Codes", Lecture Notes in Economics and Mathematical Systems
// 187, Springer, 1981 ("HS" below). Each problem keeps the book's numbering,
// starting point and published optimum; a constraint g(x) >= 0 of the book is
// an inequality row with bounds [0, inf). Rows are ordered equalities first.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "sailopt/core/nlp.hpp"

namespace hs {

// Sizes and types of the interface; by default unbounded variables and
// inequalities g(x) >= 0.
template <int kN, int kMe, int kMi>
struct Dims {
  static constexpr int kVars = kN, kEq = kMe, kIneq = kMi, kCons = kMe + kMi;
  using Vector = Eigen::Matrix<double, kN, 1>;
  using ConVector = Eigen::Matrix<double, kCons, 1>;
  using IneqVector = Eigen::Matrix<double, kMi, 1>;
  using Jacobian = Eigen::Matrix<double, kCons, kN>;
  using Hessian = Eigen::Matrix<double, kN, kN>;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  using EvalStatus = sailopt::EvalOk;
  EvalStatus last_eval_status() const { return EvalStatus::kOk; }

  // Sparsity for sparse solvers (host's Ipopt adapter): these problems are
  // small and dense, so every Jacobian entry and the whole lower triangle.
  static constexpr int kJacobianNonzeros = kCons * kN;
  static constexpr int kHessianNonzeros = kN * (kN + 1) / 2;
  static void jacobian_structure(int* rows, int* cols) {
    for (int r = 0, k = 0; r < kCons; ++r) {
      for (int c = 0; c < kN; ++c, ++k) rows[k] = r, cols[k] = c;
    }
  }
  static void hessian_structure(int* rows, int* cols) {
    for (int r = 0, k = 0; r < kN; ++r) {
      for (int c = 0; c <= r; ++c, ++k) rows[k] = r, cols[k] = c;
    }
  }

  void bounds(Vector& lower, Vector& upper) const {
    lower.setConstant(-kInf);
    upper.setConstant(kInf);
  }
  void inequality_bounds(IneqVector& lower, IneqVector& upper) const {
    lower.setZero();
    upper.setConstant(kInf);
  }
};

// HS 6: min (1 - x1)^2  s.t. 10 (x2 - x1^2) = 0.
struct Hs006 : Dims<2, 1, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 6.
  static constexpr double kOptimalObjective = 0.0;
  static constexpr std::array<double, 2> kOptimalX{1.0, 1.0};
  bool initial_guess(Vector& x) const {
    x << -1.2, 1.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = (1 - x[0]) * (1 - x[0]);
    c[0] = 10 * (x[1] - x[0] * x[0]);
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << -2 * (1 - x[0]), 0.0;
    j << -20 * x[0], 10.0;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector& y, Hessian& h) const {
    h << 2 * sigma - 20 * y[0], 0.0, 0.0, 0.0;
    return true;
  }
};

// HS 7: min ln(1 + x1^2) - x2  s.t. (1 + x1^2)^2 + x2^2 - 4 = 0.
struct Hs007 : Dims<2, 1, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 7 (-sqrt(3)).
  static constexpr double kOptimalObjective = -1.7320508075688772;
  static constexpr std::array<double, 2> kOptimalX{0.0, 1.7320508075688772};  // (0, sqrt(3))
  bool initial_guess(Vector& x) const {
    x << 2.0, 2.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    const double a = 1 + x[0] * x[0];
    f = std::log(a) - x[1];
    c[0] = a * a + x[1] * x[1] - 4;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    const double a = 1 + x[0] * x[0];
    g << 2 * x[0] / a, -1.0;
    j << 4 * x[0] * a, 2 * x[1];
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    const double s = x[0] * x[0], a = 1 + s;
    // d2/dx1^2 ln(1 + x1^2) = 2 (1 - x1^2) / (1 + x1^2)^2; d2/dx1^2 (1 + x1^2)^2 = 4 + 12 x1^2.
    h << sigma * 2 * (1 - s) / (a * a) + y[0] * (4 + 12 * s), 0.0, 0.0, 2 * y[0];
    return true;
  }
};

// HS 39: min -x1  s.t. x2 - x1^3 - x3^2 = 0, x1^2 - x2 - x4^2 = 0.
struct Hs039 : Dims<4, 2, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 39.
  static constexpr double kOptimalObjective = -1.0;
  static constexpr std::array<double, 4> kOptimalX{1.0, 1.0, 0.0, 0.0};
  bool initial_guess(Vector& x) const {
    x.setConstant(2.0);
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = -x[0];
    c << x[1] - x[0] * x[0] * x[0] - x[2] * x[2], x[0] * x[0] - x[1] - x[3] * x[3];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << -1.0, 0.0, 0.0, 0.0;
    j << -3 * x[0] * x[0], 1.0, -2 * x[2], 0.0,
         2 * x[0], -1.0, 0.0, -2 * x[3];
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double, const ConVector& y, Hessian& h) const {
    h.setZero();
    h(0, 0) = -6 * x[0] * y[0] + 2 * y[1];
    h(2, 2) = -2 * y[0];
    h(3, 3) = -2 * y[1];
    return true;
  }
};

// HS 40: min -x1 x2 x3 x4  s.t. x1^3 + x2^2 - 1 = 0, x1^2 x4 - x3 = 0, x4^2 - x2 = 0.
struct Hs040 : Dims<4, 3, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 40.
  static constexpr double kOptimalObjective = -0.25;
  // x* = (2^(-1/3), 2^(-1/2), 2^(-11/12), 2^(-1/4))
  static constexpr std::array<double, 4> kOptimalX{0.7937005259840998, 0.7071067811865476,
                                                   0.5297315471796477, 0.8408964152537145};
  bool initial_guess(Vector& x) const {
    x.setConstant(0.8);
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = -x[0] * x[1] * x[2] * x[3];
    c << x[0] * x[0] * x[0] + x[1] * x[1] - 1, x[0] * x[0] * x[3] - x[2], x[3] * x[3] - x[1];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << -x[1] * x[2] * x[3], -x[0] * x[2] * x[3], -x[0] * x[1] * x[3], -x[0] * x[1] * x[2];
    j << 3 * x[0] * x[0], 2 * x[1], 0.0, 0.0,
         2 * x[0] * x[3], 0.0, -1.0, x[0] * x[0],
         0.0, -1.0, 0.0, 2 * x[3];
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    // d2(-x1 x2 x3 x4)/dxi dxj = minus the product of the other two (i != j).
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 4; ++k) {
        double p = 1.0;
        for (int m = 0; m < 4; ++m) {
          if (m != i && m != k) p *= x[m];
        }
        h(i, k) = i == k ? 0.0 : -sigma * p;
      }
    }
    h(0, 0) += 6 * x[0] * y[0] + 2 * x[3] * y[1];
    h(1, 1) += 2 * y[0];
    h(0, 3) += 2 * x[0] * y[1];
    h(3, 0) += 2 * x[0] * y[1];
    h(3, 3) += 2 * y[2];
    return true;
  }
};

// HS 43 (Rosen-Suzuki): min x1^2 + x2^2 + 2 x3^2 + x4^2 - 5 x1 - 5 x2 - 21 x3 + 7 x4
// s.t. three quadratic inequalities.
struct Hs043 : Dims<4, 0, 3> {
  // Published optimum: Hock & Schittkowski 1981, problem 43.
  static constexpr double kOptimalObjective = -44.0;
  static constexpr std::array<double, 4> kOptimalX{0.0, 1.0, 2.0, -1.0};
  bool initial_guess(Vector& x) const {
    x.setZero();
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    const Vector s = x.cwiseAbs2();
    f = s[0] + s[1] + 2 * s[2] + s[3] - 5 * x[0] - 5 * x[1] - 21 * x[2] + 7 * x[3];
    c << 8 - s[0] - s[1] - s[2] - s[3] - x[0] + x[1] - x[2] + x[3],
        10 - s[0] - 2 * s[1] - s[2] - 2 * s[3] + x[0] + x[3],
        5 - 2 * s[0] - s[1] - s[2] - 2 * x[0] + x[1] + x[3];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 2 * x[0] - 5, 2 * x[1] - 5, 4 * x[2] - 21, 2 * x[3] + 7;
    j << -2 * x[0] - 1, -2 * x[1] + 1, -2 * x[2] - 1, -2 * x[3] + 1,
         -2 * x[0] + 1, -4 * x[1], -2 * x[2], -4 * x[3] + 1,
         -4 * x[0] - 2, -2 * x[1] + 1, -2 * x[2], 1.0;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector& y, Hessian& h) const {
    using V = Eigen::Vector4d;
    const V d = sigma * V(2, 2, 4, 2) - y[0] * V(2, 2, 2, 2) - y[1] * V(2, 4, 2, 4) -
                y[2] * V(4, 2, 2, 0);
    h = d.asDiagonal();
    return true;
  }
};

// HS 46: min (x1 - x2)^2 + (x3 - 1)^2 + (x4 - 1)^4 + (x5 - 1)^6
// s.t. x1^2 x4 + sin(x4 - x5) - 1 = 0, x2 + x3^4 x4^2 - 2 = 0.
// Degenerate: the objective is flat to fourth and sixth order at x*.
struct Hs046 : Dims<5, 2, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 46.
  static constexpr double kOptimalObjective = 0.0;
  static constexpr std::array<double, 5> kOptimalX{1.0, 1.0, 1.0, 1.0, 1.0};
  bool initial_guess(Vector& x) const {
    x << 0.5 * std::sqrt(2.0), 1.75, 0.5, 2.0, 2.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = std::pow(x[0] - x[1], 2) + std::pow(x[2] - 1, 2) + std::pow(x[3] - 1, 4) +
        std::pow(x[4] - 1, 6);
    c << x[0] * x[0] * x[3] + std::sin(x[3] - x[4]) - 1,
        x[1] + std::pow(x[2], 4) * x[3] * x[3] - 2;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 2 * (x[0] - x[1]), -2 * (x[0] - x[1]), 2 * (x[2] - 1), 4 * std::pow(x[3] - 1, 3),
        6 * std::pow(x[4] - 1, 5);
    const double cs = std::cos(x[3] - x[4]);
    j << 2 * x[0] * x[3], 0.0, 0.0, x[0] * x[0] + cs, -cs,
         0.0, 1.0, 4 * std::pow(x[2], 3) * x[3] * x[3], 2 * std::pow(x[2], 4) * x[3], 0.0;
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    h.setZero();
    h(0, 0) = 2 * sigma + 2 * x[3] * y[0];
    h(0, 1) = h(1, 0) = -2 * sigma;
    h(1, 1) = 2 * sigma;
    h(2, 2) = 2 * sigma + 12 * x[2] * x[2] * x[3] * x[3] * y[1];
    h(0, 3) = h(3, 0) = 2 * x[0] * y[0];
    const double sn = std::sin(x[3] - x[4]);
    h(3, 3) = 12 * sigma * std::pow(x[3] - 1, 2) - sn * y[0] + 2 * std::pow(x[2], 4) * y[1];
    h(2, 3) = h(3, 2) = 8 * std::pow(x[2], 3) * x[3] * y[1];
    h(3, 4) = h(4, 3) = sn * y[0];
    h(4, 4) = 30 * sigma * std::pow(x[4] - 1, 4) - sn * y[0];
    return true;
  }
};

// HS 71 (Ipopt's example): min x1 x4 (x1 + x2 + x3) + x3
// s.t. x1^2 + x2^2 + x3^2 + x4^2 - 40 = 0, x1 x2 x3 x4 - 25 >= 0, 1 <= x <= 5.
struct Hs071 : Dims<4, 1, 1> {
  // Published optimum: Hock & Schittkowski 1981, problem 71.
  static constexpr double kOptimalObjective = 17.0140173;
  static constexpr std::array<double, 4> kOptimalX{1.0, 4.7429994, 3.8211503, 1.3794082};
  void bounds(Vector& lower, Vector& upper) const {
    lower.setConstant(1.0);
    upper.setConstant(5.0);
  }
  bool initial_guess(Vector& x) const {
    x << 1.0, 5.0, 5.0, 1.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    c << x.squaredNorm() - 40, x.prod() - 25;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1, x[0] * (x[0] + x[1] + x[2]);
    j.row(0) = 2 * x.transpose();
    j.row(1) << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2];
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    const double d14 = 2 * x[0] + x[1] + x[2];
    h << 2 * x[3], x[3], x[3], d14,
         x[3], 0.0, 0.0, x[0],
         x[3], 0.0, 0.0, x[0],
         d14, x[0], x[0], 0.0;
    h *= sigma;
    h.diagonal().array() += 2 * y[0];
    // d2(x1 x2 x3 x4)/dxi dxj: the product of the other two (i != j).
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 4; ++k) {
        if (i == k) continue;
        double p = 1.0;
        for (int m = 0; m < 4; ++m) {
          if (m != i && m != k) p *= x[m];
        }
        h(i, k) += y[1] * p;
      }
    }
    return true;
  }
};

// HS 76: convex QP, min x1^2 + x2^2/2 + x3^2 + x4^2/2 - x1 x3 + x3 x4 - x1 - 3 x2 + x3 - x4
// s.t. three linear inequalities, x >= 0.
struct Hs076 : Dims<4, 0, 3> {
  // Published optimum: Hock & Schittkowski 1981, problem 76 (= -103/22).
  static constexpr double kOptimalObjective = -4.681818181;
  // x* = (3/11, 23/11, 0, 6/11); HS prints x3 = -0.26e-10.
  static constexpr std::array<double, 4> kOptimalX{0.2727273, 2.090909, 0.0, 0.5454545};
  void bounds(Vector& lower, Vector& upper) const {
    lower.setZero();
    upper.setConstant(kInf);
  }
  bool initial_guess(Vector& x) const {
    x.setConstant(0.5);
    return true;
  }
  static Hessian objective_hessian() {
    Hessian q;
    q << 2, 0, -1, 0,
         0, 1, 0, 0,
         -1, 0, 2, 1,
         0, 0, 1, 1;
    return q;
  }
  static Vector objective_linear() { return Vector(-1, -3, 1, -1); }
  static Jacobian constraint_matrix() {
    Jacobian a;
    a << -1, -2, -1, -1,
         -3, -1, -2, 1,
         0, 1, 4, 0;
    return a;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = 0.5 * x.dot(objective_hessian() * x) + objective_linear().dot(x);
    c = constraint_matrix() * x + ConVector(5, 4, -1.5);
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g = objective_hessian() * x + objective_linear();
    j = constraint_matrix();
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector&, Hessian& h) const {
    h = sigma * objective_hessian();
    return true;
  }
};

// HS 100: min (x1 - 10)^2 + 5 (x2 - 12)^2 + x3^4 + 3 (x4 - 11)^2 + 10 x5^6
//             + 7 x6^2 + x7^4 - 4 x6 x7 - 10 x6 - 8 x7
// s.t. four nonlinear inequalities.
struct Hs100 : Dims<7, 0, 4> {
  // Published optimum: Hock & Schittkowski 1981, problem 100.
  static constexpr double kOptimalObjective = 680.6300573;
  static constexpr std::array<double, 7> kOptimalX{2.330499, 1.951372, -0.4775414, 4.365726,
                                                   -0.6244870, 1.038131, 1.594227};
  bool initial_guess(Vector& x) const {
    x << 1, 2, 0, 4, 0, 1, 1;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = std::pow(x[0] - 10, 2) + 5 * std::pow(x[1] - 12, 2) + std::pow(x[2], 4) +
        3 * std::pow(x[3] - 11, 2) + 10 * std::pow(x[4], 6) + 7 * x[5] * x[5] + std::pow(x[6], 4) -
        4 * x[5] * x[6] - 10 * x[5] - 8 * x[6];
    c << 127 - 2 * x[0] * x[0] - 3 * std::pow(x[1], 4) - x[2] - 4 * x[3] * x[3] - 5 * x[4],
        282 - 7 * x[0] - 3 * x[1] - 10 * x[2] * x[2] - x[3] + x[4],
        196 - 23 * x[0] - x[1] * x[1] - 6 * x[5] * x[5] + 8 * x[6],
        -4 * x[0] * x[0] - x[1] * x[1] + 3 * x[0] * x[1] - 2 * x[2] * x[2] - 5 * x[5] + 11 * x[6];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 2 * (x[0] - 10), 10 * (x[1] - 12), 4 * std::pow(x[2], 3), 6 * (x[3] - 11),
        60 * std::pow(x[4], 5), 14 * x[5] - 4 * x[6] - 10, 4 * std::pow(x[6], 3) - 4 * x[5] - 8;
    j << -4 * x[0], -12 * std::pow(x[1], 3), -1, -8 * x[3], -5, 0, 0,
         -7, -3, -20 * x[2], -1, 1, 0, 0,
         -23, -2 * x[1], 0, 0, 0, -12 * x[5], 8,
         -8 * x[0] + 3 * x[1], 3 * x[0] - 2 * x[1], -4 * x[2], 0, 0, -5, 11;
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    h.setZero();
    h(0, 0) = 2 * sigma - 4 * y[0] - 8 * y[3];
    h(1, 1) = 10 * sigma - 36 * x[1] * x[1] * y[0] - 2 * y[2] - 2 * y[3];
    h(0, 1) = h(1, 0) = 3 * y[3];
    h(2, 2) = 12 * sigma * x[2] * x[2] - 20 * y[1] - 4 * y[3];
    h(3, 3) = 6 * sigma - 8 * y[0];
    h(4, 4) = 300 * sigma * std::pow(x[4], 4);
    h(5, 5) = 14 * sigma - 12 * y[2];
    h(5, 6) = h(6, 5) = -4 * sigma;
    h(6, 6) = 12 * sigma * x[6] * x[6];
    return true;
  }
};

// HS 14: min (x1 - 2)^2 + (x2 - 1)^2  s.t. x1 - 2 x2 + 1 = 0, 1 - x1^2/4 - x2^2 >= 0.
// Infeasible start: (2, 2) violates both rows.
struct Hs014 : Dims<2, 1, 1> {
  // Published optimum: Hock & Schittkowski 1981, problem 14: 9 - 2.875 sqrt(7).
  static constexpr double kOptimalObjective = 1.3934649806;
  bool initial_guess(Vector& x) const {
    x << 2.0, 2.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = (x[0] - 2) * (x[0] - 2) + (x[1] - 1) * (x[1] - 1);
    c << x[0] - 2 * x[1] + 1, 1 - 0.25 * x[0] * x[0] - x[1] * x[1];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 2 * (x[0] - 2), 2 * (x[1] - 1);
    j << 1, -2, -0.5 * x[0], -2 * x[1];
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector& y, Hessian& h) const {
    h << 2 * sigma - 0.5 * y[1], 0.0, 0.0, 2 * sigma - 2 * y[1];
    return true;
  }
};

// HS 18: min x1^2/100 + x2^2  s.t. x1 x2 - 25 >= 0, x1^2 + x2^2 - 25 >= 0,
// 2 <= x1 <= 50, 0 <= x2 <= 50. Infeasible start: (2, 2) violates both rows.
struct Hs018 : Dims<2, 0, 2> {
  // Published optimum: Hock & Schittkowski 1981, problem 18, at (sqrt(250), sqrt(2.5)).
  static constexpr double kOptimalObjective = 5.0;
  void bounds(Vector& lower, Vector& upper) const {
    lower << 2.0, 0.0;
    upper << 50.0, 50.0;
  }
  bool initial_guess(Vector& x) const {
    x << 2.0, 2.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = 0.01 * x[0] * x[0] + x[1] * x[1];
    c << x[0] * x[1] - 25, x.squaredNorm() - 25;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 0.02 * x[0], 2 * x[1];
    j << x[1], x[0], 2 * x[0], 2 * x[1];
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector& y, Hessian& h) const {
    h << 0.02 * sigma + 2 * y[1], y[0], y[0], 2 * sigma + 2 * y[1];
    return true;
  }
};

// HS 21: min x1^2/100 + x2^2 - 100  s.t. 10 x1 - x2 - 10 >= 0, 2 <= x1 <= 50,
// -50 <= x2 <= 50. The start (-1, -1) lies outside the bounds and violates the row.
struct Hs021 : Dims<2, 0, 1> {
  // Published optimum: Hock & Schittkowski 1981, problem 21, at (2, 0).
  static constexpr double kOptimalObjective = -99.96;
  void bounds(Vector& lower, Vector& upper) const {
    lower << 2.0, -50.0;
    upper << 50.0, 50.0;
  }
  bool initial_guess(Vector& x) const {
    x << -1.0, -1.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = 0.01 * x[0] * x[0] + x[1] * x[1] - 100;
    c << 10 * x[0] - x[1] - 10;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 0.02 * x[0], 2 * x[1];
    j << 10, -1;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector&, Hessian& h) const {
    h << 0.02 * sigma, 0.0, 0.0, 2 * sigma;
    return true;
  }
};

// HS 26: min (x1 - x2)^2 + (x2 - x3)^4  s.t. (1 + x2^2) x1 + x3^4 - 3 = 0.
// Degenerate: the Hessian of the Lagrangian is singular at x* = (1, 1, 1)
// (the quartic term is flat to third order), so convergence is not quadratic.
struct Hs026 : Dims<3, 1, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 26.
  static constexpr double kOptimalObjective = 0.0;
  bool initial_guess(Vector& x) const {
    x << -2.6, 2.0, 2.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = std::pow(x[0] - x[1], 2) + std::pow(x[1] - x[2], 4);
    c << (1 + x[1] * x[1]) * x[0] + std::pow(x[2], 4) - 3;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    const double a = 2 * (x[0] - x[1]), b = 4 * std::pow(x[1] - x[2], 3);
    g << a, -a + b, -b;
    j << 1 + x[1] * x[1], 2 * x[0] * x[1], 4 * std::pow(x[2], 3);
    return true;
  }
  bool lagrangian_hessian(const Vector& x, double sigma, const ConVector& y, Hessian& h) const {
    const double q = 12 * std::pow(x[1] - x[2], 2);
    h << 2, -2, 0,
         -2, 2 + q, -q,
         0, -q, q;
    h *= sigma;
    h(0, 1) += 2 * x[1] * y[0];
    h(1, 0) += 2 * x[1] * y[0];
    h(1, 1) += 2 * x[0] * y[0];
    h(2, 2) += 12 * x[2] * x[2] * y[0];
    return true;
  }
};

// HS 28: min (x1 + x2)^2 + (x2 + x3)^2  s.t. x1 + 2 x2 + 3 x3 - 1 = 0. The
// objective's Hessian is singular (rank 2), positive definite on the row's null space.
struct Hs028 : Dims<3, 1, 0> {
  // Published optimum: Hock & Schittkowski 1981, problem 28, at (0.5, -0.5, 0.5).
  static constexpr double kOptimalObjective = 0.0;
  bool initial_guess(Vector& x) const {
    x << -4.0, 1.0, 1.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = std::pow(x[0] + x[1], 2) + std::pow(x[1] + x[2], 2);
    c << x[0] + 2 * x[1] + 3 * x[2] - 1;
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << 2 * (x[0] + x[1]), 2 * (x[0] + 2 * x[1] + x[2]), 2 * (x[1] + x[2]);
    j << 1, 2, 3;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector&, Hessian& h) const {
    h << 2, 2, 0, 2, 4, 2, 0, 2, 2;
    h *= sigma;
    return true;
  }
};

// HS 35 (Beale): min 9 - 8 x1 - 6 x2 - 4 x3 + 2 x1^2 + 2 x2^2 + x3^2 + 2 x1 x2 + 2 x1 x3
// s.t. 3 - x1 - x2 - 2 x3 >= 0, x >= 0.
struct Hs035 : Dims<3, 0, 1> {
  // Published optimum: Hock & Schittkowski 1981, problem 35 (= 1/9), at (4/3, 7/9, 4/9).
  static constexpr double kOptimalObjective = 1.0 / 9.0;
  void bounds(Vector& lower, Vector& upper) const {
    lower.setZero();
    upper.setConstant(kInf);
  }
  bool initial_guess(Vector& x) const {
    x.setConstant(0.5);
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = 9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] * x[0] + 2 * x[1] * x[1] + x[2] * x[2] +
        2 * x[0] * x[1] + 2 * x[0] * x[2];
    c << 3 - x[0] - x[1] - 2 * x[2];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    g << -8 + 4 * x[0] + 2 * x[1] + 2 * x[2], -6 + 4 * x[1] + 2 * x[0], -4 + 2 * x[2] + 2 * x[0];
    j << -1, -1, -2;
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector&, Hessian& h) const {
    h << 4, 2, 2, 2, 4, 0, 2, 0, 2;
    h *= sigma;
    return true;
  }
};

// HS 65: min (x1 - x2)^2 + (x1 + x2 - 10)^2 / 9 + (x3 - 5)^2  s.t.
// 48 - x1^2 - x2^2 - x3^2 >= 0, -4.5 <= x1, x2 <= 4.5, -5 <= x3 <= 5. The
// start (-5, 5, 0) lies outside the bounds.
struct Hs065 : Dims<3, 0, 1> {
  // Published optimum: Hock & Schittkowski 1981, problem 65.
  static constexpr double kOptimalObjective = 0.9535288567;
  void bounds(Vector& lower, Vector& upper) const {
    lower << -4.5, -4.5, -5.0;
    upper << 4.5, 4.5, 5.0;
  }
  bool initial_guess(Vector& x) const {
    x << -5.0, 5.0, 0.0;
    return true;
  }
  bool evaluate(const Vector& x, double& f, ConVector& c) const {
    f = std::pow(x[0] - x[1], 2) + std::pow(x[0] + x[1] - 10, 2) / 9 + std::pow(x[2] - 5, 2);
    c << 48 - x.squaredNorm();
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Jacobian& j) const {
    const double a = 2 * (x[0] - x[1]), b = 2 * (x[0] + x[1] - 10) / 9;
    g << a + b, -a + b, 2 * (x[2] - 5);
    j = -2 * x.transpose();
    return true;
  }
  bool lagrangian_hessian(const Vector&, double sigma, const ConVector& y, Hessian& h) const {
    h << 2 + 2.0 / 9, -2 + 2.0 / 9, 0,
         -2 + 2.0 / 9, 2 + 2.0 / 9, 0,
         0, 0, 2;
    h *= sigma;
    h.diagonal().array() -= 2 * y[0];
    return true;
  }
};

}  // namespace hs
