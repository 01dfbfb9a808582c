// SPDX-License-Identifier: BSD-2-Clause
// NLopt's SLSQP (Kraft's sequential least-squares QP, NLopt 2.7, algorithm
// NLOPT_LD_SLSQP) on any dense NLP of lib's nlp.hpp interface: the same
// function values and the same exact first derivatives the SQP and Ipopt
// use. SLSQP builds its own BFGS Hessian, so it takes no second derivatives.
//
// NLopt's form: min f(x) s.t. h(x) = 0, fc(x) <= 0, lb <= x <= ub. The
// equality rows are h; each finite side of an inequality row becomes one fc
// row (cl - c <= 0, c - cu <= 0); infinite bounds are passed as +-HUGE_VAL.
//
// NLopt returns no multipliers. So that its result is checked by the same
// KKT function as the other solvers (kkt.hpp), least_squares_multipliers()
// estimates them at NLopt's x from the active set; the stationarity reported
// is the residual of that estimate.
#pragma once

#include <nlopt.h>

#include <Eigen/Core>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "kkt.hpp"

namespace sailopt {

// Stopping tolerances of SLSQP (NLopt's defaults are "none": a user must
// set some), measured on the paper's problems from their guesses:
// - ftol_rel 1e-12, xtol_rel 1e-10: SLSQP stops when a step changes f or x
//   by less than these. Close-hauled and tack10 then reach the SQP's and
//   Ipopt's objective to 12 digits (-4.643212952535, -13.035677864751);
//   tighter (1e-14 / 1e-12, or 0) changes no digit, only adds iterations.
//   Tack7 goes to another local optimum (vmg 4.1346) at every setting tried.
// - constraint_tol 1e-10: NLopt returns its best iterate that is feasible to
//   this per row, so it decides the point returned. SLSQP's last iterates
//   violate active constraints by ~1e-9 (tack10) to ~1e-7 (HS 100): with
//   1e-6 the point returned has stationarity 4e-3 on tack10, with 1e-10
//   6e-7 at feasibility 5e-12, as feasible as the other solvers' results.
struct NloptOptions {
  double ftol_rel = 1e-12;
  double xtol_rel = 1e-10;
  double constraint_tol = 1e-10;
  int max_evaluations = 20000;  // objective evaluations
  // A bound or inequality within this (times 1 + |bound|) of its bound is
  // active in the multiplier estimate: above the 1e-10 feasibility SLSQP
  // ends with, far below the distance of any inactive bound at the optima.
  double active_tol = 1e-7;
};

template <class Nlp>
struct NloptOutcome {
  bool success = false;  // NLopt's SUCCESS, FTOL_REACHED or XTOL_REACHED
  std::string status;    // nlopt_result_to_string, or "evaluation_failure"
  int iterations = 0;    // gradient evaluations: one per SLSQP major iteration
  int function_evaluations = 0;
  int derivative_evaluations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  typename Nlp::Vector x;        // NLopt's returned point (its best feasible iterate)
  typename Nlp::ConVector y;     // least-squares estimates at x (see above)
  typename Nlp::Vector y_bound;
  NlpKkt kkt;                    // kkt_residuals at x, y, y_bound
  double solve_time_us = 0.0;    // wall clock of nlopt_optimize
};

// Multipliers at x that minimise |grad f + J_A'y_A + y_bound_A| over the
// active set A: every equality, and the inequality rows and bounds within
// options.active_tol of a bound. A multiplier of the wrong sign for its side
// (nlp.hpp: y <= 0 lower, y >= 0 upper) is dropped from A and the estimate
// repeated, so the result satisfies dual feasibility by construction.
// Returns false if the NLP cannot be evaluated at x.
template <class Nlp>
bool least_squares_multipliers(Nlp& nlp, const typename Nlp::Vector& x, double active_tol,
                               typename Nlp::ConVector& y, typename Nlp::Vector& y_bound);

namespace detail {

// A problem in NLopt's form, without templates (nlopt_solver.cpp runs it).
struct NloptProblem {
  int n = 0;
  std::vector<double> lower, upper, x;
  nlopt_func objective = nullptr;
  int equalities = 0;
  nlopt_mfunc equality = nullptr;
  int inequalities = 0;
  nlopt_mfunc inequality = nullptr;
  void* data = nullptr;      // the callbacks' context
  void** opt_slot = nullptr;  // where run_slsqp puts the nlopt_opt while it runs
};
struct NloptRun {
  int result;  // nlopt_result
  double objective, time_us;
};
NloptRun run_slsqp(NloptProblem& problem, const NloptOptions& options);
// Called from a callback when the NLP cannot be evaluated: stops NLopt.
void stop_slsqp(void* opt);
std::string nlopt_status_name(int result);
bool nlopt_converged(int result);

// The NLP's values at the last point asked for, shared by NLopt's callbacks.
template <class Nlp>
struct NloptContext {
  struct Side {
    int row;      // inequality row of c (kEq + i)
    double sign;  // +1: c - bound <= 0, -1: bound - c <= 0
    double bound;
  };
  explicit NloptContext(Nlp& problem) : nlp(problem) {}
  Nlp& nlp;
  std::vector<Side> sides;
  void* opt = nullptr;  // the nlopt_opt, for stop_slsqp
  bool failed = false;
  int function_evaluations = 0, derivative_evaluations = 0;
  typename Nlp::Vector x_values, x_derivatives, grad;
  bool have_values = false, have_derivatives = false;
  double f = 0.0;
  typename Nlp::ConVector c;
  typename Nlp::Jacobian jac;

