// SPDX-License-Identifier: BSD-2-Clause
// Benchmark of the dense QP (lib/include/sailopt/core/qp.hpp) on random
// problems of the sizes the SQP uses: median solve time and iterations, cold
// and warm-started, for each kind of H the QP solves. No pass/fail; the last
// column counts results that were not `optimal` (expected: 0).
//
// Problems are built from chosen KKT data (x*, an active set, multipliers),
// H = Q diag(lambda) Q' with
//   definite      lambda from 1 down to 1e-4 (cond 1e4), a third of the
//                 rows and bounds active: Goldfarb-Idnani alone;
//   semidefinite  the same with the last n/2 eigenvalues 0: rank n/2, which
//                 generically leaves the reduced Hessian on the active set's
//                 null space definite, so x* is unique; proximal iterations;
//   LP            H = 0, n - me rows and bounds active (a vertex) with
//                 nonzero multipliers, so x* is the unique optimum.
// "warm" solves a perturbed copy (g, b, row bounds moved by ~1e-3, as
// between SQP iterations) from the working set of the unperturbed optimum;
// "cold" solves the same perturbed copy from scratch. Each size and kind
// runs in double and in float (the same problems rounded to float, the
// float defaults of settings.hpp): the scalar column.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "sailopt/core/qp.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Curvature { kDefinite, kSemidefinite, kLinear };

const char* name(Curvature c) {
  switch (c) {
    case Curvature::kDefinite: return "definite";
    case Curvature::kSemidefinite: return "semidefinite";
    case Curvature::kLinear: return "LP";
  }
  return "";
}

// Eigenvalues of H for each kind (see the header).
Eigen::VectorXd eigenvalues(int n, Curvature c) {
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(n);
  if (c == Curvature::kLinear) return lambda;
  for (int i = 0; i < n; ++i) lambda[i] = std::pow(1e4, -double(i) / std::max(1, n - 1));
  if (c == Curvature::kSemidefinite) lambda.tail(n / 2).setZero();
  return lambda;
}

