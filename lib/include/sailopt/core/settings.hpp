// SPDX-License-Identifier: BSD-2-Clause
// Every tolerance, limit and default of sailopt's solvers, in one place.
//
// Precision. The solvers compute in one scalar type (double by default,
// float for a single-precision FPU), and every tolerance below is the
// double default carried to that type as a power of the machine epsilon:
//   tol(Scalar) = tol(double) * (eps(Scalar) / eps(double))^p,
// exactly tol(double) for double. p says how the tolerance follows rounding:
//   p = 1    a rounding test (a quantity that is zero in exact arithmetic,
//            compared with a multiple of eps times the data's scale);
//   p = 1/2  an accuracy the method reaches (a residual after refinement or
//            Newton steps, limited by eps times a condition number that the
//            double defaults allow up to ~1/sqrt(eps));
//   p = 0    a ratio with no rounding in it (step lengths, growth factors,
//            line-search constants).
// For float eps(float) / eps(double) = 2^29 ~ 5.4e8, so p = 1 multiplies by
// 5.4e8, p = 3/4 by 3.5e6 and p = 1/2 by 2.3e4. Each setting names its p.
// Every tolerance is relative to the data's scale where its comment says so
// (distances in x-space, terms of the sum it tests); the SQP's residuals
// are unscaled (sqp.hpp: the models are O(1..10) in every unit).
// The OCP layer's settings follow the same rule in the problem's scalar
// (ProblemScalar, ocp/problem.hpp), each naming its p: the controller's
// (BasicControllerSettings, ocp/controller.hpp) and the derivative check's
// (ocp/derivative_check.hpp).
#pragma once

#include <concepts>
#include <limits>
#include <type_traits>