  bool values(const double* x) {
    const Eigen::Map<const typename Nlp::Vector> xv(x);
    if (have_values && xv == x_values) return true;
    x_values = xv;
    ++function_evaluations;
    have_values = nlp.evaluate(x_values, f, c) && std::isfinite(f) && c.allFinite();
    return fail_unless(have_values);
  }
  bool derivatives(const double* x) {
    const Eigen::Map<const typename Nlp::Vector> xv(x);
    if (have_derivatives && xv == x_derivatives) return true;
    x_derivatives = xv;
    ++derivative_evaluations;
    have_derivatives = nlp.gradients(x_derivatives, grad, jac) && grad.allFinite() && jac.allFinite();
    return fail_unless(have_derivatives);
  }
  bool fail_unless(bool ok) {
    if (!ok && !failed) {
      failed = true;
      stop_slsqp(opt);
    }
    return ok;
  }
};

template <class Nlp>
double nlopt_objective(unsigned, const double* x, double* grad, void* data) {
  auto& ctx = *static_cast<NloptContext<Nlp>*>(data);
  if (!ctx.values(x)) return std::numeric_limits<double>::quiet_NaN();
  if (grad != nullptr) {
    if (!ctx.derivatives(x)) return std::numeric_limits<double>::quiet_NaN();
    Eigen::Map<typename Nlp::Vector>{grad} = ctx.grad;
  }
  return ctx.f;
}

// grad: m x n, row-major (NLopt's layout).
template <class Nlp>
void nlopt_equalities(unsigned, double* result, unsigned, const double* x, double* grad,
                      void* data) {
  auto& ctx = *static_cast<NloptContext<Nlp>*>(data);
  if (!ctx.values(x) || (grad != nullptr && !ctx.derivatives(x))) return;
  for (int i = 0; i < Nlp::kEq; ++i) {
    result[i] = ctx.c[i];
    if (grad != nullptr) {
      for (int j = 0; j < Nlp::kVars; ++j) grad[i * Nlp::kVars + j] = ctx.jac(i, j);
    }
  }
}

template <class Nlp>
void nlopt_inequalities(unsigned, double* result, unsigned, const double* x, double* grad,
                        void* data) {
  auto& ctx = *static_cast<NloptContext<Nlp>*>(data);
  if (!ctx.values(x) || (grad != nullptr && !ctx.derivatives(x))) return;
  for (std::size_t k = 0; k < ctx.sides.size(); ++k) {
    const auto& s = ctx.sides[k];
    result[k] = s.sign * (ctx.c[s.row] - s.bound);
    if (grad != nullptr) {
      for (int j = 0; j < Nlp::kVars; ++j) grad[k * Nlp::kVars + j] = s.sign * ctx.jac(s.row, j);
    }
  }
}

template <class Nlp>
NloptProblem nlopt_problem(NloptContext<Nlp>& ctx, const typename Nlp::Vector& x0) {
  NloptProblem p;
  p.n = Nlp::kVars;
  typename Nlp::Vector xl, xu;
  ctx.nlp.bounds(xl, xu);
  p.lower.assign(xl.data(), xl.data() + Nlp::kVars);
  p.upper.assign(xu.data(), xu.data() + Nlp::kVars);
  p.x.assign(x0.data(), x0.data() + Nlp::kVars);
  typename Nlp::IneqVector cl, cu;
  ctx.nlp.inequality_bounds(cl, cu);
  for (int i = 0; i < Nlp::kIneq; ++i) {
    if (std::isfinite(cl[i])) ctx.sides.push_back({Nlp::kEq + i, -1.0, cl[i]});
    if (std::isfinite(cu[i])) ctx.sides.push_back({Nlp::kEq + i, 1.0, cu[i]});
  }
  p.objective = &nlopt_objective<Nlp>;
  p.equalities = Nlp::kEq;
  p.equality = &nlopt_equalities<Nlp>;
  p.inequalities = static_cast<int>(ctx.sides.size());
  p.inequality = &nlopt_inequalities<Nlp>;
  p.data = &ctx;
  p.opt_slot = &ctx.opt;
  return p;
}

}  // namespace detail

template <class Nlp>
NloptOutcome<Nlp> solve_with_nlopt(Nlp& nlp, const typename Nlp::Vector& x0,
                                   const NloptOptions& options = {}) {
  detail::NloptContext<Nlp> ctx(nlp);
  detail::NloptProblem problem = detail::nlopt_problem(ctx, x0);
  const detail::NloptRun run = detail::run_slsqp(problem, options);
  NloptOutcome<Nlp> out;
  out.status = ctx.failed ? "evaluation_failure" : detail::nlopt_status_name(run.result);
  out.success = !ctx.failed && detail::nlopt_converged(run.result);
  out.iterations = ctx.derivative_evaluations;
  out.function_evaluations = ctx.function_evaluations;
  out.derivative_evaluations = ctx.derivative_evaluations;
  out.objective = run.objective;
  out.solve_time_us = run.time_us;
  out.x = Eigen::Map<const typename Nlp::Vector>(problem.x.data());
  out.y.setZero();
  out.y_bound.setZero();
  if (least_squares_multipliers(nlp, out.x, options.active_tol, out.y, out.y_bound)) {
    out.kkt = kkt_residuals(nlp, out.x, out.y, out.y_bound);
  }
  return out;
}

template <class Nlp>
bool least_squares_multipliers(Nlp& nlp, const typename Nlp::Vector& x, double active_tol,
                               typename Nlp::ConVector& y, typename Nlp::Vector& y_bound) {
  double f;
  typename Nlp::ConVector c;
  typename Nlp::Vector grad, xl, xu;
  typename Nlp::Jacobian jac;
  if (!nlp.evaluate(x, f, c) || !nlp.gradients(x, grad, jac)) return false;
  nlp.bounds(xl, xu);
  typename Nlp::IneqVector cl, cu;
  nlp.inequality_bounds(cl, cu);
  // Candidate k: a constraint row (k < kCons) or the bound of variable
  // k - kCons; side -1 lower, +1 upper, 0 equality.
  struct Active {
    int k;
    int side;
  };
  std::vector<Active> active;
  const auto near = [active_tol](double v, double b) {
    return std::isfinite(b) && std::abs(v - b) <= active_tol * (1.0 + std::abs(b));
  };
  for (int i = 0; i < Nlp::kEq; ++i) active.push_back({i, 0});
  for (int i = 0; i < Nlp::kIneq; ++i) {
    const double v = c[Nlp::kEq + i];
    if (near(v, cl[i]) || near(v, cu[i])) active.push_back({Nlp::kEq + i, near(v, cl[i]) ? -1 : 1});
  }
  for (int j = 0; j < Nlp::kVars; ++j) {
    if (near(x[j], xl[j]) || near(x[j], xu[j])) active.push_back({Nlp::kCons + j, near(x[j], xl[j]) ? -1 : 1});
  }
  for (;;) {
    Eigen::MatrixXd a(Nlp::kVars, static_cast<Eigen::Index>(active.size()));
    for (std::size_t m = 0; m < active.size(); ++m) {
      const int k = active[m].k;
      a.col(m) = k < Nlp::kCons ? Eigen::VectorXd(jac.row(k).transpose())
                                : Eigen::VectorXd::Unit(Nlp::kVars, k - Nlp::kCons);
    }
    const Eigen::VectorXd lambda = active.empty() ? Eigen::VectorXd()
                                   : Eigen::VectorXd(a.completeOrthogonalDecomposition().solve(-Eigen::VectorXd(grad)));
    // The most wrongly signed multiplier, if any, leaves the active set.
    int worst = -1;
    double worst_value = 0.0;
    for (std::size_t m = 0; m < active.size(); ++m) {
      const double wrong = -active[m].side * lambda[m];  // > 0: wrong sign
      if (active[m].side != 0 && wrong > worst_value) worst = static_cast<int>(m), worst_value = wrong;
    }
    if (worst >= 0) {
      active[worst] = active.back();  // order does not matter
      active.pop_back();
      continue;
    }
    y.setZero();
    y_bound.setZero();
    for (std::size_t m = 0; m < active.size(); ++m) {
      const int k = active[m].k;
      (k < Nlp::kCons ? y[k] : y_bound[k - Nlp::kCons]) = lambda[m];
    }
    return true;
  }
}

}  // namespace sailopt
