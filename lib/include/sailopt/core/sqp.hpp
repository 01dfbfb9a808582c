// SPDX-License-Identifier: BSD-2-Clause
// A dense SQP for small NLPs with compile-time sizes (nlp.hpp).
//
// Each iteration solves a convex QP subproblem built by a Subproblem type
// (DenseSubproblem for any dense NLP, CondensedSubproblem for the shooting
// OCPs), then takes a backtracking line search on the l1 merit function
// f + sum_i w_i |violation_i| with Powell's per-constraint weights, with a
// second-order correction when a full step is rejected (Maratos effect).
// An infeasible linearisation falls back to the elastic QP (every linearised
// constraint relaxed by 1 - xi, xi penalised); when even that cannot reduce
// the violation the point is reported locally infeasible. Bounds hold at
// every iterate.
//
// Convexification (solve_qp). The exact Hessian of the Lagrangian is
// indefinite away from a minimum. The QP's own Cholesky factorisation of
// its Hessian is the test (definite_only, its pivots above
// convexity_pivot_tol times their diagonal entries: kNonConvex before
// any working-set work; a QP that then fails numerically counts as failing
// it too); while it fails, the Hessian is augmented by
// rho/2 |a'd - b|^2 over the equality rows and the rows and bounds the last
// QP ended active on (Finsler: positive definite for large rho where H is
// so on their null space, and the QP's solution unchanged where that
// prediction holds), then by delta/2 |d|^2, each growing by
// regularisation_growth from a tenth of the last QP's value. A failed test
// costs one (partial) factorisation (the QP's first step, before its input
// checks), not a QP solve, and the factor that passes is the one the QP
// goes on with.
//
// Starts in the interior (push_into_bounds, first_step). Which local
// optimum a local method reaches from a far start depends on its path.
// The first QPs at such a start take steps across the whole box of the
// controls (the convexified Hessian there says little about the problem),
// and a start on its bounds (perturbed controls are clamped there) begins
// its first QP at a vertex of them: both pick a basin before the
// linearisation has been refreshed. Ipopt's barrier keeps its first
// iterates away from the bounds. So a far start, one whose first QP step
// the step limit below would cut (the probe costs one QP; a start near a
// solution, e.g. a solution given back as a guess, is used as it is), has
// each variable with two-sided bounds moved bound_push times their width
// inside them (Ipopt's bound_frac; never a warm start, whose multipliers
// say it is near a solution and its active bounds are information), and each
// line search starts at the largest t <= 1 with which no such variable
// moves more than the step limit times its bounds' width (a step-length
// limit along the QP's direction; the second-order correction, which
// assumes a full step, is tried only after a rejected full step). The
// limit starts at step_limit and widens by step_limit_growth after each
// accepted step it cut, as a trust region grows on success: the first
// QPs choose the basin, the later ones, from a refreshed linearisation,
// converge in it with full steps (0.2 * 1.3^7 > 1: no limit after seven).
// On 200 seeded far starts per tack set the growing limit converges from
// 99.5-100% of them and keeps each paper guess within 15 iterations; a
// fixed limit reaches the best optima more often but costs the
// close-hauled guess 19 iterations, and growths below 1.25 cost tack7's
// guess more than 35 (docs/algorithms.md; CHANGELOG.md has the table).
// A warm start near a solution (the controller) turns push and limit off.
//
// Restarts (restart). Far from a solution the QP's multipliers feed a
// runaway: a large |y| makes the next Hessian strongly indefinite, its
// delta large, and the QP's multipliers, which absorb delta d, larger still
// (measured: |y| from 4e2 to 1e17 in ten iterations from a perturbed tack10
// start). Powell's weights follow them, so the merit function's rounding
// error (w |c| at |c| ~ 1e-14) outgrows any decrease and the line search
// fails at feasible, non-stationary points. The same regularised Hessians
// near a saddle give steps the line search cuts to a few percent, iteration
// after iteration (tack7 crawled to the 100-iteration limit next to its
// best optimum). So when a line search or a QP fails, a multiplier exceeds
// multiplier_max, or stall_steps steps in a row are shorter than stall_step,
// the SQP restarts at its current point as from a cold start (no
// multipliers in the Hessian, merit weights, regularisation or working set),
// at most max_restarts times; iterations from the paper's guesses never
// trigger it. The elastic QP's multipliers, which scale with its weight,
// never enter the Hessian, and its weight is raised before a point is
// called locally infeasible (solve_elastic). A failure after the
// last restart is reported with its status and the KKT residuals at that
// point. Every loop has a bound of its own (max_step_trials,
// max_convexify_attempts, max_restarts, max_iterations), and the settings
// are validated first (kInvalidInput, the refused field in
// SqpResult::invalid_input). Termination: the KKT residuals of
// SqpSettings, in the infinity norm, unscaled (the paper's problems are
// O(1..10) in every unit), except where a row's rounding is larger than
// feasibility_tol (feasible): a row c_i = a - b of two values of size s is
// a multiple of ulp(s), float's 3e-5 at s = 256 (a boat's position 256 m
// out), which a tolerance of 2.3e-5 meets only when it happens to round to
// zero; there the row is held to kRoundingUlps eps s, s as the NLP reports
// it (ConstraintMagnitudes, nlp.hpp). The reported residual is the plain
// violation. In double, eps s stays below feasibility_tol for |s| < 1e6.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sailopt/core/dense_subproblem.hpp"
#include "sailopt/core/nlp.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"

