// SPDX-License-Identifier: BSD-2-Clause
// Dense convex QP, sized at compile time, no heap.
//
//   minimize 1/2 x'Hx + g'x  s.t.  A x = b,  cl <= C x <= cu,  xl <= x <= xu
//
// H positive definite: Goldfarb-Idnani dual active-set method (Math. Prog.
// 27, 1983). The SQP's QPs are small, dense and strictly convex; the dual
// method starts from the unconstrained minimum -H^-1 g (dual feasible, no
// phase 1), adds one violated constraint at a time, the Cholesky factor
// doubles as the convexity test, and each working-set change costs O(n^2)
// with Givens updates.
//
// H only positive semidefinite (LPs, H = 0, included): proximal-point
// iterations (Rockafellar 1976), as DAQP does: x_{k+1} = argmin 1/2 x'Hx +
// g'x + eps/2 |x - x_k|^2 on the feasible set. Why this method: each
// subproblem is strictly convex with the same H + eps I, so the one
// Cholesky factor and the Goldfarb-Idnani machinery serve all of them, and
// only the linear term g - eps x_k changes, so each step is a re-solve of the
// last working set's KKT system plus a few working-set changes (warm start
// for free); for LPs it ends after finitely many steps, and on an unbounded
// problem x_{k+1} - x_k tends to a ray of descent, which is verified and
// reported as kUnbounded. Semidefiniteness is decided by pivoted Cholesky
// (semidefinite_tol); an indefinite H is kNonConvex. definite_only keeps the
// old contract (semidefinite H -> kNonConvex) for callers that convexify; a
// solver type of QpHessian::kDefinite has that contract for every solve and
// leaves the semidefinite machinery out of its code.
//
// Certified statuses: kOptimal only after the scaled KKT check on the
// original problem passes at the returned point (certify_tol, `certified`);
// kInfeasible only with a verified Farkas combination of the constraints;
// kUnbounded only with a verified ray. A run that ends without a verified
// outcome is repeated: warm -> cold -> cold with the proximal term (robust
// where H is ill-conditioned); otherwise the status says what is known
// (kIterationLimit, kNumericalFailure). A non-optimal status keeps the last
// run's iterate (x, multipliers, working set, its residuals) for inspection
// and as a warm start; only a solve that formed no iterate (invalid settings
// or data, an H that failed its factorisation) returns NaN, +inf residuals and
// an empty working set. Every loop pass (working-set change, re-solve,
// proximal step) counts toward max_iterations per run (at most three runs,
// reported as attempts), so a solve always returns. Invalid settings ->
// kInvalidSettings.
//
// Internally every two-sided row or bound becomes up to two one-sided
// constraints n'x >= b with n = sigma*row (sigma = +1 lower side, -1 upper
// side) and the Lagrangian is  1/2 x'Hx + g'x - sum u_j (n_j'x - b_j),  u_j >= 0
// for inequalities. Invariant (the "S-pair" of Goldfarb-Idnani): x minimises the
// objective on the working set W taken as equalities, with multipliers u.
// Factorisation: H = L L', J = L^-T Q, and L^-1 N_W = Q [R; 0] with R upper
// triangular (q x q, packed). Then H^-1 = J J' and, with d = J'n_p for a new
// constraint p, the primal step direction is z = J2 d2 (J2 = last n-q columns)
// and the dual direction r = R^-1 d1, which satisfy n_p = H z + N_W r.
//
// Published sign convention: H x + g + A'y_eq + C'y_ineq + y_bound = 0 with
// y = -sigma*u, so y <= 0 at a lower bound, >= 0 at an upper bound.
//
// Order of work: settings and input checks (NaN/inf in the read data ->
// kNumericalFailure; empty intervals, all-zero rows excluding 0 ->
// kInfeasible, each its own certificate); Cholesky (with definite_only
// before the input checks: a caller that convexifies learns first that H
// is not positive definite, kNonConvex); equalities and fixed
// rows/bounds forced in and never dropped, then the warm-start constraints,
// each only appended to the factors (no step of its own); the working-set KKT
// system solved once for x and u, negative multipliers dropped; then the
// Goldfarb-Idnani loop on the most violated constraint; Newton refinement on
// W; the certificate.
//
// Sizes: matrices beyond Eigen's EIGEN_STACK_ALLOCATION_LIMIT are stored as
// Eigen::Map over an owned std::array (QpMatrix), so any size whose indices
// fit an int compiles; such solvers and problems belong in static storage.
// The call stack of a solve stays below ~1 KiB; the workspace (J: n x n, R
// packed: n(n+1)/2, ~16 n-vectors) lives in the object.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "sailopt/core/probe.hpp"
#include "sailopt/core/settings.hpp"

namespace sailopt {

// Only kOptimal returns a solution. Every other status returns the last
// iterate, which is no solution (kUnbounded: a feasible point, the ray from
// QpSolver::ray()), or NaN where the solve formed none.
enum class QpStatus : unsigned char {
  kOptimal,           // x passed the scaled KKT check (certify_tol) on the original problem
  kInfeasible,        // a Farkas combination of the constraints was verified (certify_tol)
  kUnbounded,         // a feasible ray of descent was verified (ray_tol); H is PSD, not PD
  kNonConvex,         // H is indefinite beyond semidefinite_tol
  kIterationLimit,    // max_iterations loop passes reached
  kNumericalFailure,  // NaN/inf in the data, or no point passed the KKT check
  kInvalidSettings,   // a QpSettings field is NaN, negative or out of range
};

inline const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kUnbounded: return "unbounded";
    case QpStatus::kNonConvex: return "non_convex";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kNumericalFailure: return "numerical_failure";
    case QpStatus::kInvalidSettings: return "invalid_settings";
  }
  return "unknown";
}

// Fixed-size storage of a QP matrix or vector. Eigen refuses fixed-size
// objects beyond EIGEN_STACK_ALLOCATION_LIMIT (128 KiB by default:
// OBJECT_ALLOCATED_ON_STACK_IS_TOO_BIG), wherever they live. Up to that size
// this is the plain Eigen::Matrix; beyond it, an Eigen::Map over an owned
// std::array, which has the same interface (element access, blocks,
// assignment from any expression) and no size check. Such an object belongs in
// static storage (a global or a static local), never on the stack.
template <int kRows, int kCols, class Scalar = double>
struct QpStorage {  // a base, so that it exists before the Map that points into it
  alignas(16) std::array<Scalar, static_cast<std::size_t>(kRows) * kCols> data_{};
};
template <int kRows, int kCols, class Scalar = double>
class QpMappedMatrix : private QpStorage<kRows, kCols, Scalar>,
                       public Eigen::Map<Eigen::Matrix<Scalar, kRows, kCols>, Eigen::Aligned16> {
  using Store = QpStorage<kRows, kCols, Scalar>;
  using Base = Eigen::Map<Eigen::Matrix<Scalar, kRows, kCols>, Eigen::Aligned16>;

 public:
  QpMappedMatrix() : Store(), Base(Store::data_.data()) {}
  QpMappedMatrix(const QpMappedMatrix& other) : Store(other), Base(Store::data_.data()) {}
  QpMappedMatrix& operator=(const QpMappedMatrix& other) {
    Store::data_ = other.Store::data_;
    return *this;
  }
  template <typename Derived>
  QpMappedMatrix& operator=(const Eigen::DenseBase<Derived>& other) {
    Base::operator=(other);
    return *this;
  }
};

template <int kRows, int kCols, class Scalar = double>
inline constexpr bool kQpFitsEigenLimit =
    EIGEN_STACK_ALLOCATION_LIMIT == 0 ||
    static_cast<long long>(sizeof(Scalar)) * kRows * kCols <= EIGEN_STACK_ALLOCATION_LIMIT;

template <int kRows, int kCols, class Scalar = double>
using QpMatrix = std::conditional_t<kQpFitsEigenLimit<kRows, kCols, Scalar>, Eigen::Matrix<Scalar, kRows, kCols>,
                                    QpMappedMatrix<kRows, kCols, Scalar>>;

// The real size limits: every index (constraints, both sides, the packed
// triangle of R) fits an int. Memory is the practical limit: a solver takes
// about 8 (1.5 n^2 + 2 (me + mi + n) + 16 n) bytes, a problem 8 (n^2 + (me +
// mi) n + 2 (me + mi + n)) bytes (n = kVars; <150,0,200>: 0.3 MB and 0.5 MB).
template <int kVars, int kEq, int kIneq>
inline constexpr bool kQpSizeValid =
    kVars > 0 && kEq >= 0 && kIneq >= 0 && kEq <= kVars &&
    static_cast<long long>(kVars) * (kVars + 1) / 2 < 2147483647LL &&
    static_cast<long long>(kEq) + kIneq + kVars < 2147483647LL;

