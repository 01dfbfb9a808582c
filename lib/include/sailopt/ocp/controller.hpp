// SPDX-License-Identifier: BSD-2-Clause
// A receding-horizon controller for any OcpProblem with a fixed initial state
// (the measured state), on the SQP with the condensed QP.
//
// Every control period the caller passes the measured state x0 and the
// runtime parameters p (the wind of the sailboat); the controller re-solves
// from its plan, the last solution shifted one interval forward (primal,
// multipliers and the QP's working set), and returns the first control.
//
//   kSqp  step(x0, p): the SQP (core/sqp.hpp), at most max_iterations per call;
//         if the problem offers an alternative start at x0 (alternative_guess,
//         optional: the sailboat's tack), that is solved too, at most
//         alternative_max_iterations per call and continued at the next call
//         while it is offered, and once converged the lower objective is the
//         new plan (a choice between local optima that no warm step reaches).
//   kRti  acados' real-time iteration, split in
//         prepare(p): before the measurement, at the plan, whose x_0 is the
//                     prediction of the state: rti_preparation_iterations
//                     SQP iterations there (advanced-step RTI), the
//                     alternative start compared as in kSqp, then evaluate,
//                     linearise (the AD) and condense, each stage's Hessian
//                     made positive definite (convexify_blocks);
//         feedback(x0, p): embed the measured x0 in the condensed QP (its
//                     vectors move linearly with x0 - x0_predicted), solve the
//                     QP (one factorisation, no retries), take the full step.
//         step(x0, p) = prepare + feedback, for callers without the split.
//
// A call fails over to the plan: the measurement is checked (finite, the
// problem's optional check_measurement(x0, p), and the model evaluated at
// x0 with the plan's first control) and the solve's status is checked; on
// any failure the control is the shifted previous plan's first control,
// which is finite and within its bounds by construction, and the result
// says so (ControlStatus, fallback = true) with the cause.
// Recovery: a plan whose guess could not be simulated (reset at a bad
// state) or that a solve or the model failed from is no start for the next
// period. The next measurement that passes the checks then starts a fresh
// plan: the problem's initial guess from that x0, solved by the SQP within
// max_iterations (then the alternative start, as in kSqp), in either mode.
// A refused measurement alone keeps the plan, which still holds for the next.
//
// Constraints the measurement breaks (docs/soft-constraints.md): a stage-0
// path row on x_0 alone is left out of the QP (condensing.hpp), so a
// measured state slightly inside it is no failure; one violated beyond the
// SQP's feasibility tolerance ends each solve at the iteration cap (the
// plan applied). A measured state from which a hard state bound or row
// cannot be met over the horizon makes the QP infeasible and the call fall
// back (kSolverFailure, locally infeasible); softened (Softened, ocp/soft.hpp)
// the plan uses its slacks and the call converges.
//
// Sizes are the problem's, at compile time; no heap. The object is large
// (the SQP's or the QP's workspace): the caller places it (static storage
// on a microcontroller, the heap in host tests outside the step).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

#include "sailopt/core/qp.hpp"
#include "sailopt/core/settings.hpp"
#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"
#include "sailopt/ocp/solver.hpp"
#include "sailopt/ocp/stage.hpp"