template <int kVars, int kEq, int kIneq>
void make_problem(std::mt19937& rng, Curvature curvature, sailopt::QpProblem<kVars, kEq, kIneq>& qp) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = kVars;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  Eigen::MatrixXd Q = M;  // random orthogonal: Gram-Schmidt, twice for orthogonality to eps
  for (int j = 0; j < n; ++j) {
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < j; ++k) Q.col(j) -= Q.col(k).dot(Q.col(j)) * Q.col(k);
    Q.col(j).normalize();
  }
  const Eigen::MatrixXd H = Q * eigenvalues(n, curvature).asDiagonal() * Q.transpose();
  qp.H = 0.5 * (H + H.transpose());
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = 2 * unit(rng) - 1;
  Eigen::MatrixXd A(kEq, n), C(kIneq, n);
  for (int i = 0; i < kEq; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = normal(rng);
  for (int i = 0; i < kIneq; ++i)
    for (int j = 0; j < n; ++j) C(i, j) = normal(rng);
  Eigen::VectorXd ye(kEq), yi = Eigen::VectorXd::Zero(kIneq), yb = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < kEq; ++i) ye[i] = normal(rng);
  // About a third of the rows and bounds active (at most n - kEq in all), or
  // a vertex for an LP.
  std::vector<int> order(static_cast<std::size_t>(kIneq + n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int n_active = curvature == Curvature::kLinear ? n - kEq : std::min(n - kEq, (kIneq + n) / 3);
  std::vector<char> active(order.size(), 0);
  for (int k = 0; k < n_active; ++k) active[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 1;
  const Eigen::VectorXd cx = C * x;
  auto sides = [&](int c, double v, double& lo, double& up, double& y) {
    if (!active[static_cast<std::size_t>(c)]) {
      lo = unit(rng) < 0.3 ? -kInf : v - 0.1 - unit(rng);
      up = unit(rng) < 0.3 ? kInf : v + 0.1 + unit(rng);
      return;
    }
    const double mag = 0.1 + unit(rng);
    if (unit(rng) < 0.5) {
      lo = v, up = v + 0.1 + unit(rng), y = -mag;
    } else {
      up = v, lo = v - 0.1 - unit(rng), y = mag;
    }
  };
  for (int i = 0; i < kIneq; ++i) sides(i, cx[i], qp.cl[i], qp.cu[i], yi[i]);
  for (int i = 0; i < n; ++i) sides(kIneq + i, x[i], qp.xl[i], qp.xu[i], yb[i]);
  qp.A = A;
  qp.C = C;
  qp.b = A * x;
  qp.g = -(H * x + A.transpose() * ye + C.transpose() * yi + yb);
}

template <int kVars, int kEq, int kIneq>
void perturb(std::mt19937& rng, sailopt::QpProblem<kVars, kEq, kIneq>& qp) {
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (int i = 0; i < kVars; ++i) qp.g[i] += normal(rng);
  for (int i = 0; i < kEq; ++i) qp.b[i] += normal(rng);
  for (int i = 0; i < kIneq; ++i) {
    const double s = normal(rng);
    qp.cl[i] += s;
    qp.cu[i] += s;
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

template <int kVars, int kEq, int kIneq, class Scalar>
void bench(Curvature curvature, int problems, int repeats) {
  using Solver = sailopt::QpSolver<kVars, kEq, kIneq, sailopt::NoProbe, sailopt::QpHessian::kSemidefinite, Scalar>;
  static Solver solver;
  static sailopt::QpProblem<kVars, kEq, kIneq> made, perturbed;
  static sailopt::QpProblem<kVars, kEq, kIneq, Scalar> base, qp;
  std::mt19937 rng(12345u + unsigned(kVars));
  std::vector<double> t_cold, t_warm, it_cold, it_warm;
  int failures = 0;
  for (int p = 0; p < problems; ++p) {
    make_problem(rng, curvature, made);
    sailopt::convert_problem(made, base);
    const auto& r0 = solver.solve(base);
    if (r0.status != sailopt::QpStatus::kOptimal) ++failures;
    const sailopt::QpWorkingSet<kVars, kIneq> ws = r0.working_set;
    perturbed = made;
    perturb(rng, perturbed);
    sailopt::convert_problem(perturbed, qp);
    std::vector<double> tc, tw;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      const auto& rc = solver.solve(qp);
      auto t1 = std::chrono::steady_clock::now();
      tc.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (r == 0) {
        it_cold.push_back(rc.iterations);
        if (rc.status != sailopt::QpStatus::kOptimal) ++failures;
      }
      t0 = std::chrono::steady_clock::now();
      const auto& rw = solver.solve(qp, {}, &ws);
      t1 = std::chrono::steady_clock::now();
      tw.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (r == 0) {
        it_warm.push_back(rw.iterations);
        if (rw.status != sailopt::QpStatus::kOptimal) ++failures;
      }
    }
    t_cold.push_back(median(tc));
    t_warm.push_back(median(tw));
  }
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
  std::printf("| <%2d,%d,%2d> | %-12s | %-6s | %8.2f | %6.1f | %8.2f | %6.1f | %7zu | %d |\n", kVars, kEq, kIneq,
              name(curvature), sizeof(Scalar) == sizeof(float) ? "float" : "double", median(t_cold), mean(it_cold),
              median(t_warm), mean(it_warm), sizeof(Solver), failures);
}

}  // namespace

int main() {
  const int problems = 50, repeats = 200;
  std::printf("QP benchmark: %d random problems per size and kind of H, median over %d repeats each, then over problems\n",
              problems, repeats);
  std::printf("| size       | H            | scalar | cold us  | iters  | warm us  | iters  | sizeof  | non-optimal |\n");
  std::printf("|------------|--------------|--------|----------|--------|----------|--------|---------|-------------|\n");
  for (const Curvature c : {Curvature::kDefinite, Curvature::kSemidefinite, Curvature::kLinear}) {
    bench<8, 3, 0, double>(c, problems, repeats);
    bench<8, 3, 0, float>(c, problems, repeats);
    bench<20, 4, 7, double>(c, problems, repeats);
    bench<20, 4, 7, float>(c, problems, repeats);
    bench<26, 4, 10, double>(c, problems, repeats);
    bench<26, 4, 10, float>(c, problems, repeats);
  }
  return 0;
}