// Only the lower triangle of H is read (H is taken as symmetric). Infinite
// bounds (std::numeric_limits<double>::infinity()) mean "absent".
template <int kVars, int kEq, int kIneq, class Scalar = double>
struct QpProblem {
  static_assert(kQpSizeValid<kVars, kEq, kIneq>,
                "0 < kVars, 0 <= kEq <= kVars, 0 <= kIneq, and every index fits an int");
  QpMatrix<kVars, kVars, Scalar> H;   // n x n, symmetric positive semidefinite
  QpMatrix<kVars, 1, Scalar> g;       // n
  QpMatrix<kEq, kVars, Scalar> A;     // me x n
  QpMatrix<kEq, 1, Scalar> b;         // me
  QpMatrix<kIneq, kVars, Scalar> C;   // mi x n
  QpMatrix<kIneq, 1, Scalar> cl, cu;  // mi, cl <= cu
  QpMatrix<kVars, 1, Scalar> xl, xu;  // n, xl <= xu

  // The reset state: H = 0, g = 0, no bounds and no rows (each C row zero with
  // infinite sides, each A row 0 = 0). A problem in static storage starts
  // zero-filled, where an untouched bound of 0 fixes its variable at 0: after
  // clear() a caller sets only the data its problem has.
  void clear() {
    H.setZero();
    g.setZero();
    A.setZero();
    b.setZero();
    C.setZero();
    cl.setConstant(-std::numeric_limits<Scalar>::infinity());
    cu.setConstant(std::numeric_limits<Scalar>::infinity());
    xl.setConstant(-std::numeric_limits<Scalar>::infinity());
    xu.setConstant(std::numeric_limits<Scalar>::infinity());
  }
};

// The same problem in another scalar type, each value rounded to it (a
// double problem solved in float, or a float one checked in double).
template <int kVars, int kEq, int kIneq, class From, class To>
void convert_problem(const QpProblem<kVars, kEq, kIneq, From>& from, QpProblem<kVars, kEq, kIneq, To>& to) {
  to.H = from.H.template cast<To>();
  to.g = from.g.template cast<To>();
  to.A = from.A.template cast<To>();
  to.b = from.b.template cast<To>();
  to.C = from.C.template cast<To>();
  to.cl = from.cl.template cast<To>();
  to.cu = from.cu.template cast<To>();
  to.xl = from.xl.template cast<To>();
  to.xu = from.xu.template cast<To>();
}

// -1 active at the lower bound, +1 at the upper bound, 0 inactive. Fixed rows
// and bounds (cl == cu) are always reported active, with the sign of their
// multiplier (-1 when it is zero).
template <int kVars, int kIneq>
struct QpWorkingSet {
  std::array<signed char, kIneq> rows;
  std::array<signed char, kVars> bounds;
  void clear() {
    rows.fill(0);
    bounds.fill(0);
  }
};

// Infinity norms at the returned point: stationarity |Hx+g+A'y+C'y+yb|,
// feasibility = largest violation of any constraint (absolute), and
// complementarity = max |y_i| * |slack to the side y_i belongs to|.
template <class Scalar = double>
struct BasicQpKkt {
  Scalar stationarity, feasibility, complementarity;
};
using QpKkt = BasicQpKkt<double>;

template <int kVars, int kEq, int kIneq, class Scalar = double>
struct QpResult {
  QpStatus status;
  int iterations;  // loop passes of the run that gave the status (<= max_iterations)
  int attempts;    // runs made: warm, cold, cold with the proximal term (0 without a run)
  QpMatrix<kVars, 1, Scalar> x;
  QpMatrix<kEq, 1, Scalar> y_eq;
  QpMatrix<kIneq, 1, Scalar> y_ineq;
  QpMatrix<kVars, 1, Scalar> y_bound;
  QpWorkingSet<kVars, kIneq> working_set;
  BasicQpKkt<Scalar> kkt;
  Scalar objective;  // 1/2 x'Hx + g'x at x

  // The result of a solve that formed no iterate: NaN, infinite residuals,
  // an empty working set.
  void set_no_iterate() {
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN(), inf = std::numeric_limits<Scalar>::infinity();
    x.setConstant(nan);
    y_eq.setConstant(nan);
    y_ineq.setConstant(nan);
    y_bound.setConstant(nan);
    working_set.clear();
    kkt = {inf, inf, inf};
    objective = nan;
  }
};

namespace detail {
// A sum of products carried as s + c with error-free transformations
// (Ogita, Rump, Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput.
// 26, 2005, Algorithm 5.3 Dot2), accurate to eps |sum| + gamma_m^2 sum
// |terms| (their Proposition 5.5, gamma_m = m u / (1 - m u), u = eps / 2).
template <class Scalar>
struct Dot2 {
  Scalar s = 0.0, c = 0.0;
  void add(Scalar a, Scalar b) {
    const Scalar p = a * b, ep = std::fma(a, b, -p);
    const Scalar t = s + p, bp = t - s;
    c += (s - (t - bp)) + (p - bp) + ep;
    s = t;
  }
  Scalar value() const { return s + c; }
};
// gamma_m^2 of a Dot2 sum of at most m terms.
template <class Scalar>
constexpr Scalar dot2_gamma2(Scalar m) {
  const Scalar mu = m * std::numeric_limits<Scalar>::epsilon() / 2;
  return (mu / (1 - mu)) * (mu / (1 - mu));
}
}  // namespace detail

// The Hessians a solver type takes. kSemidefinite: any positive
// semidefinite H (singular H by the proximal-point iterations, LPs included;
// definite_only per solve). kDefinite: positive definite H only, every solve
// as with definite_only; the semidefinite test, the proximal loop and the ray
// check are not compiled in, so a caller that convexifies H itself (the SQP,
// the RTI controller) does not carry code it never runs (about 3.8 KB of
// Cortex-M7 flash per solver size).
enum class QpHessian : unsigned char { kSemidefinite, kDefinite };

// Probe: a profiling build's counter of each step (core/probe.hpp).
template <int kVars, int kEq, int kIneq, class Probe = NoProbe, QpHessian kHessian = QpHessian::kSemidefinite,
          class Scalar = double>
class QpSolver {
  static_assert(kQpSizeValid<kVars, kEq, kIneq>,
                "0 < kVars, 0 <= kEq <= kVars, 0 <= kIneq, and every index fits an int");
  static constexpr bool kProximal = kHessian == QpHessian::kSemidefinite;

 public:
  using Problem = QpProblem<kVars, kEq, kIneq, Scalar>;
  using Result = QpResult<kVars, kEq, kIneq, Scalar>;
  using WorkingSet = QpWorkingSet<kVars, kIneq>;
  using Vec = Eigen::Matrix<Scalar, kVars, 1>;

  // Solves qp; the result lives in the solver until the next solve.
  // warm_start: a working set (e.g. a previous result's) to start from.
  [[nodiscard]] const Result& solve(const Problem& qp, const BasicQpSettings<Scalar>& settings = {},
                                    const WorkingSet* warm_start = nullptr) {
    qp_ = &qp;
    set_ = settings;
    iterations_ = 0;
    attempts_ = 0;
    have_iterate_ = false;
    undetermined_ = false;
    if (!qp_settings_valid(settings)) return finish(QpStatus::kInvalidSettings);
    max_iterations_ = settings.max_iterations > 0 ? settings.max_iterations
                                                  : qp_auto_max_iterations(kVars, kEq, kIneq);
    // definite_only: the convexity test first, one (partial) Cholesky
    // factorisation, so that a caller that convexifies H and tries again
    // (the SQP) pays no input checks for a failed test; the first run goes
    // on with its factor. A non-finite H fails it (NaN and inf reach a pivot).
    have_cholesky_ = false;
    if (definite_only()) {
      prox_eps_ = 0.0;
      if (!cholesky()) return finish(hessian_finite() ? QpStatus::kNonConvex : QpStatus::kNumericalFailure);
      have_cholesky_ = true;
    }
    QpStatus status = check_inputs();
    if (status != QpStatus::kOptimal) return finish(status);
    // Runs until one ends with a verified outcome: warm (if given), cold,
    // then, after a numerical failure of the cold run, cold with the proximal
    // term (robust where H is ill-conditioned).
    // Each run has a budget of max_iterations; `iterations` reports the last
    // run's, `attempts` the runs.
    for (int attempt = warm_start != nullptr ? 0 : 1; attempt < 3; ++attempt) {
      iterations_ = 0;
      ++attempts_;
      status = run(attempt == 0 ? warm_start : nullptr, attempt == 2);
      if (status != QpStatus::kIterationLimit && status != QpStatus::kNumericalFailure) break;
      // After the cold run only a numerical failure of the plain method is
      // retried, and not one whose x the residual cannot pin down in the
      // working precision (the proximal term would not pin it either).
      if (attempt == 1 && (status == QpStatus::kIterationLimit || prox_eps_ > 0.0 || definite_only())) break;
      if (undetermined_) break;
    }
    return finish(status);
  }