namespace sailopt {

enum class [[nodiscard]] ControlStatus : unsigned char {
  kConverged,       // SQP: KKT tolerances met within the iteration cap
  kIterationCap,    // SQP: the cap reached first; the last iterate's control (bounds hold)
  kRtiStep,         // RTI: the period's one QP step taken
  kBadMeasurement,  // fallback: x0 or p not finite, or refused by the problem (eval_status)
  kModelFailure,    // fallback: the model fails at the measured state (eval_status)
  kSolverFailure,   // fallback: the SQP or its QP failed (sqp_status, qp_status)
};

constexpr const char* to_string(ControlStatus s) {
  switch (s) {
    case ControlStatus::kConverged: return "converged";
    case ControlStatus::kIterationCap: return "iteration_cap";
    case ControlStatus::kRtiStep: return "rti_step";
    case ControlStatus::kBadMeasurement: return "bad_measurement";
    case ControlStatus::kModelFailure: return "model_failure";
    case ControlStatus::kSolverFailure: return "solver_failure";
  }
  return "unknown";
}
inline constexpr int kControlStatusCount = 6;

enum class ControllerMode : unsigned char { kSqp, kRti };

// In the problem's scalar (ControllerSettingsOf<P>); each tolerance says how
// it follows the scalar (settings.hpp, "Precision").
template <std::floating_point Scalar = double>
struct BasicControllerSettings {
  // SQP iterations per call (kSqp). 10: a warm start needs 1-3 in steady
  // sailing; the cap bounds the worst case of a period (a tack).
  int max_iterations = 10;
  // The SQP's own settings, with KKT tolerances of 1e-6 instead of the
  // solver's 1e-8..1e-9: the first control then agrees with the exact
  // solution's to ~1e-6 (rad, rad/s), far below any actuator's resolution,
  // and a warm step needs one Newton iteration less on about 40% of the
  // channel beat's steady steps, on the same track. Never below the SQP's
  // own defaults, the accuracy its steps reach in the scalar (float: those,
  // 2.3e-4 and 2.3e-5, settings.hpp).
  // The start is the shifted plan, a point near a solution whose active
  // bounds are information, and a call has a few iterations: it is neither
  // pushed off its bounds nor held to short steps (sqp.hpp, "Starts in
  // the interior"), which serve far starts.
  BasicSqpSettings<Scalar> sqp = [] {
    BasicSqpSettings<Scalar> q;
    const auto loosen = [](Scalar& tol) { tol = tol > Scalar(1e-6) ? tol : Scalar(1e-6); };
    loosen(q.stationarity_tol);
    loosen(q.feasibility_tol);
    loosen(q.complementarity_tol);
    q.bound_push = 0;
    q.step_limit = 1;
    return q;
  }();
  // RTI's Hessian, convex by construction in the preparation phase
  // (CondensedSubproblem::convexify_blocks): every stage block's eigenvalues
  // mirrored and floored at rti_relative_floor * max|lambda| +
  // rti_absolute_floor, then rti_regularisation * (1 + |H|max) added to the
  // condensed H's diagonal, for the inputs no block curves (the sailboat's
  // slack). The feedback's QP is then positive definite: one factorisation,
  // no retries. Full steps on the indefinite exact Hessian instead steer
  // the boat out of the channel. The floor's value hardly matters (1e-5 to
  // 1e-2 sail alike): p = 0 for both floors (float's rounding of a block's
  // eigenvalues, ~10 eps |lambda|max = 1e-6, stays below the relative one).
  // The regularisation must pass the QP's pivot test: 100x the SQP's
  // convexity_pivot_tol, p = 3/4 (float 3.5e-2).
  Scalar rti_relative_floor = 1e-3;
  Scalar rti_absolute_floor = 1e-6;
  Scalar rti_regularisation = carried<Scalar>(1e-8, 3);
  // RTI's preparation: SQP iterations at the predicted state before the
  // feedback (acados' advanced-step RTI; 0: plain RTI). 2 is the fewest
  // that keep the channel beat in its channel (about 98% of the
  // close-hauled VMG); with 0 one full step per period cannot hold the
  // boat's unstable turn (docs/controller.md).
  int rti_preparation_iterations = 2;
  // The problem's alternative start (ProposesAlternative) replaces the plan
  // only if its solve converges and its objective is lower by more than the
  // margin (the objective's unit). Only converged: an iterate at the cap
  // depends on rounding through its whole path, and so would the choice
  // (host and target would choose differently).
  // alternative_max_iterations: its SQP iterations per call. An alternative
  // not converged within them is continued at the next call from its own
  // iterate (try_alternative), so a start that needs more is spread over
  // steps; the call at which it converges can then differ between builds by
  // one (tests/test_mpc_firmware.cpp). The sailboat's tack start needs 9-10
  // from the problem's guess; 4 gives the channel beat its smallest worst
  // step (9 iterations) at 96.6-99.4% of the VMG over four wind seeds
  // (`sailopt mpc --wind-seed N --tack-iterations CAP`, docs/controller.md).
  int alternative_max_iterations = 4;
  Scalar alternative_margin = 0;
  // A plan's state bounds count as holding within this (same unit as the
  // bounds): 100x the SQP's feasibility_tol, which the plan's rows meet,
  // p = 1/2 (float 2.3e-3).
  Scalar safety_tol = carried<Scalar>(1e-7, 2);
};
using ControllerSettings = BasicControllerSettings<double>;
template <class P>
using ControllerSettingsOf = BasicControllerSettings<ProblemScalar<P>>;

template <class Nlp>
struct [[nodiscard]] ControlResult {
  using EvalStatus = typename Nlp::EvalStatus;
  using Scalar = typename Nlp::Scalar;
  ControlStatus status = ControlStatus::kSolverFailure;
  EvalStatus eval_status = EvalStatus::kOk;  // cause of kBadMeasurement / kModelFailure
  SqpStatus sqp_status = SqpStatus::kSolved;  // cause of kSolverFailure (kSqp)
  QpStatus qp_status = QpStatus::kOptimal;   // cause of a QP failure
  typename Nlp::ControlVec u = Nlp::ControlVec::Zero();  // apply this
  bool safe = false;      // u finite and within its bounds, the plan within the state bounds
  bool fallback = false;  // u is the shifted previous plan's
  int iterations = 0;     // SQP iterations of this call, both starts (RTI: 1 + those of its preparation)
  BasicKktResiduals<Scalar> kkt{};  // SQP: of the accepted solve's last iterate; RTI: not computed (infinite)
  int warm_iterations = 0;   // of the warm start from the shifted plan (RTI: 1)
  bool alternative = false;  // the plan is the problem's alternative start's (kSqp)
};

// The controller's plan: a primal-dual point of the NLP and the QP's working
// set, and its shift by one interval.
template <class Nlp>
struct Plan {
  using Sub = CondensedSubproblem<Nlp>;
  using WorkingSet = QpWorkingSet<Sub::kQpVars, Sub::kQpIneq>;
  typename Nlp::Vector x = Nlp::Vector::Zero();
  typename Nlp::ConVector y = Nlp::ConVector::Zero();
  typename Nlp::Vector y_bound = Nlp::Vector::Zero();
  WorkingSet working_set{};
  bool has_working_set = false;