namespace sailopt {

namespace detail {
// sqrt for constant expressions (Newton from above, x >= 0).
constexpr double constexpr_sqrt(double x) {
  double r = x > 1.0 ? x : 1.0;
  for (int i = 0; i < 200; ++i) {
    const double next = 0.5 * (r + x / r);
    if (next >= r) break;
    r = next;
  }
  return r;
}
}  // namespace detail

// tol_double * (eps(Scalar) / eps(double))^(quarters / 4): the header
// comment's carrying of a double default to Scalar. Both epsilons are powers
// of two, so the ratio is 2^k and the power 2^(k q / 4).
template <std::floating_point Scalar>
constexpr Scalar carried(double tol_double, int quarters) {
  int k = 0;  // eps(Scalar) / eps(double) = 2^k
  for (double e = std::numeric_limits<double>::epsilon(); e < double(std::numeric_limits<Scalar>::epsilon()); e *= 2)
    ++k;
  for (double e = double(std::numeric_limits<Scalar>::epsilon()); e < std::numeric_limits<double>::epsilon(); e *= 2)
    --k;
  const int m = k * quarters;  // the result is tol_double * 2^(m / 4)
  double factor = 1.0;
  for (int i = 0; i < (m >= 0 ? m : -m) / 4; ++i) factor *= 2.0;
  const double fourth_root_2 = detail::constexpr_sqrt(detail::constexpr_sqrt(2.0));
  for (int i = 0; i < (m >= 0 ? m : -m) % 4; ++i) factor *= fourth_root_2;
  return Scalar(m >= 0 ? tol_double * factor : tol_double / factor);
}

// Iteration limit used by the QP when QpSettings::max_iterations <= 0.
// The dual active-set method adds each constraint of the optimal working set
// once when nothing degenerates; every drop must be paid for by a later add, so
// a small multiple of the number of constraints (rows, both sides, bounds)
// covers degenerate problems while still bounding the run time:
// <8,3,0> -> 230, <20,4,7> -> 550, <26,4,10> -> 730.
constexpr int qp_auto_max_iterations(int n_vars, int n_eq, int n_ineq) {
  return 5 * (n_eq + 2 * n_ineq + 2 * n_vars) + 20;
}

// Dense Goldfarb-Idnani QP with proximal-point iterations for semidefinite H
// (qp.hpp). Distances below are violations divided by
// the constraint row's 2-norm, i.e. measured in x-space, so a row scaled by 1e6
// is judged the same as the unit row.
template <std::floating_point Scalar = double>
struct BasicQpSettings {
  // Working-set changes (adds + drops) after the equalities and the warm-start
  // constraints are in, before kIterationLimit. <= 0: qp_auto_max_iterations.
  int max_iterations = 0;
  // An inequality is violated when its distance exceeds
  // feasibility_tol * (1 + |x|_inf). 1e-12 is ~50x the rounding of a 26-term
  // dot product, so rounding never triggers a spurious add. p = 3/4 (float
  // 3.5e-6, ~2x the worst rounding of a 26-term float dot product, 1.6e-6):
  // a rounding test, kept below the SQP's feasibility_tol (p = 1/2), which
  // the QP's last step must meet.
  Scalar feasibility_tol = carried<Scalar>(1e-12, 3);
  // A multiplier direction r_j (or a warm-start multiplier u_j) counts as
  // positive (negative) only beyond this, relative to the largest term.
  // p = 3/4 as feasibility_tol (float 3.5e-6).
  Scalar multiplier_tol = carried<Scalar>(1e-12, 3);
  // A constraint normal n is linearly dependent on the working set when
  // |J2' n| <= dependency_tol * |J' n| (sine of the angle to the span, in the
  // H^-1 metric). Rounding in J is ~eps*sqrt(cond H) = 1e-12 at cond 1e8.
  // p = 3/4 (float 3.5e-4: float's eps*sqrt(cond H) is 1e-5 at cond 1e4,
  // which hessian_pivot_tol admits).
  Scalar dependency_tol = carried<Scalar>(1e-10, 3);
  // Cholesky pivot l_jj^2 <= hessian_pivot_tol * H_jj -> kNonConvex (the
  // method needs H positive definite). Each pivot H_jj - |l_j|^2 against its
  // own diagonal entry: the decision does not depend on the variables' units
  // (a diagonal scaling of H), and a pivot below ~j eps H_jj is lost in the
  // rounding of that difference; the diagonally scaled H's condition number
  // up to ~1/tol is accepted. p = 1 (float 5.4e-5: cond up to ~2e4, where
  // float's eps * cond still leaves ~3 digits).
  Scalar hessian_pivot_tol = carried<Scalar>(1e-13, 4);
  // Newton corrections on the final working set's KKT system (each kept only
  // if it reduces the residual): restore digits lost to the updates.
  int refinement_steps = 2;
  // After refinement, multipliers of weakly active constraints (true value
  // ~0) come out with rounding noise of either sign, up to ~cond * eps of the
  // largest u_j |n_j|: those are clamped to 0; more negative ones are dropped
  // from the working set and the method goes on. p = 1/2 (float 2.3e-4).
  Scalar refinement_sign_tol = carried<Scalar>(1e-8, 2);
  // The certificate of kOptimal (qp.hpp, certified): each KKT residual at the
  // returned point, relative to the magnitude of the terms it sums, at most
  // this. 1e-9 is ~1e6 x the rounding of those sums (n eps), and below any
  // accuracy a caller of an optimiser can use; worse points are not solutions.
  // The same relative gap verifies the Farkas combination of kInfeasible.
  // p = 1/2 (float 2.3e-5: ~8x float's n eps for n = 26 after refinement).
  Scalar certify_tol = carried<Scalar>(1e-9, 2);
  // H counts as positive semidefinite when pivoted Cholesky leaves a Schur
  // complement with no entry above semidefinite_tol * max|H_ij|. Rounding of
  // a rank-deficient H leaves ~n eps |H| = 1e-14 there; a negative eigenvalue
  // of more than ~1e-10 |H| (n x this at most) is kNonConvex. p = 3/4
  // (float 3.5e-4, ~100x float's n eps |H| = 3e-6).
  Scalar semidefinite_tol = carried<Scalar>(1e-10, 3);
  // eps of the proximal term eps/2 |x - x_k|^2 used when H is only
  // semidefinite: proximal_weight * max|H_ij| (|g|_inf for H = 0). cond(H + eps I)
  // <= 1/proximal_weight = 1e6 keeps the inner solves accurate to ~1e-10;
  // larger weights converge more slowly on singular directions of H.
  // p = 1/2 (float 2.3e-2: inner solves accurate to eps / weight = 5e-6,
  // below certify_tol; 1e-6 would leave float's inner solves ~0.1).
  Scalar proximal_weight = carried<Scalar>(1e-6, 2);
  // A proximal step d (|d|_inf = 1) is a verified ray of kUnbounded when
  // |H d| <= ray_tol |H|max, g'd < -ray_tol |g|_1, and each row'd with a
  // finite side in its direction is within ray_tol |row|_1 of zero. 1e-9
  // leaves ~1e6 x rounding, and the steps of an unbounded problem converge to
  // an exact ray geometrically. p = 1/2 as certify_tol (float 2.3e-5).
  Scalar ray_tol = carried<Scalar>(1e-9, 2);
  // true: H must be positive definite (Cholesky with hessian_pivot_tol), a
  // semidefinite H is kNonConvex as well, with no proximal iterations: for
  // callers that convexify H themselves and want a unique step (the SQP).
  // The factorisation comes before the input checks: a non-definite H is
  // kNonConvex (a non-finite one kNumericalFailure) whatever else is wrong.
  bool definite_only = false;
};
using QpSettings = BasicQpSettings<double>;

}  // namespace sailopt