namespace sailopt {

enum class SqpStatus : unsigned char {
  kSolved,             // KKT residuals within the tolerances of SqpSettings
  kIterationLimit,
  kLocallyInfeasible,  // no step reduces the linearised constraint violation
  kLineSearchFailure,  // no acceptable step length above min_step
  kQpFailure,          // the QP subproblem failed (non-convex beyond regularisation, numerical)
  kEvaluationFailure,  // the model could not be evaluated (singular or non-finite)
  kInvalidInput,       // a setting out of range, bad problem data, non-finite guess, crossed bounds: see invalid_input
};

constexpr const char* to_string(SqpStatus s) {
  switch (s) {
    case SqpStatus::kSolved: return "solved";
    case SqpStatus::kIterationLimit: return "iteration_limit";
    case SqpStatus::kLocallyInfeasible: return "locally_infeasible";
    case SqpStatus::kLineSearchFailure: return "line_search_failure";
    case SqpStatus::kQpFailure: return "qp_failure";
    case SqpStatus::kEvaluationFailure: return "evaluation_failure";
    case SqpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

template <class Scalar = double>
struct BasicKktResiduals {
  Scalar stationarity = std::numeric_limits<Scalar>::infinity();
  Scalar feasibility = std::numeric_limits<Scalar>::infinity();
  Scalar complementarity = std::numeric_limits<Scalar>::infinity();
};
using KktResiduals = BasicKktResiduals<double>;

// What the SQP needs of a QP subproblem type (DenseSubproblem,
// CondensedSubproblem): linearise at x, assemble the QP, map its solution back.
template <class S, class Nlp>
concept QpSubproblemFor =
    requires { typename S::Qp; typename S::QpData; typename S::QpOut; S::kQpVars; S::kQpIneq; } &&
    requires(S& s, const S& cs, Nlp& nlp, const Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, 1>& x,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kVars, 1>& v,
             const Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, 1>& c,
             Eigen::Matrix<NlpScalar<Nlp>, Nlp::kEq + Nlp::kIneq, 1>& cv, typename S::QpData& qp,
             const typename S::QpOut& out, NlpScalar<Nlp>& xi) {
      { s.linearise(nlp, x, c, HessianMode::kExact) } -> std::same_as<bool>;
      s.reset_quasi_newton();
      s.bfgs_update(x, x);
      cs.lagrangian_gradient(c, v);
      { cs.objective_slope(x) } -> std::convertible_to<NlpScalar<Nlp>>;
      cs.jacobian_times(x, cv);
      cs.assemble(nlp, x, c, x, x, 1.0, qp);
      cs.recover(c, out, v, cv, v, xi);
    };

// The status of a solve keeps its cause: the QP's status of a kQpFailure and
// the problem's own status of a kEvaluationFailure.
template <int kVars, int kCons, class EvalStatus, class Scalar = double>
struct [[nodiscard]] SqpResult {
  SqpStatus status = SqpStatus::kInvalidInput;
  QpStatus qp_status = QpStatus::kOptimal;     // the failing QP's status (kQpFailure)
  EvalStatus eval_status = EvalStatus::kOk;    // the model's status (kEvaluationFailure)
  InputError invalid_input = InputError::kNone;  // the refused setting or input (kInvalidInput)
  int iterations = 0;
  int qp_iterations = 0;
  int qp_solves = 0;       // QP solves past their convexity test, elastic and second-order correction ones included
  int factorisations = 0;  // convexity tests (QP calls: each starts with the Cholesky factorisation of its Hessian)
  Scalar objective = std::numeric_limits<Scalar>::quiet_NaN();
  BasicKktResiduals<Scalar> kkt;
  Eigen::Matrix<Scalar, kVars, 1> x = Eigen::Matrix<Scalar, kVars, 1>::Zero();  // last iterate
  Eigen::Matrix<Scalar, kCons, 1> y = Eigen::Matrix<Scalar, kCons, 1>::Zero();  // constraint multipliers
  Eigen::Matrix<Scalar, kVars, 1> y_bound = Eigen::Matrix<Scalar, kVars, 1>::Zero();  // bound multipliers
  bool solved() const { return status == SqpStatus::kSolved; }
};

template <DenseNlp Nlp, QpSubproblemFor<Nlp> Subproblem>
class Sqp {
 public:
  static constexpr int kVars = Nlp::kVars, kEq = Nlp::kEq, kIneq = Nlp::kIneq;
  static constexpr int kCons = kEq + kIneq;
  using Scalar = NlpScalar<Nlp>;
  using Settings = BasicSqpSettings<Scalar>;
  using Vector = Eigen::Matrix<Scalar, kVars, 1>;
  using ConVector = Eigen::Matrix<Scalar, kCons, 1>;
  using Result = SqpResult<kVars, kCons, typename Nlp::EvalStatus, Scalar>;
  // A structured QP's data (ocp/structured_subproblem.hpp) convexifies itself.
  static constexpr bool kStructuredQp = requires(const typename Subproblem::QpData& q) { q.hessian_scale(); };
  static constexpr int kQpEq = [] {
    if constexpr (kStructuredQp) return Subproblem::QpData::kEq;
    else return decltype(Subproblem::QpData::A)::RowsAtCompileTime;
  }();
  static constexpr int kQpIneq = Subproblem::kQpIneq;

  explicit Sqp(const Settings& settings = {}) : settings_(settings) {}
  const Settings& settings() const { return settings_; }
  // New settings for the next solve (checked there, like those of the constructor).
  void set_settings(const Settings& settings) { settings_ = settings; }

  // The QP working set the last QP ended with, and a way to start the next
  // solve's first QP from a given one instead of an empty one (a
  // controller's shifted working set). Used by the next solve only.
  using WorkingSet = QpWorkingSet<Subproblem::kQpVars, Subproblem::kQpIneq>;
  const WorkingSet& working_set() const { return working_set_; }
  void warm_start_working_set(const WorkingSet& w) {
    working_set_ = w;
    keep_working_set_ = true;
  }

  // The subproblem and the QP's data, for a caller that runs its own
  // iteration on them (the controller's real-time iteration) between solves.
  Subproblem& subproblem() { return sub_; }
  typename Subproblem::QpData& qp_data() { return qp_; }

  // Solves from x0; the result lives in this object until the next solve.
  [[nodiscard]] const Result& solve(Nlp& nlp, const Vector& x0) {
    return solve(nlp, x0, ConVector::Zero(), Vector::Zero());
  }
  // Warm start: from x0 with multiplier estimates y0, y_bound0 (the exact
  // Hessian of the first QP uses them). Defined after the class, so that it is
  // not implicitly inline: a program that compiles Sqp<...> once, with an
  // explicit instantiation, can then declare it `extern template` elsewhere,
  // and those translation units instantiate none of the solve (GCC and Clang
  // instantiate inline members of an extern template anyway, to inline them).
  [[nodiscard]] const Result& solve(Nlp& nlp, const Vector& x0, const ConVector& y0,
                                    const Vector& y_bound0);

 private:
  // The two halves of an iteration after its QP (defined after the class).
  bool line_search(Nlp& nlp, const Vector& x, const Vector& d, Scalar merit, Scalar slope, Scalar& t,
                   Vector& x_trial, Scalar& f_trial, ConVector& c_trial);
  bool take_step(Nlp& nlp, const Vector& x_trial, Scalar f_trial, const ConVector& c_trial, const ConVector& y,
                 Vector& x, Scalar& f, ConVector& c);
  // The settings, the problem's own data check, the start and the bounds
  // (NaN bounds count as crossed).
  InputError check_input(Nlp& nlp, const Vector& x0, const ConVector& y0, const Vector& y_bound0) {
    if (const InputError e = check_settings(settings_); e != InputError::kNone) return e;
    if constexpr (requires { nlp.check(); }) {
      if (nlp.check() != decltype(nlp.check()){}) return InputError::kProblemData;
    }
    if (!x0.allFinite() || !y0.allFinite() || !y_bound0.allFinite()) return InputError::kInitialGuess;
    nlp.bounds(xl_, xu_);
    nlp.inequality_bounds(cl_, cu_);
    if (!(xl_.array() <= xu_.array()).all() || !(cl_.array() <= cu_.array()).all()) return InputError::kBounds;
    return InputError::kNone;
  }

  // A cold start is far from a solution when the step limit would cut its
  // first QP step (or that QP fails); the probe leaves the working set as
  // it was (header comment, "Starts in the interior"). Its QP is the first
  // QP's: nothing of an earlier solve, neither its regularisation nor (unless
  // the caller kept it) its working set, whose rows the convexification uses.
  bool far_start(Nlp& nlp, const Vector& x, const ConVector& c) {
    last_rho_ = last_delta_ = 0.0;
    const WorkingSet kept = working_set_;
    Vector d, y_bound;
    ConVector y;
    Scalar xi = 0.0;
    const bool far = solve_qp(nlp, x, c, 0.0, d, y, y_bound, xi) != QpStatus::kOptimal || first_step(d) < 1.0;
    working_set_ = kept;
    return far;
  }
  // The start moved bound_push times each two-sided bound's width inside
  // it (header comment, "Starts in the interior").
  void push_into_bounds(Vector& x) const {
    if (settings_.bound_push <= 0.0) return;
    for (int j = 0; j < kVars; ++j) {
      const Scalar width = xu_[j] - xl_[j];
      if (!(width > 0.0 && width < std::numeric_limits<Scalar>::infinity())) continue;
      const Scalar push = settings_.bound_push * width;
      x[j] = std::clamp(x[j], xl_[j] + push, xu_[j] - push);
    }
  }
  // The line search's first step length: the largest t <= 1 with
  // |t d_j| <= step_limit_ times the width of each two-sided bound (header
  // comment, "Starts in the interior").
  Scalar first_step(const Vector& d) const {
    if (step_limit_ >= 1.0) return 1.0;  // no limit: exactly the full step
    Scalar t = 1.0;
    for (int j = 0; j < kVars; ++j) {
      const Scalar width = xu_[j] - xl_[j];
      if (!(width > 0.0 && width < std::numeric_limits<Scalar>::infinity())) continue;
      const Scalar cap = step_limit_ * width;
      if (std::abs(d[j]) > cap) t = std::min(t, cap / std::abs(d[j]));
    }
    return t;
  }

  const Result& fail(SqpStatus status) {
    result_.status = status;
    return result_;
  }

  bool evaluate(Nlp& nlp, const Vector& x, Scalar& f, ConVector& c) {
    return nlp.evaluate(x, f, c) && std::isfinite(f) && c.allFinite();
  }
  // An evaluation failure, with the problem's own status of it.
  const Result& fail_evaluation(const Nlp& nlp) {
    result_.eval_status = nlp.last_eval_status();
    return fail(SqpStatus::kEvaluationFailure);
  }

  // The elastic QP. Weighting xi by the violation it leaves makes the QP's
  // objective a model of the merit function, so its multipliers stay near
  // the weights. While it makes no linearised progress (xi >=
  // infeasible_xi) its weight is raised 100-fold, up to elastic_raises
  // times, so that a claim of local infeasibility is not the weight's (a
  // restart clears the merit weights, and with them most of this one).
  QpStatus solve_elastic(Nlp& nlp, const Vector& x, const ConVector& c, Vector& d, ConVector& y,
                         Vector& y_bound, Scalar& xi) {
    Scalar weight = settings_.elastic_weight * (weighted_violation(c) + unit_violation(c));
    for (int raise = 0;; ++raise, weight *= 100.0) {
      const QpStatus qs = solve_qp(nlp, x, c, weight, d, y, y_bound, xi);
      if (qs != QpStatus::kOptimal || xi < settings_.infeasible_xi || raise >= settings_.elastic_raises) {
        return qs;
      }
    }
  }

  // Restart triggers besides a failure (header comment): a multiplier
  // beyond multiplier_max, or stall_steps steps in a row shorter than
  // stall_step.
  bool stalled() const {
    return !(result_.y.cwiseAbs().maxCoeff() <= settings_.multiplier_max) ||
           (settings_.stall_steps > 0 && short_steps_ >= settings_.stall_steps);
  }

  // Restart at x as from a cold start: no multipliers in the Hessian, no
  // merit weights, no regularisation or working set carried over.
  bool restart(Nlp& nlp, const Vector& x) {
    if (restarts_ >= settings_.max_restarts) return false;
    ++restarts_;
    short_steps_ = 0;
    result_.y.setZero();
    result_.y_bound.setZero();
    weights_.setZero();
    last_rho_ = last_delta_ = 0.0;
    working_set_.clear();
    sub_.reset_quasi_newton();
    return sub_.linearise(nlp, x, result_.y, settings_.hessian);
  }

  // Violation of each constraint: |c_E|, and the inequality rows' distance to [cl, cu].
  Scalar violation_of(const ConVector& c, int i) const {
    return i < kEq ? std::abs(c[i]) : std::abs(violation_shift(c[i], cl_[i - kEq], cu_[i - kEq]));
  }
  Scalar weighted_violation(const ConVector& c) const {
    Scalar v = 0.0;
    for (int i = 0; i < kCons; ++i) v += weights_[i] * violation_of(c, i);
    return v;
  }
  Scalar unit_violation(const ConVector& c) const {
    Scalar v = 0.0;
    for (int i = 0; i < kCons; ++i) v += violation_of(c, i);
    return v;
  }

  // The termination's feasibility (header comment): every row and bound
  // within feasibility_tol, or a row within kRoundingUlps eps times its
  // magnitude where that is larger. `feasibility`: residuals()'s.
  static constexpr Scalar kRoundingUlps = 2;  // c_i's rounding: fl(a) - b, a up to an ulp off, b exact
  bool feasible(const Nlp& nlp, const Vector& x, const ConVector& c, Scalar feasibility) const {
    if (feasibility <= settings_.feasibility_tol) return true;
    if constexpr (ConstraintMagnitudes<Nlp>) {
      ConVector m;
      nlp.constraint_magnitudes(x, c, m);
      for (int i = 0; i < kCons; ++i) {
        const Scalar rounding = kRoundingUlps * std::numeric_limits<Scalar>::epsilon() * m[i];
        if (!(violation_of(c, i) <= std::max(settings_.feasibility_tol, rounding))) return false;
      }
      for (int j = 0; j < kVars; ++j)
        if (!(std::abs(violation_shift(x[j], xl_[j], xu_[j])) <= settings_.feasibility_tol)) return false;
      return true;
    }
    return false;
  }

  BasicKktResiduals<Scalar> residuals(const Vector& x, const ConVector& c, const ConVector& y,
                         const Vector& y_bound) const {
    BasicKktResiduals<Scalar> k;
    Vector grad;
    sub_.lagrangian_gradient(y, grad);
    k.stationarity = (grad + y_bound).template lpNorm<Eigen::Infinity>();
    k.feasibility = c.template head<kEq>().template lpNorm<Eigen::Infinity>();
    k.complementarity = 0.0;
    const auto side = [&k](Scalar value, Scalar lower, Scalar upper, Scalar multiplier) {
      k.feasibility = std::max(k.feasibility, std::abs(violation_shift(value, lower, upper)));
      if (multiplier == 0.0) return;
      const Scalar slack = multiplier < 0 ? value - lower : upper - value;
      k.complementarity = std::max(k.complementarity, std::abs(multiplier) * std::max(slack, Scalar(0)));
    };
    for (int i = 0; i < kIneq; ++i) side(c[kEq + i], cl_[i], cu_[i], y[kEq + i]);
    for (int i = 0; i < kVars; ++i) side(x[i], xl_[i], xu_[i], y_bound[i]);
    return k;
  }

  // Solves the QP subproblem, convexified (header comment): from a tenth of
  // the last QP's regularisation (convexification_scales), the first of the
  // sequence (grow) with which the QP finds its Hessian positive definite,
  // at most max_convexify_attempts tests. Leaves qp_.H and qp_.g augmented
  // by it.
  QpStatus solve_qp(Nlp& nlp, const Vector& x, const ConVector& c, Scalar elastic_weight, Vector& d,
                    ConVector& y, Vector& y_bound, Scalar& xi) {
    sub_.assemble(nlp, x, c, xl_, xu_, elastic_weight, qp_);
    return solve_convexified(c, d, y, y_bound, xi);
  }
  // The QP solver's workspace (its n x n factor, R, vectors) lives in this
  // frame only, not in the Sqp: it is dead outside the QP, so the deepest
  // other call chains (the AD's, the condensing's) do not stack on it.
  // noinline keeps it out of solve_qp's frame, which is live during assemble.
  [[gnu::noinline]] QpStatus solve_convexified(const ConVector& c, Vector& d, ConVector& y, Vector& y_bound,
                                               Scalar& xi) {
    typename Subproblem::Qp qp_solver;
    Convexification cv = convexification_scales();
    store_equality_products();
    BasicQpSettings<Scalar> qp_settings = settings_.qp;
    qp_settings.definite_only = true;  // singular H is convexified here
    // The QP's test is the convexity test (the stricter of the two pivot tolerances).
    qp_settings.hessian_pivot_tol = std::max(qp_settings.hessian_pivot_tol, settings_.convexity_pivot_tol);
    for (int attempt = 0; attempt < settings_.max_convexify_attempts; ++attempt) {
      augment(cv.rho, cv.delta);
      ++result_.factorisations;
      const auto& out = qp_solver.solve(qp_, qp_settings, &working_set_);
      // Its factorisation failed (no QP iterations), or its Hessian passed
      // the test but left the QP unable to certify a point (a Hessian
      // whose pivots pass relative to their own diagonal entries may still be
      // ill-conditioned): regularised further.
      if (out.status == QpStatus::kNonConvex || out.status == QpStatus::kNumericalFailure) {
        result_.qp_iterations += out.iterations;
        augment(-cv.rho, -cv.delta);
        if (!grow(cv)) return out.status;
        continue;
      }
      result_.qp_iterations += out.iterations;
      ++result_.qp_solves;
      last_rho_ = cv.rho;
      last_delta_ = cv.delta;
      if (out.status != QpStatus::kOptimal) {
        working_set_.clear();
        return out.status;
      }
      working_set_ = out.working_set;
      sub_.recover(c, out, d, y, y_bound, xi);
      return QpStatus::kOptimal;
    }
    return QpStatus::kNonConvex;
  }

  // The regularisation of one QP: rho of rho/2 |a'd - b|^2 over the
  // predicted active rows, delta of delta/2 |d|^2, with their smallest and
  // largest values for this QP's scales (SqpSettings), starting at a tenth
  // of the last QP's (none below the smallest).
  struct Convexification {
    Scalar rho = 0.0, delta = 0.0;
    Scalar rho_start, rho_max, delta_start, delta_max;
  };
  Convexification convexification_scales() const {
    Scalar h_scale = 1.0, a_scale = 1.0;
    if constexpr (kStructuredQp) {
      h_scale += qp_.hessian_scale();
      a_scale += qp_.row_scale();
    } else {
      h_scale += qp_.H.cwiseAbs().maxCoeff();
      if constexpr (kQpEq > 0) a_scale += qp_.A.cwiseAbs2().rowwise().sum().maxCoeff();
      if constexpr (kQpIneq > 0) a_scale += qp_.C.cwiseAbs2().rowwise().sum().maxCoeff();
    }
    Convexification cv;
    cv.rho_start = settings_.regularisation_start * h_scale / a_scale;
    cv.rho_max = settings_.regularisation_max * h_scale / a_scale;
    cv.delta_start = settings_.regularisation_start * h_scale;
    cv.delta_max = settings_.regularisation_max * h_scale;
    cv.rho = last_rho_ / settings_.regularisation_growth;
    cv.delta = last_delta_ / settings_.regularisation_growth;
    if (cv.rho < cv.rho_start) cv.rho = 0.0;
    if (cv.delta < cv.delta_start) cv.delta = 0.0;
    return cv;
  }
  // The next regularisation: rho first (up to rho_max), then delta; false
  // beyond delta_max.
  bool grow(Convexification& cv) const {
    if (cv.rho < cv.rho_max) {
      cv.rho = cv.rho == 0.0 ? cv.rho_start : cv.rho * settings_.regularisation_growth;
      return true;
    }
    cv.delta = cv.delta == 0.0 ? cv.delta_start : cv.delta * settings_.regularisation_growth;
    return cv.delta <= cv.delta_max;
  }
  // Adds rho/2 |a'd - b|^2 over the equality rows and the working set, and
  // delta/2 |d|^2, to the QP's objective (negative values undo it). H gains
  // rho A'A and rho c c' on its lower triangle only, the one the QP reads.
  void augment(Scalar rho, Scalar delta) {
    if constexpr (kStructuredQp) qp_.augment(rho, delta, working_set_);
    else augment_dense(rho, delta);
  }
  void augment_dense(Scalar rho, Scalar delta) {
    if (delta != 0.0) qp_.H.diagonal().array() += delta;
    if (rho == 0.0) return;
    if constexpr (kQpEq > 0) {
      for (int j = 0; j < Subproblem::kQpVars; ++j) {
        qp_.H(j, j) += rho * qp_.A.col(j).squaredNorm();
        for (int i = j + 1; i < Subproblem::kQpVars; ++i) qp_.H(i, j) += rho * qp_.H(j, i);  // a_i'a_j
      }
      qp_.g.noalias() -= rho * (qp_.A.transpose() * qp_.b);
    }
    if constexpr (kQpIneq > 0) {
      for (int i = 0; i < kQpIneq; ++i) {
        if (working_set_.rows[i] == 0) continue;
        const Scalar target = working_set_.rows[i] < 0 ? qp_.cl[i] : qp_.cu[i];
        if (!std::isfinite(target)) continue;
        add_row_curvature(qp_.C.row(i), rho);
        qp_.g.noalias() -= (rho * target) * qp_.C.row(i).transpose();
      }
    }
    for (int j = 0; j < Subproblem::kQpVars; ++j) {
      if (working_set_.bounds[j] == 0) continue;
      const Scalar target = working_set_.bounds[j] < 0 ? qp_.xl[j] : qp_.xu[j];
      if (!std::isfinite(target)) continue;
      qp_.H(j, j) += rho;
      qp_.g[j] -= rho * target;
    }
  }
  // A'A's products a_i'a_j (i > j, a_i the columns of A) in H's strict upper
  // triangle: augment adds rho A'A and takes it off again at each
  // convexification attempt, and A does not change between them, so they are
  // formed once per QP. The QP reads only H's lower triangle (QpProblem), and
  // the assembly's symmetric copy is not read after convexification_scales.
  void store_equality_products() {
    if constexpr (kQpEq > 0 && !kStructuredQp) {  // a structured QP keeps its coupling rows by stage
      for (int j = 0; j < Subproblem::kQpVars; ++j) {
        for (int i = j + 1; i < Subproblem::kQpVars; ++i) qp_.H(j, i) = qp_.A.col(i).dot(qp_.A.col(j));
      }
    }
  }
  // H += rho c c' on the lower triangle, over c's nonzero entries only (a
  // condensed state row of node k is zero beyond the controls before it;
  // the entries skipped would gain rho (c_i c_j) = 0).
  template <class Row>
  void add_row_curvature(const Row& c, Scalar rho) {
    for (int j = 0; j < Subproblem::kQpVars; ++j) {
      if (c[j] == 0.0) continue;
      for (int i = j; i < Subproblem::kQpVars; ++i) {
        if (c[i] != 0.0) qp_.H(i, j) += rho * (c[i] * c[j]);
      }
    }
  }

  // Maratos effect: when the full step x + d is rejected, solve the QP at x
  // again with the constraint values c(x + d) - J d, which corrects d for the
  // constraints' curvature (Nocedal & Wright, section 18.3). c_trial holds
  // c(x + d) on entry; once the correction's QP is solved, x_trial, f_trial
  // and c_trial are the corrected point's, accepted or not.
  // Its frame is on the deepest call chain (line search, QP), so the
  // corrected values are formed in c_trial and its step in x_trial, and J d
  // in the multipliers' vector before the QP fills it.
  bool second_order_correction(Nlp& nlp, const Vector& x, const Vector& d, Scalar merit, Scalar slope,
                               Vector& x_trial, Scalar& f_trial, ConVector& c_trial) {
    Vector yb2;
    ConVector y2;
    sub_.jacobian_times(d, y2);
    c_trial -= y2;
    Scalar xi2 = 0.0;
    const WorkingSet kept = working_set_;
    const bool solved = solve_qp(nlp, x, c_trial, 0.0, x_trial, y2, yb2, xi2) == QpStatus::kOptimal;
    working_set_ = kept;
    if (!solved) return false;
    x_trial = (x + x_trial).cwiseMax(xl_).cwiseMin(xu_);
    return evaluate(nlp, x_trial, f_trial, c_trial) &&
           f_trial + weighted_violation(c_trial) <= merit + settings_.armijo * slope;
  }

  Settings settings_;
  Subproblem sub_;
  typename Subproblem::QpData qp_;
  QpWorkingSet<Subproblem::kQpVars, kQpIneq> working_set_;
  bool keep_working_set_ = false;
  Scalar step_limit_ = 1.0;  // this solve's step limit (first_step), widened by step_limit_growth
  int restarts_ = 0, short_steps_ = 0;  // restarts of this solve; consecutive short steps
  Scalar last_rho_ = 0.0, last_delta_ = 0.0;  // the last QP's regularisation: the next one starts at a tenth
  ConVector weights_;  // merit function weights, one per constraint
  Vector xl_, xu_;
  Eigen::Matrix<Scalar, kIneq, 1> cl_, cu_;
  Result result_;
};

template <DenseNlp Nlp, QpSubproblemFor<Nlp> Subproblem>
auto Sqp<Nlp, Subproblem>::solve(Nlp& nlp, const Vector& x0, const ConVector& y0, const Vector& y_bound0)
    -> const Result& {
  Result& r = result_;
  const bool keep_working_set = keep_working_set_;
  keep_working_set_ = false;
  r.status = SqpStatus::kInvalidInput;
  r.qp_status = QpStatus::kOptimal;
  r.eval_status = Nlp::EvalStatus::kOk;
  r.iterations = r.qp_iterations = r.qp_solves = r.factorisations = 0;
  r.objective = std::numeric_limits<Scalar>::quiet_NaN();
  r.kkt = BasicKktResiduals<Scalar>{};
  r.x = x0;
  r.y = y0;
  r.y_bound = y_bound0;
  r.invalid_input = check_input(nlp, x0, y0, y_bound0);
  if (r.invalid_input != InputError::kNone) return r;
  Vector& x = r.x;
  x = x.cwiseMax(xl_).cwiseMin(xu_);
  Scalar f;
  ConVector c;
  sub_.reset_quasi_newton();
  step_limit_ = settings_.step_limit;
  if (!keep_working_set) working_set_.clear();  // before the far-start probe, whose QP uses it
  const bool cold = (y0.array() == 0.0).all() && (y_bound0.array() == 0.0).all();
  bool evaluated = evaluate(nlp, x, f, c) && sub_.linearise(nlp, x, r.y, settings_.hessian);
  if (cold && settings_.bound_push > 0.0 && (!evaluated || far_start(nlp, x, c))) {
    push_into_bounds(x);
    evaluated = evaluate(nlp, x, f, c) && sub_.linearise(nlp, x, r.y, settings_.hessian);
  }
  if (!evaluated) return fail_evaluation(nlp);
  weights_.setZero();
  last_rho_ = last_delta_ = 0.0;
  restarts_ = short_steps_ = 0;
  for (r.iterations = 0;; ++r.iterations) {
    r.objective = f;
    r.kkt = residuals(x, c, r.y, r.y_bound);
    if (r.kkt.stationarity <= settings_.stationarity_tol && feasible(nlp, x, c, r.kkt.feasibility) &&
        r.kkt.complementarity <= settings_.complementarity_tol) {
      r.status = SqpStatus::kSolved;
      return r;
    }
    if (r.iterations >= settings_.max_iterations) return fail(SqpStatus::kIterationLimit);

    // The QP step, elastic if the linearisation is infeasible.
    Vector d, y_bound;
    ConVector y;
    Scalar xi = 0.0;
    QpStatus qs = solve_qp(nlp, x, c, 0.0, d, y, y_bound, xi);
    // The elastic QP is always feasible: it replaces a QP that is
    // infeasible, or that failed numerically (in float a far start's QP can
    // be infeasible with multipliers beyond what its Farkas check resolves).
    const bool elastic = qs == QpStatus::kInfeasible || qs == QpStatus::kNumericalFailure;
    if (elastic) {
      qs = solve_elastic(nlp, x, c, d, y, y_bound, xi);
      if (qs == QpStatus::kOptimal && xi >= settings_.infeasible_xi) {
        return fail(SqpStatus::kLocallyInfeasible);
      }
    }
    if (qs != QpStatus::kOptimal) {
      if (restart(nlp, x)) continue;
      result_.qp_status = qs;
      return fail(SqpStatus::kQpFailure);
    }

    // l1 merit with one weight per constraint, Powell's rule
    // w_i = max(|y_i|, (w_i + |y_i|) / 2): never below the multiplier, so
    // d is a descent direction, but free to fall again after a spike. (The
    // elastic QP's multipliers scale with its weight: they are not used.)
    if (!elastic) weights_ = y.cwiseAbs().cwiseMax(0.5 * (weights_ + y.cwiseAbs()));
    const Scalar merit = f + weighted_violation(c);
    // Directional derivative of the merit along d: the QP reduces the
    // linearised violation by the factor xi.
    const Scalar slope = sub_.objective_slope(d) - (1.0 - xi) * weighted_violation(c);

    const Scalar t_limit = first_step(d);
    Scalar t = t_limit;
    Vector x_trial;
    Scalar f_trial = f;
    ConVector c_trial;
    if (!line_search(nlp, x, d, merit, slope, t, x_trial, f_trial, c_trial)) {
      if (restart(nlp, x)) continue;
      return fail(SqpStatus::kLineSearchFailure);
    }
    if (t_limit < 1.0) step_limit_ = std::min(Scalar(1), step_limit_ * settings_.step_limit_growth);
    short_steps_ = t < settings_.stall_step ? short_steps_ + 1 : 0;
    // New multipliers are the QP's (full step in the dual variables),
    // except the elastic QP's, which scale with its weight.
    if (!elastic) {
      r.y = y;
      r.y_bound = y_bound;
    }
    if (!take_step(nlp, x_trial, f_trial, c_trial, y, x, f, c)) return fail_evaluation(nlp);
  }
}

// Backtracking from t on the l1 merit (Armijo), with one second-order
// correction after a rejected full step; the accepted point in x_trial,
// f_trial, c_trial and its t. False when no trial is accepted.
template <DenseNlp Nlp, QpSubproblemFor<Nlp> Subproblem>
bool Sqp<Nlp, Subproblem>::line_search(Nlp& nlp, const Vector& x, const Vector& d, Scalar merit, Scalar slope,
                                       Scalar& t, Vector& x_trial, Scalar& f_trial, ConVector& c_trial) {
  bool tried_correction = !settings_.second_order_correction;
  for (int trial = 0; trial < settings_.max_step_trials && t >= settings_.min_step; ++trial) {
    x_trial = (x + t * d).cwiseMax(xl_).cwiseMin(xu_);
    if (evaluate(nlp, x_trial, f_trial, c_trial)) {
      const Scalar merit_trial = f_trial + weighted_violation(c_trial);
      if (merit_trial <= merit + settings_.armijo * t * slope ||
          slope > -64 * std::numeric_limits<Scalar>::epsilon() * (1.0 + std::abs(merit))) {
        return true;
      }
      if (!tried_correction && t == 1.0) {
        tried_correction = true;
        // The next trial overwrites x_trial, f_trial and c_trial if it fails.
        if (second_order_correction(nlp, x, d, merit, slope, x_trial, f_trial, c_trial)) return true;
      }
    }
    t *= settings_.backtrack;
  }
  return false;
}

// Moves the iterate (x, f, c) to the accepted trial point and linearises
// there (a restart instead if the steps have stalled); a BFGS Hessian is
// updated with the step and the change of the Lagrangian's gradient at the
// QP's multipliers y. False when the linearisation fails.
template <DenseNlp Nlp, QpSubproblemFor<Nlp> Subproblem>
bool Sqp<Nlp, Subproblem>::take_step(Nlp& nlp, const Vector& x_trial, Scalar f_trial, const ConVector& c_trial,
                                     const ConVector& y, Vector& x, Scalar& f, ConVector& c) {
  const bool bfgs = settings_.hessian == HessianMode::kBfgs;
  Vector grad_old, s;
  if (bfgs) {
    sub_.lagrangian_gradient(y, grad_old);
    s = x_trial - x;
  }
  x = x_trial;
  f = f_trial;
  c = c_trial;
  if (stalled() && restart(nlp, x)) return true;  // restarted: linearised, quasi-Newton reset
  if (!sub_.linearise(nlp, x, result_.y, settings_.hessian)) return false;
  if (bfgs) {
    Vector grad_new;
    sub_.lagrangian_gradient(y, grad_new);
    sub_.bfgs_update(s, grad_new - grad_old);
  }
  return true;
}

}  // namespace sailopt