  // One interval forward: node i takes node i+1's values, the last control
  // is repeated and the new x_N is F(x_{N-1}, u_{N-1}) (kept if F fails);
  // the costates of the two new nodes are recomputed (new_costates).
  void shift(Nlp& nlp) {
    constexpr int kN = Nlp::kN, kNx = Nlp::kNx, kNg = Nlp::kNg, kStride = Nlp::kStride;
    // Each group moves down by one node: [first + step, first + step + n)
    // to [first, first + n), overlapping, in increasing order.
    const auto move_down = [](auto* first, int step, int n) { std::copy(first + step, first + step + n, first); };
    move_down(x.data(), kStride, kStride * (kN - 1) + kNx);  // (x_i, u_i), i < N-1, and x_{N-1}
    move_down(y_bound.data(), kStride, kStride * (kN - 1) + kNx);
    move_down(y.data(), kNx, kNx * (kN - 1));                   // continuity
    move_down(y.data() + Nlp::kEq, kNg, kNg * (kN - 1));        // path rows
    extend(nlp);
    new_costates(nlp);
    shift_working_set();
  }

 private:
  void extend(const Nlp& nlp) {
    using P = typename Nlp::Problem;
    Values<typename Nlp::Scalar, P::kNx> xi, next;
    Values<typename Nlp::Scalar, P::kNu> ui;
    for (int k = 0; k < P::kNx; ++k) xi[k] = x[Nlp::state_index(Nlp::kN - 1, k)];
    for (int k = 0; k < P::kNu; ++k) ui[k] = x[Nlp::control_index(Nlp::kN - 1, k)];
    if (step(nlp.problem(), nlp.stage(Nlp::kN - 1), xi, ui, next) != P::Status::kOk) return;
    for (int k = 0; k < P::kNx; ++k) x[Nlp::state_index(Nlp::kN, k)] = next[k];
  }
  // The continuity multipliers y_i of F(x_i, u_i) - x_{i+1} = 0 are the
  // costates of x_{i+1}: stationarity in x_N gives y_{N-1} = dl_N/dx + its
  // bound multiplier (+ the coupling rows' terms in x_N, if any), and in
  // x_{N-1}, one step of the adjoint recursion,
  // y_{N-2} = dl_{N-1}/dx + A' y_{N-1} + G_x' mu_{N-1} + its bound multiplier,
  // at the new last stage (A, G_x: its Jacobians in x). Shifted, the old
  // terminal costate would sit in y_{N-2}, which x_{N-1}'s new stage does
  // not match: the warm start's largest stationarity residual, whose
  // Hessian weights the first QP sees (recomputing it more than doubles
  // the channel beat's steady steps within 3 iterations, tests/test_mpc.cpp).
  // The recursion stops there: further back the shifted controls are
  // optimal for the old multipliers, and recomputing all of them is worse. Where an
  // evaluation fails the rest stays as shifted (the NLP records its status,
  // hence the non-const nlp). The first-order passes are those the BFGS
  // linearisation compiles anyway: no further copy of the AD in flash.
  void new_costates(Nlp& nlp) {
    using P = typename Nlp::Problem;
    constexpr int kN = Nlp::kN, kNx = Nlp::kNx, kNg = Nlp::kNg;
    TerminalDerivatives<P> t;
    if (!nlp.template terminal_derivatives_at<false>(x, t)) return;
    typename Nlp::StateVec y_last = t.gradient + Nlp::state(y_bound, kN);
    for (const CouplingTerm& term : P::kCoupling)
      if (term.at_end) y_last[term.component] += term.coefficient * y[Nlp::kContinuity + term.row];
    y.template segment<kNx>(kNx * (kN - 1)) = y_last;
    if constexpr (kN > 1) {
      const typename Nlp::PathVec mu = y.template segment<kNg>(Nlp::kEq + kNg * (kN - 1));
      StageDerivatives<P> d;
      if (!nlp.template stage_derivatives_at<false>(kN - 1, x, y_last, mu, d)) return;
      for (int k = 0; k < kNx; ++k) {  // y_{N-2}, component k
        typename Nlp::Scalar sum = d.cost_gradient[k] + y_bound[Nlp::state_index(kN - 1, k)];
        for (int j = 0; j < kNx; ++j) sum += d.jacobian(j, k) * y_last[j];
        for (int j = 0; j < kNg; ++j) sum += d.g_jacobian(j, k) * mu[j];
        y[kNx * (kN - 2) + k] = sum;
      }
    }
  }
  // The condensed QP's rows and bounds are grouped by node (condensing.hpp):
  // the state rows of nodes 1..N, the path rows of stages 0..N-1, the bounds
  // of du_0..du_{N-1}; each group moves one node down, the last one stays.
  void shift_working_set() {
    constexpr int kN = Nlp::kN, kB = Sub::kBoundedPerNode, kNg = Nlp::kNg, kNu = Nlp::kNu;
    for (int i = 0; i + 1 < kN; ++i) {
      for (int m = 0; m < kB; ++m) working_set.rows[kB * i + m] = working_set.rows[kB * (i + 1) + m];
      for (int j = 0; j < kNg; ++j)
        working_set.rows[Sub::kStateRows + kNg * i + j] = working_set.rows[Sub::kStateRows + kNg * (i + 1) + j];
      for (int k = 0; k < kNu; ++k)
        working_set.bounds[Sub::kZ0 + kNu * i + k] = working_set.bounds[Sub::kZ0 + kNu * (i + 1) + k];
    }
  }
};

namespace detail {
// Optional: a second start at the measured x0 that the problem proposes
// (true) or not (false), as controls; the controller simulates the states.
template <class P, class StateVec, class Controls>
concept ProposesAlternative = requires(const P& p, const StateVec& x0, const Values<ProblemScalar<P>, P::kNp>& par,
                                       Controls& u) {
  { p.alternative_guess(x0, par, u) } -> std::same_as<bool>;
};

template <class P, class StateVec>
concept ChecksMeasurement = requires(const P& p, const StateVec& x0, const Values<ProblemScalar<P>, P::kNp>& par) {
  { p.check_measurement(x0, par) } -> std::same_as<typename P::Status>;
};

// The RTI's iteration, on the SQP's own subproblem and QP data (one copy
// of each in memory): the SQP itself gives the cold start.
template <class Nlp, class Sub = CondensedSubproblem<Nlp>>
class RtiIteration {
 public:
  using Sqp_ = Sqp<Nlp, Sub>;
  using Scalar = typename Nlp::Scalar;
  using Vector = typename Nlp::Vector;
  using ConVector = typename Nlp::ConVector;
  using Settings = BasicControllerSettings<Scalar>;