  const Result& result() const { return result_; }

  // After a kUnbounded result: the verified ray d (|d|_inf = 1) along which
  // result().x + t d stays feasible for every t >= 0 and the objective falls
  // without bound (H d = 0, g'd < 0, to ray_tol): the last proximal step,
  // as descent_ray checked it; until the next solve.
  Vec ray() const
    requires(kProximal)
  {
    const Vec d = x_ - xc_;
    return d / d.template lpNorm<Eigen::Infinity>();
  }

 private:
  static constexpr int kRows = kEq + kIneq;    // general rows: A then C
  static constexpr int kCons = kRows + kVars;  // then the bounds
  static constexpr int kPacked = kVars * (kVars + 1) / 2;
  static constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  using Scope = typename Probe::Scope;

  bool definite_only() const { return !kProximal || set_.definite_only; }

  // Per-constraint state.
  static constexpr signed char kFree = 0;      // candidate for the dual loop
  static constexpr signed char kActive = 1;    // in the working set
  static constexpr signed char kSettled = 2;   // never a candidate (redundant, absent)

  // ---- constraint access: id in [0,kEq) A rows, [kEq,kRows) C rows, then bounds
  Scalar row_dot(int id, const Vec& v) const {
    if constexpr (kEq > 0) {
      if (id < kEq) return qp_->A.row(id).dot(v);
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return qp_->C.row(id - kEq).dot(v);
    }
    return v[id - kRows];
  }
  void add_row(int id, Scalar alpha, Vec& v) const {  // v += alpha * row(id)'
    if constexpr (kEq > 0) {
      if (id < kEq) {
        v += alpha * qp_->A.row(id).transpose();
        return;
      }
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) {
        v += alpha * qp_->C.row(id - kEq).transpose();
        return;
      }
    }
    v[id - kRows] += alpha;
  }
  Scalar lower_of(int id) const {
    if constexpr (kEq > 0) {
      if (id < kEq) return qp_->b[id];
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return qp_->cl[id - kEq];
    }
    return qp_->xl[id - kRows];
  }
  Scalar upper_of(int id) const {
    if constexpr (kEq > 0) {
      if (id < kEq) return qp_->b[id];
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return qp_->cu[id - kEq];
    }
    return qp_->xu[id - kRows];
  }
  bool is_equality(int id) const { return id < kEq || lower_of(id) == upper_of(id); }
  // One-sided form n'x >= rhs with n = sigma*row: rhs = sigma * (bound of that side).
  Scalar rhs(int id, int sigma) const { return sigma > 0 ? lower_of(id) : -upper_of(id); }
  // s = n'x - rhs (< 0: violated).
  Scalar slack(int id, int sigma) const { return sigma * row_dot(id, x_) - rhs(id, sigma); }
  // d = J' n for n = sigma*row(id). A general row is copied out first (a row
  // of the column-major A or C is strided), so that J'n is one product over
  // J's contiguous columns.
  void load_d(int id, int sigma) {
    const Scalar sg = sigma;
    if (id >= kRows) {
      d_ = sg * J_.row(id - kRows).transpose();
      return;
    }
    if constexpr (kEq > 0) {
      if (id < kEq) col_ = sg * qp_->A.row(id).transpose();
    }
    if constexpr (kIneq > 0) {
      if (id >= kEq) col_ = sg * qp_->C.row(id - kEq).transpose();
    }
    d_.noalias() = J_.transpose() * col_;
  }
  // C x at the current x, one product over C's contiguous columns, for the
  // scans of a dual-loop pass (working_set_drift, most_violated).
  void update_row_values() {
    if constexpr (kIneq > 0) cx_.noalias() = qp_->C * x_;
  }
  // row(id)'x at the x of the last update_row_values.
  Scalar row_value(int id) const {
    if constexpr (kIneq > 0) {
      if (id >= kEq && id < kRows) return cx_[id - kEq];
    }
    return row_dot(id, x_);
  }

  Scalar& rr(int i, int j) { return rpack_[static_cast<std::size_t>(j * (j + 1) / 2 + i)]; }
  Scalar rr(int i, int j) const { return rpack_[static_cast<std::size_t>(j * (j + 1) / 2 + i)]; }

  // out = H x with H symmetric, lower triangle read.
  void sym_mul(const Vec& x, Vec& out) const {
    const auto& H = qp_->H;
    out.setZero();
    for (int j = 0; j < kVars; ++j) {
      out[j] += H(j, j) * x[j];
      for (int i = j + 1; i < kVars; ++i) {
        out[i] += H(i, j) * x[j];
        out[j] += H(i, j) * x[i];
      }
    }
  }

  Scalar tol_dist() const { return set_.feasibility_tol * (1.0 + x_.template lpNorm<Eigen::Infinity>()); }

  // ---- set-up
  QpStatus check_inputs() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpChecks);
    const Problem& qp = *qp_;
    if (!hessian_finite()) return QpStatus::kNumericalFailure;
    if (!qp.g.allFinite() || !qp.A.allFinite() || !qp.b.allFinite() || !qp.C.allFinite())
      return QpStatus::kNumericalFailure;
    for (int id = 0; id < kCons; ++id) {
      const Scalar lo = lower_of(id), up = upper_of(id);
      if (std::isnan(lo) || std::isnan(up)) return QpStatus::kNumericalFailure;
    }
    QpStatus status = QpStatus::kOptimal;
    const Scalar ftol = set_.feasibility_tol;
    for (int id = 0; id < kCons; ++id) {
      const Scalar lo = lower_of(id), up = upper_of(id);
      norm_[static_cast<std::size_t>(id)] = 1.0;
      if (id < kRows) {
        const Scalar nrm = id < kEq ? row_norm_eq(id) : row_norm_ineq(id - kEq);
        if (!std::isfinite(nrm)) return QpStatus::kNumericalFailure;
        norm_[static_cast<std::size_t>(id)] = nrm;
        if (nrm == 0.0) {  // all-zero row: 0 must lie in [lo, up] (its own certificate)
          if (lo > ftol || up < -ftol) status = QpStatus::kInfeasible;
          continue;
        }
      }
      if (lo > up || lo == kInf || up == -kInf) status = QpStatus::kInfeasible;  // its own certificate
    }
    return status;
  }
  bool hessian_finite() const {
    for (int j = 0; j < kVars; ++j)  // only the lower triangle of H is read
      for (int i = j; i < kVars; ++i)
        if (!std::isfinite(qp_->H(i, j))) return false;
    return true;
  }
  // Absent (both sides infinite) and all-zero rows never take part.
  void reset_states() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpChecks);
    for (int id = 0; id < kCons; ++id) {
      const bool absent = lower_of(id) == -kInf && upper_of(id) == kInf;
      const bool zero = id < kRows && norm_[static_cast<std::size_t>(id)] == 0.0;
      state_[static_cast<std::size_t>(id)] = absent || zero ? kSettled : kFree;
    }
  }

  // One run of the method from scratch. H positive definite: Goldfarb-Idnani
  // on H. Otherwise (or with `proximal`), if H is semidefinite: proximal
  // point iterations on H + eps I (proximal_loop). Ends with the certificate.
  QpStatus run(const WorkingSet* warm_start, bool proximal) {
    q_ = 0;
    have_iterate_ = false;
    x_.setZero();
    u_.setZero();
    if constexpr (kProximal) {
      xc_.setZero();
      g_shift_.setZero();
    }
    prox_eps_ = 0.0;
    reset_states();
    if ((kProximal && proximal) || !factorize()) {
      if constexpr (kProximal) {
        if (set_.definite_only || !semidefinite()) return QpStatus::kNonConvex;
        prox_eps_ = proximal_eps();
        if (!factorize()) return QpStatus::kNumericalFailure;
      } else {
        return QpStatus::kNonConvex;
      }
    }
    {
      [[maybe_unused]] const Scope probe(ProbePoint::kQpFormJ);
      tmp_ = qp_->g;
      if constexpr (kProximal) tmp_ += g_shift_;
      x_.noalias() = J_.transpose() * tmp_;  // x0 = -H^-1 g = -J J' g
      tmp_ = x_;
      x_.noalias() = -J_ * tmp_;
    }
    have_iterate_ = true;
    QpStatus status = add_equalities();
    if (status == QpStatus::kOptimal && warm_start != nullptr) add_warm_start(*warm_start);
    if (status == QpStatus::kOptimal) status = solve_forced();
    if (status == QpStatus::kOptimal) status = dual_loop();
    if (status != QpStatus::kOptimal) return status;
    if constexpr (kProximal) {
      if (prox_eps_ > 0.0) return proximal_loop();
    }
    return certify_point();
  }
  Scalar row_norm_eq(int i) const {
    if constexpr (kEq > 0) return qp_->A.row(i).norm();
    (void)i;
    return 0.0;
  }
  Scalar row_norm_ineq(int i) const {
    if constexpr (kIneq > 0) return qp_->C.row(i).norm();
    (void)i;
    return 0.0;
  }

  // H = L L' (lower triangle of H; solve's convexity test may have left L
  // in J_ already), then J = L^-T, all in J_. False if not numerically
  // positive definite.
  bool factorize() {
    const bool factored = have_cholesky_;
    have_cholesky_ = false;
    if (!factored && !cholesky()) return false;
    invert_factor();
    return true;
  }
  bool cholesky() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpCholesky);
    const auto& H = qp_->H;
    // Left-looking, by columns: column j of L is H's minus L(j,k) times
    // column k of L for k < j, each an update of a contiguous column segment
    // (the same sums, in the same order, as the inner-product form).
    for (int j = 0; j < kVars; ++j) {
      const int len = kVars - j;
      J_.col(j).segment(j, len) = H.col(j).segment(j, len);
      J_(j, j) += prox_eps_;
      for (int k = 0; k < j; ++k) J_.col(j).segment(j, len) -= J_(j, k) * J_.col(k).segment(j, len);
      // H_jj - |l_j|^2, tested against H_jj (settings.hpp, hessian_pivot_tol).
      const Scalar djj = J_(j, j), hjj = H(j, j) + prox_eps_;
      if (!(hjj > 0.0) || !(djj > set_.hessian_pivot_tol * hjj)) return false;
      const Scalar ljj = std::sqrt(djj);
      J_(j, j) = ljj;
      for (int i = j + 1; i < kVars; ++i) J_(i, j) /= ljj;
    }
    return true;
  }
  void invert_factor() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpFormJ);
    // M = L^-1 column by column, forward substitution L m = e_j by columns of
    // L (contiguous updates; column j needs L's columns >= j only, so m
    // then overwrites column j): m_j = 1 / L_jj, m_i = -sum_k L_ik m_k / L_ii.
    for (int j = 0; j < kVars; ++j) {
      col_.segment(j, kVars - j).setZero();  // -sum_k L_ik m_k so far
      for (int k = j; k < kVars; ++k) {
        col_[k] = k == j ? 1.0 / J_(j, j) : col_[k] / J_(k, k);
        if (k + 1 < kVars) col_.segment(k + 1, kVars - k - 1) -= col_[k] * J_.col(k).segment(k + 1, kVars - k - 1);
      }
      J_.col(j).segment(j, kVars - j) = col_.segment(j, kVars - j);
    }
    // J = M' (upper triangular); clear the lower part.
    for (int j = 0; j < kVars; ++j)
      for (int i = j + 1; i < kVars; ++i) {
        J_(j, i) = J_(i, j);
        J_(i, j) = 0.0;
      }
  }

  Scalar h_abs_max() const {
    Scalar m = 0.0;
    for (int j = 0; j < kVars; ++j)
      for (int i = j; i < kVars; ++i) m = std::fmax(m, std::fabs(qp_->H(i, j)));
    return m;
  }
  // Semidefiniteness test by Cholesky with diagonal pivoting (in J_'s
  // storage, overwritten by factorize): H is semidefinite within
  // semidefinite_tol when, once the largest remaining pivot is below
  // semidefinite_tol * max|H_ij|, the remaining Schur complement S has no
  // entry above that (a semidefinite S has |S_ij| <= max_k S_kk); a pivot or
  // entry beyond it means a direction of negative curvature.
  bool semidefinite() {
    const auto& H = qp_->H;
    for (int j = 0; j < kVars; ++j)
      for (int i = j; i < kVars; ++i) J_(i, j) = J_(j, i) = H(i, j);
    const Scalar tol = set_.semidefinite_tol * h_abs_max();
    for (int k = 0; k < kVars; ++k) {
      int p = k;
      for (int i = k + 1; i < kVars; ++i)
        if (J_(i, i) > J_(p, p)) p = i;
      if (!(J_(p, p) > tol)) {
        for (int j = k; j < kVars; ++j)
          for (int i = k; i < kVars; ++i)
            if (!(std::fabs(J_(i, j)) <= tol)) return false;
        return true;
      }
      J_.row(k).swap(J_.row(p));
      J_.col(k).swap(J_.col(p));
      const Scalar l = std::sqrt(J_(k, k));
      for (int i = k + 1; i < kVars; ++i) J_(i, k) /= l;
      for (int j = k + 1; j < kVars; ++j)
        for (int i = j; i < kVars; ++i) J_(j, i) = J_(i, j) -= J_(i, k) * J_(j, k);
    }
    return true;  // full rank, only below hessian_pivot_tol
  }
  // eps of the proximal term: proximal_weight times the scale of H, or of g
  // for an LP (then one proximal step moves x by up to 1/proximal_weight).
  Scalar proximal_eps() const {
    const Scalar h = h_abs_max(), g = qp_->g.template lpNorm<Eigen::Infinity>();
    const Scalar s = h > 0.0 ? h : g;
    return set_.proximal_weight * (s > 0.0 ? s : 1.0);
  }

  // ---- working-set linear algebra
  // With d_ = J'n loaded: |d|^2 and |d2|^2 (components q..n-1).
  void d_norms(Scalar& dsq, Scalar& d2sq) const {
    dsq = 0.0;
    d2sq = 0.0;
    for (int j = 0; j < kVars; ++j) {
      const Scalar v = d_[j] * d_[j];
      dsq += v;
      if (j >= q_) d2sq += v;
    }
  }
  bool dependent(Scalar dsq, Scalar d2sq) const {
    return d2sq <= set_.dependency_tol * set_.dependency_tol * dsq;
  }
  // z = J2 d2 (primal direction).
  void primal_direction() {
    z_.setZero();
    for (int j = q_; j < kVars; ++j) z_ += d_[j] * J_.col(j);
  }
  // v[0..q) <- R^-1 v[0..q) (column-oriented back substitution).
  void solve_r(Vec& v) const {
    for (int j = q_ - 1; j >= 0; --j) {
      v[j] /= rr(j, j);
      for (int i = 0; i < j; ++i) v[i] -= rr(i, j) * v[j];
    }
  }
  // v[0..q) <- R^-T v[0..q).
  void solve_rt(Vec& v) const {
    for (int i = 0; i < q_; ++i) {
      Scalar s = v[i];
      for (int k = 0; k < i; ++k) s -= rr(k, i) * v[k];
      v[i] = s / rr(i, i);
    }
  }
  // r = R^-1 d1 (dual direction).
  void dual_direction() {
    for (int i = 0; i < q_; ++i) r_[i] = d_[i];
    solve_r(r_);
  }
  static void givens(Scalar a, Scalar b, Scalar& c, Scalar& s, Scalar& h) {
    h = std::hypot(a, b);
    c = a / h;
    s = b / h;
  }
  void rotate_cols(int a, int b, Scalar c, Scalar s) {  // [Ja Jb] <- [Ja Jb] G
    for (int i = 0; i < kVars; ++i) {
      const Scalar ja = J_(i, a), jb = J_(i, b);
      J_(i, a) = c * ja + s * jb;
      J_(i, b) = -s * ja + c * jb;
    }
  }
  // Append constraint (id, sigma) with multiplier u; d_ must hold J'n for the
  // current J. Rotations zero d[q+1..n-1] into d[q]: J <- J G, R(:,q) = d[0..q].
  void push_active(int id, int sigma, Scalar u) {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpPush);
    if (q_ < 0 || q_ >= kVars) return;  // unreachable: dependent normals are never pushed
    for (int j = kVars - 1; j > q_; --j) {
      if (d_[j] == 0.0) continue;
      Scalar c, s, h;
      givens(d_[j - 1], d_[j], c, s, h);
      d_[j - 1] = h;
      d_[j] = 0.0;
      rotate_cols(j - 1, j, c, s);
    }
    for (int i = 0; i <= q_; ++i) rr(i, q_) = d_[i];
    const auto q = static_cast<std::size_t>(q_);
    active_id_[q] = id;
    active_sigma_[q] = static_cast<signed char>(sigma);
    u_[q_] = u;
    state_[static_cast<std::size_t>(id)] = kActive;
    ++q_;
  }
  // Remove working-set entry k: shift R's columns left and restore the
  // triangle with rotations G_k..G_{q-2} on row pairs (m, m+1), applied to
  // J's column pairs in the same order (keeps J'N = [R; 0]).
  void drop_active(int k) {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpDrop);
    state_[static_cast<std::size_t>(active_id_[static_cast<std::size_t>(k)])] = kFree;
    for (int j = k; j < q_ - 1; ++j) {
      // column j takes old column j+1 (rows 0..j+1) with earlier rotations.
      for (int i = 0; i <= j + 1; ++i) col_[i] = rr(i, j + 1);
      for (int m = k; m < j; ++m) {
        const Scalar a = col_[m], b = col_[m + 1];
        col_[m] = rc_[m] * a + rs_[m] * b;
        col_[m + 1] = -rs_[m] * a + rc_[m] * b;
      }
      Scalar c, s, h;
      if (col_[j + 1] == 0.0) {
        c = 1.0;
        s = 0.0;
      } else {
        givens(col_[j], col_[j + 1], c, s, h);
        col_[j] = h;
      }
      rc_[j] = c;
      rs_[j] = s;
      for (int i = 0; i <= j; ++i) rr(i, j) = col_[i];
      const auto jj = static_cast<std::size_t>(j);
      active_id_[jj] = active_id_[jj + 1];
      active_sigma_[jj] = active_sigma_[jj + 1];
      u_[j] = u_[j + 1];
    }
    for (int m = k; m < q_ - 1; ++m)
      if (rs_[m] != 0.0) rotate_cols(m, m + 1, rc_[m], rs_[m]);
    --q_;
    u_[q_] = 0.0;
  }
  bool dropable(int j) const { return !is_equality(active_id_[static_cast<std::size_t>(j)]); }
  void clamp_multipliers() {
    for (int j = 0; j < q_; ++j)
      if (dropable(j) && u_[j] < 0.0) u_[j] = 0.0;
  }
  // Full step length t along (z, -r, +1): x += t z, u -= t r.
  void take_step(Scalar t, bool move_x) {
    if (move_x) x_ += t * z_;
    for (int j = 0; j < q_; ++j) u_[j] -= t * r_[j];
  }

  // One Newton step on the working set's KKT system (exact for a QP):
  //   H dx - N du = -rs, N'dx = e,  rs = Hx+g-N u, e = b_W - N'x.
  // With H = L L', J = L^-T Q, L^-1 N = Q1 R:  w1 = R^-T e, w2 = -J2' rs,
  //   dx = J1 w1 + J2 w2,  du = R^-1 (w1 + J1' rs).
  void kkt_correct() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpKktSolve);
    stationarity_residual(tmp_);
    newton_step();
  }
  // The same step with rs already in tmp_ (kkt_measure leaves it there);
  // accurate: the slacks in twice the working precision (Dot2).
  void newton_step(bool accurate = false) {
    d_.noalias() = J_.transpose() * tmp_;
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int id = active_id_[jj], sigma = active_sigma_[jj];
      r_[j] = -(accurate && id < kRows ? sigma * row_dot2(id, x_, sigma > 0 ? lower_of(id) : upper_of(id))
                                       : slack(id, sigma));
    }
    solve_rt(r_);
    z_.setZero();
    for (int j = 0; j < q_; ++j) z_ += r_[j] * J_.col(j);
    for (int j = q_; j < kVars; ++j) z_ -= d_[j] * J_.col(j);
    for (int j = 0; j < q_; ++j) r_[j] += d_[j];
    solve_r(r_);
    x_ += z_;
    for (int j = 0; j < q_; ++j) u_[j] += r_[j];
  }
  // out = (H + eps I) x + g - eps x_c - sum_W u_j n_j (eps = 0 unless proximal).
  void stationarity_residual(Vec& out) const {
    sym_mul(x_, out);
    out += qp_->g;
    if constexpr (kProximal) {
      if (prox_eps_ > 0.0) out += prox_eps_ * x_ + g_shift_;
    }
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      add_row(active_id_[jj], -active_sigma_[jj] * u_[j], out);
    }
  }
  // Scaled residual of the working-set KKT system (for accepting refinement);
  // leaves the stationarity residual in tmp_.
  Scalar kkt_measure() {
    stationarity_residual(tmp_);
    Scalar gscale = 1.0 + qp_->g.template lpNorm<Eigen::Infinity>();
    for (int j = 0; j < q_; ++j) gscale = std::fmax(gscale, std::fabs(u_[j]) * norm_[static_cast<std::size_t>(active_id_[static_cast<std::size_t>(j)])]);
    Scalar m = tmp_.template lpNorm<Eigen::Infinity>() / gscale;
    const Scalar xs = 1.0 + x_.template lpNorm<Eigen::Infinity>();
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int id = active_id_[jj];
      m = std::fmax(m, std::fabs(slack(id, active_sigma_[jj])) / (norm_[static_cast<std::size_t>(id)] * xs));
    }
    return m;
  }

  // ---- phases
  // The forced constraints (equalities, fixed rows/bounds, the warm start)
  // are only appended to the factors, J and R, with no primal or dual step
  // each: x and u are then solved for once, on the whole forced working set
  // (solve_forced), which is what the steps would reach, one by one. forced_
  // counts the working-set entries not yet solved for.
  // Equalities and fixed rows/bounds, with either sign (sigma = +1; u has
  // any sign), never dropped. One that depends on those before it is checked
  // at their minimiser: consistent -> settled, else infeasible (certified).
  QpStatus add_equalities() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpEqualities);
    forced_ = 0;
    for (int id = 0; id < kCons; ++id) {
      const auto ii = static_cast<std::size_t>(id);
      if (state_[ii] != kFree || !is_equality(id)) continue;
      load_d(id, 1);
      Scalar dsq, d2sq;
      d_norms(dsq, d2sq);
      if (dependent(dsq, d2sq)) {  // in the span of earlier equalities
        if (forced_ > 0) solve_working_set();
        const Scalar s0 = row_dot(id, x_) - lower_of(id);
        if (std::fabs(s0) > tol_dist() * norm_[ii]) {
          const int sigma = s0 > 0.0 ? -1 : 1;  // orient so that n'x - rhs < 0
          load_d(id, sigma);
          dual_direction();
          return infeasible_if_certified(id, sigma);
        }
        state_[ii] = kSettled;
        continue;
      }
      push_active(id, 1, 0.0);
      ++forced_;
    }
    return QpStatus::kOptimal;
  }

  // The warm-start constraints (any sign), appended as the equalities are.
  void add_warm_start(const WorkingSet& ws) {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpWarmStart);
    for (int id = kEq; id < kCons; ++id) {
      const auto ii = static_cast<std::size_t>(id);
      if (state_[ii] != kFree) continue;
      const signed char side =
          id < kRows ? ws.rows[static_cast<std::size_t>(id - kEq)] : ws.bounds[static_cast<std::size_t>(id - kRows)];
      int sigma = 0;
      if (side == -1 && lower_of(id) > -kInf) sigma = 1;
      if (side == 1 && upper_of(id) < kInf) sigma = -1;
      if (sigma == 0) continue;
      load_d(id, sigma);
      Scalar dsq, d2sq;
      d_norms(dsq, d2sq);
      if (dependent(dsq, d2sq)) continue;
      push_active(id, sigma, 0.0);
      ++forced_;
    }
  }
  // From the unconstrained minimum (u = 0), one Newton step on the working
  // set's KKT system is its solution (exact for a QP, up to rounding).
  void solve_working_set() {
    kkt_correct();
    forced_ = 0;
  }
  // x and u for the forced working set, then dual feasibility restored
  // (the warm start's inequalities may come out with negative multipliers).
  // The step from x0 leaves rounding relative to |x0 - x|, which is large
  // where x0 is far (an LP's x0 = -g / eps): then a second step, as the one
  // step per forced constraint used to start each from nearer.
  QpStatus solve_forced() {
    if (forced_ == 0) return QpStatus::kOptimal;
    solve_working_set();
    if (working_set_drift() > tol_dist()) kkt_correct();
    return restore_dual_feasibility(set_.multiplier_tol);
  }

  // Drop the most negative inequality multiplier (u_j |n_j| below -threshold
  // times the largest |u_j| |n_j|, at least 1) and re-solve on the smaller
  // working set, until none is left; then clamp the remaining ones to >= 0.
  // Restores the invariant after forced adds or a refinement step.
  QpStatus restore_dual_feasibility(Scalar threshold) {
    for (;;) {
      Scalar scale = 1.0;
      for (int j = 0; j < q_; ++j)
        scale = std::fmax(scale, std::fabs(u_[j]) * norm_[static_cast<std::size_t>(active_id_[static_cast<std::size_t>(j)])]);
      int k = -1;
      Scalar worst = -threshold * scale;
      for (int j = 0; j < q_; ++j) {
        if (!dropable(j)) continue;
        const Scalar v = u_[j] * norm_[static_cast<std::size_t>(active_id_[static_cast<std::size_t>(j)])];
        if (v < worst) {
          worst = v;
          k = j;
        }
      }
      if (k < 0) break;
      if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
      drop_active(k);
      ++iterations_;
      kkt_correct();
    }
    clamp_multipliers();
    return QpStatus::kOptimal;
  }

  // Largest distance by which the working set's constraints miss equality
  // (and the row values updated for most_violated).
  Scalar working_set_drift() {
    update_row_values();
    Scalar m = 0.0;
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int id = active_id_[jj], sigma = active_sigma_[jj];
      m = std::fmax(m, std::fabs(sigma * row_value(id) - rhs(id, sigma)) / norm_[static_cast<std::size_t>(id)]);
    }
    return m;
  }

  // Most violated free one-sided constraint by distance, at the row values
  // of the last working_set_drift; false if none.
  bool most_violated(int& id_out, int& sigma_out) const {
    Scalar best = tol_dist();
    id_out = -1;
    sigma_out = 1;
    for (int id = kEq; id < kCons; ++id) {
      if (state_[static_cast<std::size_t>(id)] != kFree) continue;
      const Scalar v = row_value(id);
      const Scalar inv = 1.0 / norm_[static_cast<std::size_t>(id)];
      const Scalar lo = (lower_of(id) - v) * inv, up = (v - upper_of(id)) * inv;
      if (lo > best) {
        best = lo;
        id_out = id;
        sigma_out = 1;
      }
      if (up > best) {
        best = up;
        id_out = id;
        sigma_out = -1;
      }
    }
    return id_out >= 0;
  }

  // Goldfarb-Idnani: bring violated constraints in one at a time.
  QpStatus dual_loop() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpDualLoop);
    bool refined = false;
    for (;;) {
      // Steps along z keep N_W'x = b_W only up to rounding (~eps*sqrt(cond H)
      // per step); once the drift exceeds the tolerance, re-solve the
      // working-set KKT system, or constraints dependent on W look violated.
      if (working_set_drift() > tol_dist()) {
        if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
        ++iterations_;  // a re-solve is a loop pass: counted, so the loop ends
        kkt_correct();
        clamp_multipliers();
        update_row_values();
      }
      int id = -1, sigma = 1;
      if (!most_violated(id, sigma)) {
        if (refined || set_.refinement_steps <= 0) return QpStatus::kOptimal;
        refine();
        refined = true;
        // Multipliers that were ~0 may come out slightly negative: clamp
        // those, drop clearly negative ones, then re-check feasibility.
        const QpStatus status = restore_dual_feasibility(set_.refinement_sign_tol);
        if (status != QpStatus::kOptimal) return status;
        continue;
      }
      refined = false;
      const QpStatus status = add_violated(id, sigma);
      if (status != QpStatus::kOptimal) return status;
    }
  }

  QpStatus add_violated(int id, int sigma) {
    const Scalar nrm_p = norm_[static_cast<std::size_t>(id)];
    Scalar up = 0.0;  // multiplier of p, grown by partial steps
    bool corrected = false;
    for (;;) {
      if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
      load_d(id, sigma);
      Scalar dsq, d2sq;
      d_norms(dsq, d2sq);
      const bool dep = dependent(dsq, d2sq);
      dual_direction();
      // Ratio test: largest dual step keeping the dropable multipliers >= 0.
      int k = -1;
      Scalar t1 = kInf, rk = 0.0;
      for (int j = 0; j < q_; ++j) {
        if (!dropable(j)) continue;
        const Scalar rj = r_[j];
        if (!(rj * norm_[static_cast<std::size_t>(active_id_[static_cast<std::size_t>(j)])] >
              set_.multiplier_tol * nrm_p))
          continue;
        const Scalar t = u_[j] / rj;
        if (t < t1 || (t == t1 && rj > rk)) {
          t1 = t;
          k = j;
          rk = rj;
        }
      }
      if (dep) {
        // n_p is in span(N_W): no primal move can reduce its violation. With
        // nothing to drop the problem is infeasible, unless the violation is
        // only the rounding left in N_W'x = b_W: re-solve on W and look again.
        if (k < 0) {
          if (corrected) return infeasible_if_certified(id, sigma);
          kkt_correct();
          clamp_multipliers();
          corrected = true;
          ++iterations_;
          if (slack(id, sigma) >= -tol_dist() * nrm_p) return QpStatus::kOptimal;  // p holds: go on
          continue;
        }
        take_step(t1, false);
        up += t1;
        u_[k] = 0.0;
        clamp_multipliers();
        drop_active(k);
        ++iterations_;
        continue;
      }
      primal_direction();
      const Scalar s = slack(id, sigma);
      const Scalar t2 = s < 0.0 ? -s / d2sq : 0.0;  // z'n_p = |d2|^2
      if (k < 0 || t2 <= t1) {  // full step: p joins the working set
        take_step(t2, true);
        up += t2;
        clamp_multipliers();
        push_active(id, sigma, up);
        ++iterations_;
        return QpStatus::kOptimal;
      }
      take_step(t1, true);  // partial step: constraint k leaves
      up += t1;
      u_[k] = 0.0;
      clamp_multipliers();
      drop_active(k);
      ++iterations_;
    }
  }

  // With d_ = J'n_p and r_ = R^-1 d1 loaded for a violated constraint p that
  // depends on W: n_p = N_W r. Farkas: lambda_p = 1, lambda_j = -r_j (>= 0 for
  // inequalities, any sign for equalities) combine the one-sided constraints
  // n'x >= rhs into w'x >= beta. Verified here from the data: infeasible when
  // the normals cancel, |w|_1 <= certify_tol * sum |lambda_k| |n_k|_1, and the
  // gap beta exceeds both its rounding (certify_tol * sum |lambda_k rhs_k|)
  // and what |w| could reach within |x|_inf <= (1 + |x_k|) / certify_tol.
  // Otherwise the claim is unproven: kNumericalFailure.
  QpStatus infeasible_if_certified(int id, int sigma) {
    tmp_.setZero();
    Scalar beta = 0.0, scale_w = 0.0, scale_b = 0.0;
    auto add = [&](int cid, int csigma, Scalar lambda) {
      add_row(cid, csigma * lambda, tmp_);
      const Scalar r = rhs(cid, csigma);
      beta += lambda * r;
      scale_w += std::fabs(lambda) * row_abs_sum(cid);
      scale_b += std::fabs(lambda * r);
    };
    add(id, sigma, 1.0);
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const Scalar lambda = dropable(j) ? std::fmax(0.0, -r_[j]) : -r_[j];
      if (lambda != 0.0) add(active_id_[jj], active_sigma_[jj], lambda);
    }
    const Scalar tol = set_.certify_tol, w1 = tmp_.template lpNorm<1>();
    const Scalar reach = w1 * (1.0 + x_.template lpNorm<Eigen::Infinity>()) / tol;
    const bool ok = w1 <= tol * scale_w && beta > tol * scale_b + reach;
    return ok ? QpStatus::kInfeasible : QpStatus::kNumericalFailure;
  }
  Scalar row_abs_sum(int id) const {  // |row|_1
    if constexpr (kEq > 0) {
      if (id < kEq) return qp_->A.row(id).template lpNorm<1>();
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return qp_->C.row(id - kEq).template lpNorm<1>();
    }
    return 1.0;
  }
  Scalar row_abs_dot(int id, const Vec& v) const {  // sum_j |row_j v_j|
    if constexpr (kEq > 0) {
      if (id < kEq) return qp_->A.row(id).cwiseAbs().dot(v.cwiseAbs());
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return qp_->C.row(id - kEq).cwiseAbs().dot(v.cwiseAbs());
    }
    return std::fabs(v[id - kRows]);
  }

  // Proximal point (Rockafellar 1976): x_{k+1} minimises
  //   1/2 x'Hx + g'x + eps/2 |x - x_k|^2  on the feasible set,
  // a strictly convex QP with H + eps I (factorised once) whose linear term
  // g - eps x_k is the only change: each step re-solves the last working
  // set's KKT system (kkt_correct), drops negative multipliers and adds
  // violated constraints. x_{k+1} - x_k -> 0 at a solution (the original
  // stationarity residual is eps |x_{k+1} - x_k|), and tends to a fixed ray
  // when the problem is unbounded. Ends on the certificate, a verified ray,
  // or the iteration limit.
  QpStatus proximal_loop() {
    Scalar last_step = kInf;
    for (;;) {
      fill_result(result_);
      // Past the certificate, steps go on while they shrink (each costs a
      // re-solve and cuts the error by ~eps / (eps + lambda)) down to
      // feasibility_tol: the certificate bounds the residual, not x's error.
      const Scalar step = (x_ - xc_).template lpNorm<Eigen::Infinity>();
      const bool settled = !(step > tol_dist()) || !(step < last_step) || iterations_ >= max_iterations_;
      last_step = step;
      if (settled && certified(result_) && determined(result_)) return QpStatus::kOptimal;
      if (descent_ray()) return QpStatus::kUnbounded;
      if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
      ++iterations_;
      xc_ = x_;
      g_shift_ = -prox_eps_ * xc_;
      kkt_correct();
      QpStatus status = restore_dual_feasibility(set_.multiplier_tol);
      if (status == QpStatus::kOptimal) status = dual_loop();
      if (status != QpStatus::kOptimal) return status;
    }
  }
  // Is d = (x_k+1 - x_k) / |.|_inf, from the feasible x_k+1, a ray of
  // unboundedness? H d = 0 and g'd < 0 (to ray_tol relative to |H|, |g|), and
  // every constraint with a finite side stays satisfied along it: A d = 0,
  // and row'd (d_i for a bound) moves only towards infinite sides.
  bool descent_ray() {
    // A ray certifies unboundedness only from a feasible point (result_ holds
    // x_): in float the proximal steps can leave x_ outside a bound by more
    // than the rounding, and a direction from there proves nothing.
    if (!constraints_certified(result_, set_.certify_tol)) return false;
    z_ = x_ - xc_;
    const Scalar m = z_.template lpNorm<Eigen::Infinity>();
    if (!(m > 0.0)) return false;
    z_ /= m;
    const Scalar tol = set_.ray_tol;
    sym_mul(z_, tmp_);
    if (!(tmp_.template lpNorm<Eigen::Infinity>() <= tol * h_abs_max())) return false;
    if (!(qp_->g.dot(z_) < -tol * qp_->g.template lpNorm<1>())) return false;
    for (int id = 0; id < kCons; ++id) {
      const Scalar v = row_dot(id, z_), t = tol * row_abs_sum(id);
      if (v > t && upper_of(id) < kInf) return false;
      if (v < -t && lower_of(id) > -kInf) return false;
    }
    return true;
  }

  // The end of a strictly convex run: the certificate decides.
  // The certificate bounds the residuals, not x's distance to the solution,
  // which is the residual's rounding times the inverse of the working set's
  // KKT matrix: far beyond certify_tol where H is tiny against g and the rows
  // (x is then fixed only by |H||x|, below the rounding of the other terms),
  // and there a multiplier's sign can hide below the rounding too. A Newton
  // step on W from the residual in twice the precision measures both. A point
  // it would not move beyond certify_tol (1 + |x|) is kept as it is (unless a
  // multiplier turns negative: that constraint leaves W and the dual loop
  // goes on) and certified; otherwise, or if the certificate fails, the step
  // is taken (iterative refinement with extra-precise residuals) and the
  // point measured again. Each step cuts the distance by about eps times the
  // KKT matrix's condition (H = 1e-60 I against unit rows: from 1e27 out to
  // the solution in three steps); a point that has not settled within
  // kAccurateSteps (and the drops among them) is no solution.
  QpStatus certify_point() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpCertify);
    constexpr int kAccurateSteps = 8;
    fill_result(result_);
    for (int it = 0; it <= kAccurateSteps; ++it) {
      for (int i = 0; i < kVars; ++i) tmp_[i] = stationarity_dot2(result_, i);
      x_save_ = x_;
      u_save_ = u_;
      newton_step(true);
      const Scalar scale = 1.0 + x_save_.template lpNorm<Eigen::Infinity>();
      if (!(z_.template lpNorm<Eigen::Infinity>() > set_.certify_tol * scale)) {
        int k = -1;  // the most negative refined multiplier
        for (int j = 0; j < q_; ++j)
          if (dropable(j) && u_[j] < 0.0 && (k < 0 || u_[j] < u_[k])) k = j;
        if (k >= 0) {
          const QpStatus status = drop_and_continue(k);
          if (status != QpStatus::kOptimal) return status;
          fill_result(result_);
          continue;
        }
        if (certified(result_)) {
          x_ = x_save_;  // the certified point, unchanged
          u_ = u_save_;
          undetermined_ = !determined(result_);
          return undetermined_ ? QpStatus::kNumericalFailure : QpStatus::kOptimal;
        }
      }
      clamp_multipliers();
      fill_result(result_);
      if (!result_.x.allFinite()) return QpStatus::kNumericalFailure;
    }
    undetermined_ = true;
    return QpStatus::kNumericalFailure;
  }
  // After certified(res) passed: is x pinned down to certify_tol (1 + |x|)
  // by what the residual can show? Its rounding (per component, Dot2's bound
  // eps |r| + gamma^2 terms_i, the terms in z_ as certified() leaves them)
  // reaches x through |H^-1|_2 = |J|_2^2 <= |J|_1 |J|_inf (the reduced
  // Hessian's inverse on W is no larger; with the proximal term, that of
  // H + eps I). Where H is tiny against g and the rows, x is undetermined in
  // the working precision: no solution.
  bool determined(const Result& res) const {
    constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
    Scalar sq = 0.0;
    for (int i = 0; i < kVars; ++i) {
      const Scalar d = kEps * res.kkt.stationarity + kDot2Gamma2 * z_[i];
      sq += d * d;
    }
    const Scalar scale = 1.0 + res.x.template lpNorm<Eigen::Infinity>();
    const Scalar inverse_norm = J_.cwiseAbs().colwise().sum().maxCoeff() * J_.cwiseAbs().rowwise().sum().maxCoeff();
    return inverse_norm * std::sqrt(sq) <= set_.certify_tol * scale;
  }
  // W without its entry k (a multiplier of the wrong sign), then the dual loop.
  QpStatus drop_and_continue(int k) {
    if (iterations_ >= max_iterations_) return QpStatus::kIterationLimit;
    drop_active(k);
    ++iterations_;
    kkt_correct();
    const QpStatus status = restore_dual_feasibility(set_.multiplier_tol);
    return status == QpStatus::kOptimal ? dual_loop() : status;
  }

  // The scaled KKT check on the original problem (H, g, no proximal term),
  // each residual relative to the magnitude of the data it is made of:
  //  stationarity |Hx + g + A'y + C'y + y_b|_inf <= tol * |s|_inf with
  //    s = |H||x| + |g| (componentwise). The constraint terms are left out of
  //    the scale on purpose: at a solution they sum to -(Hx + g), and terms
  //    much larger than that cancel (nearly dependent active rows with huge
  //    multipliers), which is exactly when the point cannot be trusted;
  //  each side lo <= row'x (<= up): violation <= tol * (|side| + |row|_1), and
  //    for a nonzero multiplier also |row'x - side| within that. The scale is
  //    the data's (x of unit size), never |row||x|: a wrong x far out would
  //    otherwise widen its own allowance.
  // Each residual is computed in the working precision, so its rounding must
  // fit in the tolerance as well: first the plain sums with a bound on their rounding;
  // where that bound alone is what fails, the sums again in twice the working
  // precision (Dot2), whose rounding is eps |sum| + (m eps)^2 sum |terms|.
  bool certified(const Result& res) {
    const Scalar tol = set_.certify_tol;
    if (!res.x.allFinite() || !std::isfinite(res.objective)) return false;
    return stationarity_certified(res, tol) && constraints_certified(res, tol);
  }
  bool stationarity_certified(const Result& res, Scalar tol) {
    const Problem& qp = *qp_;
    col_.setZero();  // s
    const auto& H = qp.H;
    for (int j = 0; j < kVars; ++j) {
      col_[j] += std::fabs(H(j, j) * res.x[j]);
      for (int i = j + 1; i < kVars; ++i) {
        col_[i] += std::fabs(H(i, j) * res.x[j]);
        col_[j] += std::fabs(H(i, j) * res.x[i]);
      }
    }
    col_ += qp.g.cwiseAbs();
    const Scalar limit = tol * col_.template lpNorm<Eigen::Infinity>();
    if (!(res.kkt.stationarity <= limit)) return false;
    // Every term of the residual: |s| + |A'||y| + |C'||y| + |y_b|.
    z_ = col_ + res.y_bound.cwiseAbs();
    if constexpr (kEq > 0) z_.noalias() += qp.A.cwiseAbs().transpose() * res.y_eq.cwiseAbs();
    if constexpr (kIneq > 0) z_.noalias() += qp.C.cwiseAbs().transpose() * res.y_ineq.cwiseAbs();
    constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
    if (res.kkt.stationarity + kSumTerms * kEps * z_.template lpNorm<Eigen::Infinity>() <= limit) return true;
    for (int i = 0; i < kVars; ++i) {
      const Scalar r = stationarity_dot2(res, i);
      if (!(std::fabs(r) * (1.0 + kEps) + kDot2Gamma2 * z_[i] <= limit)) return false;
    }
    return true;
  }
  bool constraints_certified(const Result& res, Scalar tol) const {
    for (int id = 0; id < kCons; ++id) {
      const Scalar lo = lower_of(id), up = upper_of(id), y = multiplier_of(res, id);
      const bool lower = lo > -kInf, upper = up < kInf;
      if (!lower && !upper) continue;
      const Scalar v = row_dot(id, res.x), unit = row_abs_sum(id);
      const Scalar lo_tol = tol * (std::fabs(lo) + unit), up_tol = tol * (std::fabs(up) + unit);
      auto holds = [&](Scalar value) {  // lo - value <= lo_tol, value - up <= up_tol, and the active side
        if (lower && !(lo - value <= lo_tol)) return false;
        if (upper && !(value - up <= up_tol)) return false;
        if (y < 0.0 && !(value - lo <= lo_tol)) return false;
        return !(y > 0.0 && !(up - value <= up_tol));
      };
      if (id >= kRows) {  // a bound: v = x_i exactly
        if (!holds(v)) return false;
        continue;
      }
      constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
      const Scalar terms = row_abs_dot(id, res.x), rounding = kVars * kEps * terms;
      if (holds(v - rounding) && holds(v + rounding)) continue;
      const Scalar v2 = row_dot2(id, res.x, 0.0), rounding2 = kEps * std::fabs(v2) + kDot2Gamma2 * terms;
      if (!holds(v2 - rounding2) || !holds(v2 + rounding2)) return false;
    }
    return true;
  }
  // Sums in twice the working precision (detail::Dot2). kSumTerms bounds
  // the terms of every sum here: a stationarity component's n + rows + 2,
  // a row's n + 1.
  static constexpr Scalar kSumTerms = kVars + kRows + 2;
  static constexpr Scalar kDot2Gamma2 = detail::dot2_gamma2<Scalar>(kSumTerms);
  using Dot2 = detail::Dot2<Scalar>;
  Scalar stationarity_dot2(const Result& res, int i) const {  // (Hx + g + A'y + C'y + y_b)_i
    const Problem& qp = *qp_;
    Dot2 sum;
    for (int j = 0; j < kVars; ++j) sum.add(j < i ? qp.H(i, j) : qp.H(j, i), res.x[j]);  // lower triangle
    sum.add(qp.g[i], 1.0);
    // A zero multiplier's term adds exactly nothing: skipped.
    if constexpr (kEq > 0)
      for (int k = 0; k < kEq; ++k)
        if (res.y_eq[k] != 0.0) sum.add(qp.A(k, i), res.y_eq[k]);
    if constexpr (kIneq > 0)
      for (int k = 0; k < kIneq; ++k)
        if (res.y_ineq[k] != 0.0) sum.add(qp.C(k, i), res.y_ineq[k]);
    sum.add(res.y_bound[i], 1.0);
    return sum.value();
  }
  Scalar row_dot2(int id, const Vec& v, Scalar side) const {  // row(id)'v - side for a general row
    Dot2 sum;
    sum.add(-side, 1.0);
    if constexpr (kEq > 0) {
      if (id < kEq) {
        for (int j = 0; j < kVars; ++j) sum.add(qp_->A(id, j), v[j]);
        return sum.value();
      }
    }
    if constexpr (kIneq > 0)
      for (int j = 0; j < kVars; ++j) sum.add(qp_->C(id - kEq, j), v[j]);
    return sum.value();
  }
  static Scalar multiplier_of(const Result& res, int id) {
    if constexpr (kEq > 0) {
      if (id < kEq) return res.y_eq[id];
    }
    if constexpr (kIneq > 0) {
      if (id < kRows) return res.y_ineq[id - kEq];
    }
    return res.y_bound[id - kRows];
  }

  // Newton refinement on the final working set; keep a step only if the
  // scaled KKT residual drops (signs are restored by the caller).
  void refine() {
    [[maybe_unused]] const Scope probe(ProbePoint::kQpRefine);
    Scalar m0 = kkt_measure();
    for (int it = 0; it < set_.refinement_steps; ++it) {
      if (m0 == 0.0) return;
      x_save_ = x_;
      u_save_ = u_;
      newton_step();  // from the residual kkt_measure left in tmp_
      const Scalar m1 = kkt_measure();
      if (!(m1 < m0)) {
        x_ = x_save_;
        u_ = u_save_;
        return;
      }
      m0 = m1;
    }
  }

  // ---- result
  // kOptimal's point was filled and certified by the run; another status
  // keeps the run's last iterate, or NaN where no run formed one.
  const Result& finish(QpStatus status) {
    Result& res = result_;
    res.status = status;
    res.iterations = iterations_;
    res.attempts = attempts_;
    if (status == QpStatus::kOptimal) return res;
    if (have_iterate_) {
      fill_result(res);
      return res;
    }
    res.set_no_iterate();
    return res;
  }

  // The current iterate in the published form: x, y = -sigma u, the working
  // set, the objective and the (absolute) KKT residuals.
  void fill_result(Result& res) {
    res.working_set.clear();
    res.y_eq.setZero();
    res.y_ineq.setZero();
    res.y_bound.setZero();
    res.x = x_;
    for (int j = 0; j < q_; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int id = active_id_[jj];
      const int sigma = active_sigma_[jj];
      const Scalar y = -sigma * u_[j];  // published sign convention
      const signed char side =
          is_equality(id) ? static_cast<signed char>(y > 0.0 ? 1 : -1) : static_cast<signed char>(-sigma);
      if (id < kEq) {
        res.y_eq[id] = y;
      } else if (id < kRows) {
        res.y_ineq[id - kEq] = y;
        res.working_set.rows[static_cast<std::size_t>(id - kEq)] = side;
      } else {
        res.y_bound[id - kRows] = y;
        res.working_set.bounds[static_cast<std::size_t>(id - kRows)] = side;
      }
    }
    // Fixed rows/bounds skipped as redundant are still at their value.
    for (int id = kEq; id < kCons; ++id) {
      if (state_[static_cast<std::size_t>(id)] == kActive || !is_equality(id)) continue;
      if (!(lower_of(id) > -kInf)) continue;
      if (id < kRows)
        res.working_set.rows[static_cast<std::size_t>(id - kEq)] = -1;
      else
        res.working_set.bounds[static_cast<std::size_t>(id - kRows)] = -1;
    }
    compute_kkt(res);
  }

  void compute_kkt(Result& res) {
    const Problem& qp = *qp_;
    sym_mul(res.x, tmp_);
    res.objective = 0.5 * res.x.dot(tmp_) + qp.g.dot(res.x);
    tmp_ += qp.g;
    if constexpr (kEq > 0) tmp_.noalias() += qp.A.transpose() * res.y_eq;
    if constexpr (kIneq > 0) tmp_.noalias() += qp.C.transpose() * res.y_ineq;
    tmp_ += res.y_bound;
    res.kkt.stationarity = tmp_.template lpNorm<Eigen::Infinity>();
    Scalar feas = 0.0, comp = 0.0;
    for (int id = 0; id < kCons; ++id) {
      const Scalar v = row_dot(id, res.x), lo = lower_of(id), up = upper_of(id);
      feas = std::fmax(feas, std::fmax(lo - v, v - up));
      const Scalar y = id < kEq ? res.y_eq[id] : id < kRows ? res.y_ineq[id - kEq] : res.y_bound[id - kRows];
      if (y < 0.0) comp = std::fmax(comp, -y * std::fabs(v - lo));
      if (y > 0.0) comp = std::fmax(comp, y * std::fabs(up - v));
    }
    res.kkt.feasibility = feas;
    res.kkt.complementarity = comp;
  }

  const Problem* qp_ = nullptr;
  BasicQpSettings<Scalar> set_{};
  int max_iterations_ = 0;
  int iterations_ = 0;
  int attempts_ = 0;
  bool have_iterate_ = false;  // a run has formed x (the result keeps it whatever the status)
  bool undetermined_ = false;  // certify_point: x cannot be pinned down in working precision (not retried)
  int q_ = 0;  // working-set size
  int forced_ = 0;  // entries appended by add_equalities/add_warm_start, not yet solved for
  QpMatrix<kVars, kVars, Scalar> J_;              // L^-T Q, n x n
  std::array<Scalar, kPacked> rpack_{};    // R, q x q upper triangular, column-packed
  Vec x_, u_;          // iterate; multipliers u_[0..q) of the working set (GI sign, >= 0)
  Vec d_, z_, r_;      // J'n_p (n), primal direction (n), dual direction (q)
  Vec tmp_, col_;      // scratch (n)
  QpMatrix<kIneq, 1, Scalar> cx_;  // C x (update_row_values)
  Vec rc_, rs_;        // Givens cosines/sines of a drop (n-1)
  Vec x_save_, u_save_;
  struct NoProximalTerm {};  // a kDefinite solver has none
  using ProximalVec = std::conditional_t<kProximal, Vec, NoProximalTerm>;
  [[no_unique_address]] ProximalVec xc_, g_shift_;  // proximal centre x_k and the linear term -eps x_k
  Scalar prox_eps_ = 0.0;  // eps of the proximal term, 0 when H is definite
  bool have_cholesky_ = false;  // J_ holds H's Cholesky factor L (solve's definite_only test)
  std::array<int, kVars> active_id_{};
  std::array<signed char, kVars> active_sigma_{};
  std::array<signed char, kCons> state_{};
  std::array<Scalar, kCons> norm_{};  // 2-norm of each row (1 for bounds)
  Result result_{};
};

}  // namespace sailopt