namespace sailopt {

enum class HessianMode : unsigned char {
  kExact,  // exact Hessian of the Lagrangian (AD), regularised until each QP is convex
  kBfgs,   // Powell-damped BFGS (block-wise per shooting interval in the OCP)
};

// Dense SQP (sqp.hpp). Residuals are infinity norms, unscaled. Sqp::solve
// refuses settings outside the ranges noted here (check_settings below).
// The residual tolerances are the accuracy an SQP step reaches: p = 1/2
// (float: stationarity 2.3e-4, feasibility and complementarity 2.3e-5, ~20x
// float's rounding of the models' O(10) constraint values). Ratios of step
// lengths and weights have p = 0; the others name theirs.
template <std::floating_point Scalar = double>
struct BasicSqpSettings {
  int max_iterations = 100;            // >= 0
  HessianMode hessian = HessianMode::kExact;
  Scalar stationarity_tol = carried<Scalar>(1e-8, 2);     // |grad f + J'y + y_bound|inf, > 0
  Scalar feasibility_tol = carried<Scalar>(1e-9, 2);      // max constraint and bound violation, > 0
  Scalar complementarity_tol = carried<Scalar>(1e-9, 2);  // max |multiplier| * slack, > 0
  Scalar armijo = 1e-4;                // sufficient decrease of the l1 merit function, in (0, 0.5)
  Scalar backtrack = 0.5;              // step length reduction per rejected trial, in (0, 1)
  // Smaller step lengths end the line search, in (0, 1). p = 1/2 (float
  // 2.3e-6): a shorter step changes the merit function by less than its
  // rounding.
  Scalar min_step = carried<Scalar>(1e-10, 2);
  // Trial points per line search, a bound of its own whatever backtrack and
  // min_step say (0.5^40 ~ 1e-12 < min_step), in [1, 1000].
  int max_step_trials = 40;
  // Convexification of a QP Hessian that is not positive definite (sqp.hpp,
  // solve_qp): the first rho of rho |a'd - b|^2 and delta of delta I,
  // relative to (1 + |H|max) / (1 + max |a|^2) and to 1 + |H|max, > 0; the
  // growth per failed attempt, > 1; and the relative size beyond which it is
  // kQpFailure, >= regularisation_start. At most max_convexify_attempts
  // convexity tests (QP calls) per subproblem, in [1, 1000]. The start has
  // p = 1/2 (float 2.3e-4), the growth and the largest size p = 0.
  Scalar regularisation_start = carried<Scalar>(1e-8, 2);
  Scalar regularisation_growth = 10.0;
  Scalar regularisation_max = 1e4;
  int max_convexify_attempts = 60;
  // The convexity test of a regularised QP Hessian (sqp.hpp, solve_qp):
  // the QP's own Cholesky factorisation, every pivot above this times its
  // diagonal entry (or above qp.hessian_pivot_tol times it, if that is
  // larger), in (0, 1). 1e3 x QpSettings::hessian_pivot_tol: a diagonally
  // scaled cond(H) up to ~1e10 is accepted. p = 3/4 (float 3.5e-4, 6.5x
  // float's hessian_pivot_tol: cond up to ~3e3).
  Scalar convexity_pivot_tol = carried<Scalar>(1e-10, 3);
  // Restarts per solve (sqp.hpp): after a failed line search or QP, or
  // when a multiplier exceeds multiplier_max, the SQP starts again at its
  // current point with no multipliers, merit weights or regularisation
  // carried over. max_restarts in [0, 1000]; multiplier_max > 0, unscaled:
  // the paper's problems have multipliers below 1e4 at every optimum found,
  // so 1e10 is a runaway, not a sensitivity. p = -1/2 (float 4.3e5): the
  // merit's rounding w eps |c| grows with eps, so a smaller |y| is a runaway.
  int max_restarts = 10;
  Scalar multiplier_max = carried<Scalar>(1e10, -2);
  // A restart, too, after stall_steps accepted steps in a row shorter than
  // stall_step (a line search that cuts every step to a few percent makes no
  // progress a restart would not make faster). stall_steps in [0, 1000], 0:
  // never; stall_step in (0, 1].
  int stall_steps = 10;
  Scalar stall_step = 0.1;
  Scalar elastic_weight = 10.0;        // elastic QP: weight on xi, times the weighted plus the plain l1 violation, > 0
  // Before a local-infeasibility claim the elastic weight is raised 100-fold
  // up to this many times (to 1e8 x), in [0, 20].
  int elastic_raises = 4;
  // Elastic relaxation this close to 1: no linearised progress, in (0, 1];
  // the distance from 1 has p = 1/2 (float 1 - 2.3e-3).
  Scalar infeasible_xi = Scalar(1) - carried<Scalar>(1e-7, 2);
  bool second_order_correction = true;
  // The path from a far start (sqp.hpp, "Starts in the interior"). The
  // start is moved at least bound_push times each two-sided bound's width
  // (xu - xl) inside it, in [0, 0.5), 0: not moved (Ipopt's bound_frac,
  // default 0.01). The first step moves no variable with two-sided bounds
  // by more than step_limit times their width, in (0, 1], 1: no limit
  // (within its bounds no step moves further); each accepted step that the
  // limit cut widens it by step_limit_growth, in [1, 10] (1: a fixed
  // limit). Chosen by measurement on 200 seeded far starts
  // per set (docs/algorithms.md). Only a far cold start is moved (one whose first QP step the
  // limit would cut), never a warm start (non-zero multipliers); a caller
  // whose start is near a solution (the controller) sets bound_push 0 and
  // step_limit 1.
  Scalar bound_push = 0.25;
  Scalar step_limit = 0.2;
  Scalar step_limit_growth = 1.3;
  BasicQpSettings<Scalar> qp{};
};
using SqpSettings = BasicSqpSettings<double>;

// The setting (or other input) Sqp::solve refused with kInvalidInput.
enum class InputError : unsigned char {
  kNone,
  kMaxIterations, kHessian, kStationarityTol, kFeasibilityTol, kComplementarityTol, kArmijo,
  kBacktrack, kMinStep, kMaxStepTrials, kRegularisationStart, kRegularisationGrowth,
  kRegularisationMax, kMaxConvexifyAttempts, kConvexityPivotTol, kMaxRestarts, kMultiplierMax, kStallSteps, kStallStep, kElasticWeight, kElasticRaises, kInfeasibleXi,
  kBoundPush, kStepLimit, kStepLimitGrowth,
  kQpFeasibilityTol, kQpMultiplierTol, kQpDependencyTol, kQpHessianPivotTol, kQpRefinementSteps,
  kQpRefinementSignTol, kQpCertifyTol, kQpSemidefiniteTol, kQpProximalWeight, kQpRayTol,
  kProblemData,    // the problem's own check() refused its data (its status says why)
  kInitialGuess,   // x0 or the warm-start multipliers not finite
  kBounds,         // a lower bound above its upper bound, or NaN
};

constexpr const char* to_string(InputError e) {
  switch (e) {
    case InputError::kNone: return "none";
    case InputError::kMaxIterations: return "max_iterations";
    case InputError::kHessian: return "hessian";
    case InputError::kStationarityTol: return "stationarity_tol";
    case InputError::kFeasibilityTol: return "feasibility_tol";
    case InputError::kComplementarityTol: return "complementarity_tol";
    case InputError::kArmijo: return "armijo";
    case InputError::kBacktrack: return "backtrack";
    case InputError::kMinStep: return "min_step";
    case InputError::kMaxStepTrials: return "max_step_trials";
    case InputError::kRegularisationStart: return "regularisation_start";
    case InputError::kRegularisationGrowth: return "regularisation_growth";
    case InputError::kRegularisationMax: return "regularisation_max";
    case InputError::kMaxConvexifyAttempts: return "max_convexify_attempts";
    case InputError::kConvexityPivotTol: return "convexity_pivot_tol";
    case InputError::kMaxRestarts: return "max_restarts";
    case InputError::kMultiplierMax: return "multiplier_max";
    case InputError::kStallSteps: return "stall_steps";
    case InputError::kStallStep: return "stall_step";
    case InputError::kElasticRaises: return "elastic_raises";
    case InputError::kElasticWeight: return "elastic_weight";
    case InputError::kInfeasibleXi: return "infeasible_xi";
    case InputError::kBoundPush: return "bound_push";
    case InputError::kStepLimit: return "step_limit";
    case InputError::kStepLimitGrowth: return "step_limit_growth";
    case InputError::kQpFeasibilityTol: return "qp.feasibility_tol";
    case InputError::kQpMultiplierTol: return "qp.multiplier_tol";
    case InputError::kQpDependencyTol: return "qp.dependency_tol";
    case InputError::kQpHessianPivotTol: return "qp.hessian_pivot_tol";
    case InputError::kQpRefinementSteps: return "qp.refinement_steps";
    case InputError::kQpRefinementSignTol: return "qp.refinement_sign_tol";
    case InputError::kQpCertifyTol: return "qp.certify_tol";
    case InputError::kQpSemidefiniteTol: return "qp.semidefinite_tol";
    case InputError::kQpProximalWeight: return "qp.proximal_weight";
    case InputError::kQpRayTol: return "qp.ray_tol";
    case InputError::kProblemData: return "problem_data";
    case InputError::kInitialGuess: return "initial_guess";
    case InputError::kBounds: return "bounds";
  }
  return "unknown";
}

namespace detail {
// lo < v < hi (open) or lo <= v <= hi (closed), false for NaN.
template <class S>
constexpr bool in_open(S v, std::type_identity_t<S> lo, std::type_identity_t<S> hi) { return v > lo && v < hi; }
template <class S>
constexpr bool in_closed(S v, std::type_identity_t<S> lo, std::type_identity_t<S> hi) { return v >= lo && v <= hi; }
}  // namespace detail

// The first QP setting out of its range, or kNone: every tolerance in
// (0, 1) (NaN fails), at most 100 refinement steps; max_iterations takes
// every value (<= 0: automatic).
template <class Scalar>
constexpr InputError check_settings(const BasicQpSettings<Scalar>& q) {
  using detail::in_open;
  if (!in_open(q.feasibility_tol, 0.0, 1.0)) return InputError::kQpFeasibilityTol;
  if (!in_open(q.multiplier_tol, 0.0, 1.0)) return InputError::kQpMultiplierTol;
  if (!in_open(q.dependency_tol, 0.0, 1.0)) return InputError::kQpDependencyTol;
  if (!in_open(q.hessian_pivot_tol, 0.0, 1.0)) return InputError::kQpHessianPivotTol;
  if (!(q.refinement_steps >= 0 && q.refinement_steps <= 100)) return InputError::kQpRefinementSteps;
  if (!in_open(q.refinement_sign_tol, 0.0, 1.0)) return InputError::kQpRefinementSignTol;
  if (!in_open(q.certify_tol, 0.0, 1.0)) return InputError::kQpCertifyTol;
  if (!in_open(q.semidefinite_tol, 0.0, 1.0)) return InputError::kQpSemidefiniteTol;
  if (!in_open(q.proximal_weight, 0.0, 1.0)) return InputError::kQpProximalWeight;
  if (!in_open(q.ray_tol, 0.0, 1.0)) return InputError::kQpRayTol;
  return InputError::kNone;
}
// QpSolver::solve's test (else kInvalidSettings): the same one, so that the
// QP never refuses settings the SQP accepted.
template <class Scalar>
constexpr bool qp_settings_valid(const BasicQpSettings<Scalar>& s) { return check_settings(s) == InputError::kNone; }

template <class Scalar>
constexpr InputError check_settings(const BasicSqpSettings<Scalar>& s) {
  using detail::in_closed, detail::in_open;
  constexpr Scalar kHuge = std::numeric_limits<Scalar>::max();
  if (s.max_iterations < 0) return InputError::kMaxIterations;
  if (s.hessian != HessianMode::kExact && s.hessian != HessianMode::kBfgs) return InputError::kHessian;
  if (!in_open(s.stationarity_tol, 0.0, kHuge)) return InputError::kStationarityTol;
  if (!in_open(s.feasibility_tol, 0.0, kHuge)) return InputError::kFeasibilityTol;
  if (!in_open(s.complementarity_tol, 0.0, kHuge)) return InputError::kComplementarityTol;
  if (!in_open(s.armijo, 0.0, 0.5)) return InputError::kArmijo;
  if (!in_open(s.backtrack, 0.0, 1.0)) return InputError::kBacktrack;
  if (!in_open(s.min_step, 0.0, 1.0)) return InputError::kMinStep;
  if (!(s.max_step_trials >= 1 && s.max_step_trials <= 1000)) return InputError::kMaxStepTrials;
  if (!in_open(s.regularisation_start, 0.0, kHuge)) return InputError::kRegularisationStart;
  if (!in_open(s.regularisation_growth, 1.0, kHuge)) return InputError::kRegularisationGrowth;
  if (!in_closed(s.regularisation_max, s.regularisation_start, kHuge)) return InputError::kRegularisationMax;
  if (!(s.max_convexify_attempts >= 1 && s.max_convexify_attempts <= 1000)) return InputError::kMaxConvexifyAttempts;
  if (!in_open(s.convexity_pivot_tol, 0.0, 1.0)) return InputError::kConvexityPivotTol;
  if (!(s.max_restarts >= 0 && s.max_restarts <= 1000)) return InputError::kMaxRestarts;
  if (!in_open(s.multiplier_max, 0.0, kHuge)) return InputError::kMultiplierMax;
  if (!(s.stall_steps >= 0 && s.stall_steps <= 1000)) return InputError::kStallSteps;
  if (!(s.stall_step > 0.0 && s.stall_step <= 1.0)) return InputError::kStallStep;
  if (!in_open(s.elastic_weight, 0.0, kHuge)) return InputError::kElasticWeight;
  if (!(s.elastic_raises >= 0 && s.elastic_raises <= 20)) return InputError::kElasticRaises;
  if (!(s.infeasible_xi > 0.0 && s.infeasible_xi <= 1.0)) return InputError::kInfeasibleXi;
  if (!(s.bound_push >= 0.0 && s.bound_push < 0.5)) return InputError::kBoundPush;
  if (!(s.step_limit > 0.0 && s.step_limit <= 1.0)) return InputError::kStepLimit;
  if (!in_closed(s.step_limit_growth, 1.0, 10.0)) return InputError::kStepLimitGrowth;
  return check_settings(s.qp);
}

}  // namespace sailopt