  RtiIteration(const BasicSqpSettings<Scalar>& s, const Settings& c) : sqp_(s), settings_(c) {}
  Sqp_& sqp() { return sqp_; }

  // Before the measurement: evaluate, linearise (the AD) and condense at
  // the plan, whose x_0 is the predicted state.
  [[nodiscard]] bool prepare(Nlp& nlp, const Plan<Nlp>& plan) {
    prepared_ = false;
    Scalar f;
    if (!nlp.evaluate(plan.x, f, c_) || !c_.allFinite()) return false;
    Sub& sub = sqp_.subproblem();
    if (!sub.linearise(nlp, plan.x, plan.y, HessianMode::kExact)) return false;
    if (!sub.convexify_blocks(settings_.rti_relative_floor, settings_.rti_absolute_floor)) return false;
    nlp.bounds(xl_, xu_);
    auto& qp = sqp_.qp_data();
    sub.assemble(nlp, plan.x, c_, xl_, xu_, Scalar(0), qp);
    if constexpr (requires { qp.regularise_controls(1.0); }) {  // a structured QP (structured_subproblem.hpp)
      qp.regularise_controls(settings_.rti_regularisation * (1.0 + qp.hessian_scale()));
    } else {
      const Scalar delta = settings_.rti_regularisation * (Scalar(1) + qp.H.cwiseAbs().maxCoeff());
      qp.H.diagonal().template head<Sub::kXi>().array() += delta;
    }
    x0_predicted_ = Nlp::state(plan.x, 0);
    prepared_ = true;
    return true;
  }
  bool prepared() const { return prepared_; }

  // After it: the measured x0 (nlp.data().x0) embedded in the prepared QP
  // (CondensedSubproblem::move_initial_state: the linearised continuity of
  // interval 0 moves by A_0 (x0 - x0_predicted)), solved; the full step
  // written to plan.
  [[nodiscard]] QpStatus feedback(Nlp& nlp, Plan<Nlp>& plan) {
    prepared_ = false;
    Sub& sub = sqp_.subproblem();
    const typename Nlp::StateVec dx0 = nlp.data().x0 - x0_predicted_;
    Vector dx = Vector::Zero();
    Nlp::state(dx, 0) = dx0;
    ConVector jd;
    sub.jacobian_times(dx, jd);  // A_0 dx_0 and D_0 dx_0: the rows of stage 0
    const ConVector c = c_ + jd;
    sub.move_initial_state(dx0, sqp_.qp_data());
    Nlp::state(plan.x, 0) = Nlp::state(xl_, 0) = Nlp::state(xu_, 0) = nlp.data().x0;
    const auto* warm = plan.has_working_set ? &plan.working_set : nullptr;
    BasicQpSettings<Scalar> qs = settings_.sqp.qp;
    qs.definite_only = true;  // positive definite by construction: one factorisation
    typename Sub::Qp qp_solver;  // its workspace lives in this frame only, as in the SQP's QPs
    const auto& out = qp_solver.solve(sqp_.qp_data(), qs, warm);
    if (out.status != QpStatus::kOptimal) return out.status;
    Vector d, y_bound;
    ConVector y;
    Scalar xi;
    sub.recover(c, out, d, y, y_bound, xi);
    plan.x = (plan.x + d).cwiseMax(xl_).cwiseMin(xu_);
    plan.y = y;
    plan.y_bound = y_bound;
    plan.working_set = out.working_set;
    plan.has_working_set = true;
    return QpStatus::kOptimal;
  }

 private:
  Sqp_ sqp_;
  Settings settings_;
  ConVector c_ = ConVector::Zero();
  Vector xl_ = Vector::Zero(), xu_ = Vector::Zero();
  typename Nlp::StateVec x0_predicted_ = Nlp::StateVec::Zero();
  bool prepared_ = false;
};
}  // namespace detail

// Sub: the SQP's QP subproblem, CondensedSubproblem or StructuredSubproblem
// (ocp/structured_subproblem.hpp, for long horizons).
template <class P, ControllerMode kMode = ControllerMode::kSqp, class Sub = CondensedSubproblem<ShootingNlp<P>>>
class Controller {
  using Nlp = ShootingNlp<P>;
  static_assert(P::kInitialState == InitialState::kFixed, "a controller needs a problem with a fixed x0");

 public:
  using Scalar = typename Nlp::Scalar;
  using Settings = BasicControllerSettings<Scalar>;
  using Result = ControlResult<Nlp>;
  using StateVec = typename Nlp::StateVec;
  using ControlVec = typename Nlp::ControlVec;
  using Params = Values<Scalar, P::kNp>;
  using Controls = std::array<ControlVec, Nlp::kN>;
  using Sqp_ = Sqp<Nlp, Sub>;
  static constexpr ControllerMode kModeValue = kMode;

  explicit Controller(const P& problem = P{}, const Settings& s = {})
      : settings_(s), nlp_(problem), engine_(make_engine(s)) {}

  Nlp& nlp() { return nlp_; }
  const Plan<Nlp>& plan() const { return plan_; }
  const Settings& settings() const { return settings_; }

  // A cold plan: the problem's initial guess from x0 (controls at their
  // bounds' projection of zero if even that cannot be simulated).
  void reset(const StateVec& x0, const Params& p) {
    if (!guess_plan(x0, p)) return;
    cold_start();
  }
  // A cold plan from the caller's guess of every node's state and the
  // controls, x_0 replaced by the measured x0 (multiple shooting's lifting,
  // as the problem's initial_trajectory: a path around an obstacle need not
  // be a simulated one); the problem's own guess, as reset's, if the model
  // cannot be evaluated along it.
  void reset(const StateVec& x0, const Params& p, const std::array<StateVec, Nlp::kN + 1>& states,
             const Controls& u) {
    const bool own = guess_plan(x0, p);
    const typename Nlp::Vector kept = plan_.x;
    for (int i = 1; i <= Nlp::kN; ++i) Nlp::state(plan_.x, i) = states[i];
    for (int i = 0; i < Nlp::kN; ++i) Nlp::control(plan_.x, i) = u[i];
    Scalar f;
    plan_usable_ = nlp_.evaluate(plan_.x, f, scratch_c_);
    if (!plan_usable_) {
      plan_.x = kept;
      plan_usable_ = own;
    }
    if (plan_usable_) cold_start();
  }

  // One control period: the measurement in, the control out.
  Result step(const StateVec& x0, const Params& p) {
    if constexpr (kMode == ControllerMode::kRti) {
      prepare(p);
      return feedback(x0, p);
    } else {
      return solve_step(x0, p);
    }
  }

  // RTI, before the measurement: linearise at the plan (x_0 = the predicted
  // state) with the parameters known now.
  void prepare(const Params& p)
    requires(kMode == ControllerMode::kRti)
  {
    if (!plan_usable_) return;  // no start to prepare: the feedback makes a fresh plan from its x0
    nlp_.data().parameters = p;
    nlp_.data().x0 = Nlp::state(plan_.x, 0);
    prepared_iterations_ = 0;
    prepared_alternative_ = false;
    const Scalar objective = advance_plan();
    if constexpr (detail::ProposesAlternative<P, StateVec, Controls>) {
      const auto* a = try_alternative(Nlp::state(plan_.x, 0), p, objective, prepared_iterations_);
      if (a != nullptr) take_plan(*a);
      prepared_alternative_ = a != nullptr;
    }
    if (engine_.prepare(nlp_, plan_)) return;
    // The full steps led where the model fails: make the plan consistent
    // again, its controls simulated from the predicted state, and retry.
    plan_.has_working_set = false;
    plan_usable_ = nlp_.simulate(plan_.x) && engine_.prepare(nlp_, plan_);
  }
  // RTI, after it: embed x0, solve the QP, step.
  Result feedback(const StateVec& x0, const Params& p)
    requires(kMode == ControllerMode::kRti)
  {
    if (!plan_usable_) return solve_step(x0, p);
    Result r;
    if (!engine_.prepared()) {
      r.eval_status = nlp_.last_eval_status();
      r.status = ControlStatus::kModelFailure;
      return fall_back(r);
    }
    if (!accept_measurement(x0, p, r)) return fall_back(r);
    nlp_.data().parameters = p;  // used by the condensed path rows' bounds only
    r.qp_status = engine_.feedback(nlp_, plan_);
    if (r.qp_status != QpStatus::kOptimal) {
      r.sqp_status = SqpStatus::kQpFailure;
      r.status = ControlStatus::kSolverFailure;
      plan_usable_ = false;
      return fall_back(r);
    }
    r.warm_iterations = 1;
    r.iterations = 1 + prepared_iterations_;
    r.alternative = prepared_alternative_;
    r.status = ControlStatus::kRtiStep;
    return apply(r);
  }

 private:
  using Engine = std::conditional_t<kMode == ControllerMode::kSqp, Sqp_, detail::RtiIteration<Nlp, Sub>>;

  // kSqp's step, and either mode's recovery: the SQP from the plan (a fresh
  // one if the last is no start) within max_iterations, and the
  // problem's alternative start if it proposes one; the lower objective is
  // the new plan.
  Result solve_step(const StateVec& x0, const Params& p) {
    Result r;
    if (!plan_usable_ && plausible(x0, p, r)) (void)guess_plan(x0, p);
    if (!accept_measurement(x0, p, r)) return fall_back(r);
    sqp().warm_start_working_set(plan_.working_set);
    const auto& s = [&]() -> const typename Sqp_::Result& {
      if constexpr (kMode == ControllerMode::kSqp) return engine_.solve(nlp_, plan_.x, plan_.y, plan_.y_bound);
      else return capped_solve(plan_.x, settings_.max_iterations, plan_);  // the SQP's own cap is the cold start's
    }();
    r.iterations = r.warm_iterations = s.iterations;
    r.sqp_status = s.status;
    r.qp_status = s.qp_status;
    r.eval_status = s.eval_status;
    if (s.status != SqpStatus::kSolved && s.status != SqpStatus::kIterationLimit) {
      r.status = s.status == SqpStatus::kEvaluationFailure ? ControlStatus::kModelFailure
                                                           : ControlStatus::kSolverFailure;
      plan_usable_ = false;
      return fall_back(r);
    }
    take(s, r);
    if constexpr (detail::ProposesAlternative<P, StateVec, Controls>) {
      if (const auto* a = try_alternative(x0, p, s.objective, r.iterations)) {
        take(*a, r);
        r.alternative = true;
      }
    }
    return apply(r);
  }

  // RTI, in the preparation phase (acados' advanced-step RTI): at most
  // rti_preparation_iterations SQP iterations (globalised: convexified QP,
  // line search) from the plan at the predicted state, whose result the
  // feedback's QP then corrects for the measured one. The plan's objective
  // after them, for the alternative's comparison (NaN: none).
  Scalar advance_plan()
    requires(kMode == ControllerMode::kRti)
  {
    if (settings_.rti_preparation_iterations > 0) {
      if (plan_.has_working_set) sqp().warm_start_working_set(plan_.working_set);
      const auto& s = capped_solve(plan_.x, settings_.rti_preparation_iterations, plan_);
      prepared_iterations_ += s.iterations;
      if (s.status == SqpStatus::kSolved || s.status == SqpStatus::kIterationLimit) {
        take_plan(s);
        return s.objective;
      }
    }
    Scalar f;
    if (!nlp_.evaluate(plan_.x, f, scratch_c_) || !std::isfinite(f)) return std::numeric_limits<Scalar>::quiet_NaN();
    return f;
  }

  // The SQP of either mode (RTI: the one behind its iteration and cold start).
  Sqp_& sqp() {
    if constexpr (kMode == ControllerMode::kSqp) return engine_;
    else return engine_.sqp();
  }

  // The problem's alternative start (the sailboat: the tack), under its own
  // cap per call. A first offer starts from the problem's controls,
  // simulated from x0, with the plan's multipliers (the costates of progress
  // and speed hardly depend on the board, and they save the sailboat's
  // worst step two iterations) and an empty working set. While the problem keeps
  // offering it, the next call continues from the alternative's last iterate
  // instead: its controls simulated from the new x0, its own multipliers and
  // working set. Not shifted: the alternative is a manoeuvre that starts now
  // (a tack begun at this step), and so is the next offer. If the solve
  // converges to a lower objective than `objective` by more than
  // alternative_margin, it is returned for the caller to take as the plan
  // (valid until the next solve), else nullptr. Its iterations are added to
  // `iterations`.
  const typename Sqp_::Result* try_alternative(const StateVec& x0, const Params& p, Scalar objective,
                                               int& iterations) {
    Controls u{};
    const bool offered = nlp_.problem().alternative_guess(x0, p, u);
    const bool continued = offered && alternative_continues_;
    alternative_continues_ = false;
    if (!offered) return nullptr;
    const Plan<Nlp>& start = continued ? alternative_ : plan_;
    typename Nlp::Vector x = start.x;
    Nlp::state(x, 0) = x0;
    if (!continued)
      for (int i = 0; i < Nlp::kN; ++i) Nlp::control(x, i) = u[i];
    if (!nlp_.simulate(x)) return nullptr;
    if (continued) sqp().warm_start_working_set(alternative_.working_set);
    const auto& s = capped_solve(x, settings_.alternative_max_iterations, start);
    iterations += s.iterations;
    if (s.solved() && s.objective < objective - settings_.alternative_margin) return &s;
    if (s.status == SqpStatus::kSolved || s.status == SqpStatus::kIterationLimit) {
      alternative_.x = s.x;
      alternative_.y = s.y;
      alternative_.y_bound = s.y_bound;
      alternative_.working_set = sqp().working_set();
      alternative_continues_ = true;
    }
    return nullptr;
  }

  // The SQP from x with the multipliers of `start`, under a cap of its own
  // (the SQP's settings are restored after it).
  const typename Sqp_::Result& capped_solve(const typename Nlp::Vector& x, int cap, const Plan<Nlp>& start) {
    Sqp_& engine = sqp();
    BasicSqpSettings<Scalar> q = engine.settings();
    const int own_cap = q.max_iterations;
    q.max_iterations = cap;
    engine.set_settings(q);
    const auto& s = engine.solve(nlp_, x, start.y, start.y_bound);
    q.max_iterations = own_cap;
    engine.set_settings(q);
    return s;
  }

  // The solve s becomes the plan and r's status and residuals.
  void take(const typename Sqp_::Result& s, Result& r) {
    r.status = s.solved() ? ControlStatus::kConverged : ControlStatus::kIterationCap;
    r.kkt = s.kkt;
    take_plan(s);
  }
  void take_plan(const typename Sqp_::Result& s) {
    plan_.x = s.x;
    plan_.y = s.y;
    plan_.y_bound = s.y_bound;
    plan_.working_set = sqp().working_set();
    plan_.has_working_set = true;
    plan_usable_ = true;
  }

  // A cold plan: the problem's initial guess from x0 (controls at their
  // bounds' projection of zero if even that cannot be simulated: false).
  bool guess_plan(const StateVec& x0, const Params& p) {
    nlp_.data().x0 = x0;
    nlp_.data().parameters = p;
    plan_ = Plan<Nlp>{};
    alternative_continues_ = false;
    plan_usable_ = nlp_.initial_guess(plan_.x);
    if (plan_usable_) return true;
    for (int i = 0; i <= Nlp::kN; ++i) Nlp::state(plan_.x, i) = x0;
    for (int i = 0; i < Nlp::kN; ++i)
      Nlp::control(plan_.x, i) = ControlVec::Zero().cwiseMax(nlp_.data().u_lower[i]).cwiseMin(nlp_.data().u_upper[i]);
    return false;
  }

  static Engine make_engine(const Settings& s) {
    if constexpr (kMode == ControllerMode::kSqp) return Engine(sqp_settings(s));
    else return Engine(sqp_settings(s), s);
  }
  // kSqp: the per-call cap; kRti: the SQP's own limit, for the cold start.
  static BasicSqpSettings<Scalar> sqp_settings(const Settings& s) {
    BasicSqpSettings<Scalar> q = s.sqp;
    if (kMode == ControllerMode::kSqp) q.max_iterations = s.max_iterations;
    return q;
  }

  // Both modes start from a converged plan (as acados' RTI is initialised),
  // the SQP solved to its tolerances and its own iteration limit at the
  // first state: capped, the first step of a far start applies an iterate,
  // not the optimum's control. Kept unless it fails.
  void cold_start() {
    Sqp_& sqp = this->sqp();
    const BasicSqpSettings<Scalar> per_call = sqp.settings();
    sqp.set_settings(settings_.sqp);  // kSqp: its own limit, not the per-call cap
    const auto& r = sqp.solve(nlp_, plan_.x);
    sqp.set_settings(per_call);
    if (r.status == SqpStatus::kSolved || r.status == SqpStatus::kIterationLimit) take_plan(r);
  }

  // Finite, accepted by the problem, and the model evaluates at (x0, u_0 of
  // the plan); then x0 and p go to the NLP's data. False: r says why.
  bool accept_measurement(const StateVec& x0, const Params& p, Result& r) {
    if (!plausible(x0, p, r)) return false;
    Values<Scalar, P::kNx> xs;
    Values<Scalar, P::kNu> us;
    for (int k = 0; k < P::kNx; ++k) xs[k] = x0[k];
    for (int k = 0; k < P::kNu; ++k) us[k] = plan_.x[Nlp::control_index(0, k)];
    StageValues<P, Scalar> out;
    r.eval_status = evaluate_stage(nlp_.problem(), StageOf<P>{0, nlp_.dt(), p}, xs, us, out);
    if (r.eval_status != P::Status::kOk) {
      r.status = ControlStatus::kModelFailure;
      return false;
    }
    nlp_.data().x0 = x0;
    nlp_.data().parameters = p;
    return true;
  }
  // Finite and accepted by the problem (r: kBadMeasurement and why if not).
  bool plausible(const StateVec& x0, const Params& p, Result& r) const {
    r.status = ControlStatus::kBadMeasurement;
    r.eval_status = P::Status::kNonFinite;
    if (!x0.allFinite()) return false;
    for (const Scalar v : p)
      if (!std::isfinite(v)) return false;
    if constexpr (detail::ChecksMeasurement<P, StateVec>) {
      r.eval_status = nlp_.problem().check_measurement(x0, p);
      if (r.eval_status != P::Status::kOk) return false;
    }
    return true;
  }

  Result apply(Result& r) {
    r.u = Nlp::control(plan_.x, 0);
    r.safe = safe();
    plan_.has_working_set = true;
    plan_.shift(nlp_);
    return r;
  }
  Result fall_back(Result& r) {
    r.fallback = true;
    r.u = Nlp::control(plan_.x, 0).cwiseMax(nlp_.data().u_lower[0]).cwiseMin(nlp_.data().u_upper[0]);
    if (!r.u.allFinite()) r.u = ControlVec::Zero().cwiseMax(nlp_.data().u_lower[0]).cwiseMin(nlp_.data().u_upper[0]);
    r.safe = safe();
    plan_.shift(nlp_);
    return r;
  }

  // The plan's first control within its bounds, every planned state within its.
  bool safe() const {
    const auto& d = nlp_.data();
    const ControlVec u = Nlp::control(plan_.x, 0);
    if (!u.allFinite() || (u.array() < d.u_lower[0].array()).any() || (u.array() > d.u_upper[0].array()).any())
      return false;
    const Scalar tol = settings_.safety_tol;
    for (int i = 1; i <= Nlp::kN; ++i) {
      const StateVec xi = Nlp::state(plan_.x, i);
      if (!xi.allFinite() || (xi.array() < d.x_lower[i].array() - tol).any() ||
          (xi.array() > d.x_upper[i].array() + tol).any())
        return false;
    }
    return true;
  }

  Settings settings_;
  Nlp nlp_;
  Engine engine_;
  Plan<Nlp> plan_;
  // The alternative's last iterate (try_alternative); no storage for a
  // problem that proposes none.
  struct NoAlternative {};
  [[no_unique_address]] std::conditional_t<detail::ProposesAlternative<P, StateVec, Controls>, Plan<Nlp>, NoAlternative>
      alternative_;
  bool alternative_continues_ = false;  // the next offer continues from it
  bool plan_usable_ = false;  // the plan is a solve's or reset's guess, no failure since: the next start
  typename Nlp::ConVector scratch_c_ = Nlp::ConVector::Zero();  // RTI: advance_plan's constraint values
  int prepared_iterations_ = 0;      // RTI: the preparation's SQP iterations (the alternative's)
  bool prepared_alternative_ = false;  // RTI: the preparation took the alternative
};

}  // namespace sailopt
