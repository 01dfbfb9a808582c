// The direct multiple-shooting NLPs of paper sections III-V.
//
// Decision vector (section III-A): x = (z0, q0, z1, q1, ..., z_{N-1}, q_{N-1}, zN),
// 7N + 5 entries, each z a state (1) and each q a control (3).
//   equalities   continuity  x_RK4(dt; z_i, q_i) - z_{i+1} = 0,  5N rows
//                initial value p_{z,0} = 0 (29)/(40), then periodicity
//                (30)-(31) for the close-hauled run, (41)-(44) for the tack
//   bounds       |omega_i| <= omega_l, |alpha_i| <= phi_l, |gamma_i| <= phi_l
//                (33)/(47) with erratum E3; the terminal rows are the i = N bound
//   objective    -v_{z,x,N} (32) close-hauled; -p_{z,x,N} (45) tack (erratum E2)
// The problem meets the dense-NLP interface of nlp.hpp; condensed.hpp adds
// the structure-exploiting QP the SQP uses.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "sailopt/models/sailboat/model.hpp"
#include "sailopt/models/sailboat/step_derivatives.hpp"

namespace sailopt {

enum class Manoeuvre : unsigned char { kCloseHauled, kTack };

template <int kIntervals, Manoeuvre kManoeuvre>
class ShootingOcp {
  static_assert(kIntervals >= 1, "multiple shooting needs at least one interval");

 public:
  static constexpr int kN = kIntervals;
  static constexpr Manoeuvre kKind = kManoeuvre;
  static constexpr int kStride = kStepInputs;  // one (z_i, q_i) block
  static constexpr int kVars = kStride * kN + kStateDim;
  static constexpr int kContinuity = kStateDim * kN;
  static constexpr int kBoundary = 2 + (kManoeuvre == Manoeuvre::kCloseHauled ? 3 : 4);
  static constexpr int kEq = kContinuity + kBoundary;
  static constexpr int kIneq = 0;  // every path constraint of (33)/(47) is a bound
  static constexpr int kCons = kEq + kIneq;

  using Vector = Eigen::Matrix<double, kVars, 1>;
  using ConVector = Eigen::Matrix<double, kCons, 1>;
  using IneqVector = Eigen::Matrix<double, kIneq, 1>;
  using Jacobian = Eigen::Matrix<double, kCons, kVars>;
  using Hessian = Eigen::Matrix<double, kVars, kVars>;

  static constexpr int state_index(int i, int component) { return kStride * i + component; }
  static constexpr int control_index(int i, int component) {
    return kStride * i + kStateDim + component;
  }

  // A linear boundary row: sign_a x[a] + sign_b x[b] (b < 0: one term only).
  struct LinearRow {
    int a;
    double sign_a;
    int b;
    double sign_b;
  };
  static constexpr std::array<LinearRow, kBoundary> boundary_rows() {
    constexpr int z0 = 0, zN = kStride * kN;
    if constexpr (kManoeuvre == Manoeuvre::kCloseHauled) {
      return {{{z0 + kPx, 1, -1, 0},              // (29) p_{z,0} = 0
               {z0 + kPy, 1, -1, 0},
               {z0 + kVx, 1, zN + kVx, -1},        // (30) v_{z,0} - v_{z,N} = 0
               {z0 + kVy, 1, zN + kVy, -1},
               {z0 + kGamma, 1, zN + kGamma, -1}}};  // (31)
    } else {
      return {{{z0 + kPx, 1, -1, 0},              // (40) p_{z,0} = 0
               {z0 + kPy, 1, -1, 0},
               {z0 + kPy, 1, zN + kPy, -1},        // (41)
               {z0 + kVx, 1, zN + kVx, -1},        // (42)
               {z0 + kVy, 1, zN + kVy, 1},         // (43)
               {z0 + kGamma, 1, zN + kGamma, 1}}};  // (44)
    }
  }

  // The objective is -x[objective_index()]: linear, so its Hessian is zero.
  static constexpr int objective_index() {
    return state_index(kN, kManoeuvre == Manoeuvre::kCloseHauled ? kVx : kPx);
  }

  explicit ShootingOcp(double dt, const ModelParams& params = kPaperParams)
      : dt_(dt), params_(params) {}

  double dt() const { return dt_; }
  const ModelParams& params() const { return params_; }
  ModelStatus last_model_status() const { return model_status_; }

  // The paper's reported figure: v_{z,x,N}, or p_{z,x,N} / (N dt) for a tack (51)-(52).
  double vmg(const Vector& x) const {
    if constexpr (kManoeuvre == Manoeuvre::kCloseHauled) return x[state_index(kN, kVx)];
    return x[state_index(kN, kPx)] / (kN * dt_);
  }

  void bounds(Vector& lower, Vector& upper) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    lower.setConstant(-inf);
    upper.setConstant(inf);
    for (int i = 0; i <= kN; ++i) {
      lower[state_index(i, kGamma)] = -params_.angle_limit;
      upper[state_index(i, kGamma)] = params_.angle_limit;
      if (i == kN) break;
      lower[control_index(i, kOmega)] = -params_.turn_rate_limit;
      upper[control_index(i, kOmega)] = params_.turn_rate_limit;
      lower[control_index(i, kAlpha)] = -params_.angle_limit;
      upper[control_index(i, kAlpha)] = params_.angle_limit;
    }
  }
  void inequality_bounds(IneqVector&, IneqVector&) const {}

  [[nodiscard]] bool evaluate(const Vector& x, double& objective, ConVector& c) {
    objective = -x[objective_index()];
    for (int i = 0; i < kN; ++i) {
      State<double> z, next;
      Control<double> q;
      for (int k = 0; k < kStateDim; ++k) z[k] = x[state_index(i, k)];
      for (int k = 0; k < kControlDim; ++k) q[k] = x[control_index(i, k)];
      if (!record(rk4_step(z, q, dt_, params_, next))) return false;
      for (int k = 0; k < kStateDim; ++k) c[kStateDim * i + k] = next[k] - x[state_index(i + 1, k)];
    }
    boundary_residual(x, c);
    return true;
  }

  // Derivatives of interval i's step map at x; with kHessian also the
  // Hessian of weights' x_RK4 (the continuity part of the Lagrangian).
  template <bool kHessian>
  [[nodiscard]] bool interval_derivatives(int i, const Vector& x, const StateVector& weights,
                                          StepDerivatives& d) {
    return record(rk4_step_derivatives<kHessian>(x.template segment<kStride>(kStride * i), dt_,
                                                 params_, weights, d));
  }

  // Dense derivatives, for generic algorithms and tests (kCons x kVars: host only).
  [[nodiscard]] bool gradients(const Vector& x, Vector& grad, Jacobian& jac) {
    grad.setZero();
    grad[objective_index()] = -1.0;
    jac.setZero();
    StepDerivatives d;
    for (int i = 0; i < kN; ++i) {
      if (!interval_derivatives<false>(i, x, StateVector::Zero(), d)) return false;
      jac.template block<kStateDim, kStride>(kStateDim * i, kStride * i) = d.jacobian;
      jac.template block<kStateDim, kStateDim>(kStateDim * i, kStride * (i + 1)) -=
          Eigen::Matrix<double, kStateDim, kStateDim>::Identity();
    }
    const auto rows = boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      jac(kContinuity + r, rows[r].a) += rows[r].sign_a;
      if (rows[r].b >= 0) jac(kContinuity + r, rows[r].b) += rows[r].sign_b;
    }
    return true;
  }

  // Structural nonzeros of gradients()' Jacobian and of the lower triangle
  // of lagrangian_hessian() (row >= col), for sparse solvers (host's Ipopt
  // adapter). Continuity block i: the dense 5x7 d x_RK4 / d(z_i, q_i) and
  // -I on z_{i+1}; a boundary row: its one or two entries. Hessian: interval
  // i's dense 7x7 block on (z_i, q_i) (f and the boundary rows are linear).
  static constexpr int boundary_entries() {
    int n = 0;
    for (const LinearRow& r : boundary_rows()) n += r.b >= 0 ? 2 : 1;
    return n;
  }
  static constexpr int kJacobianNonzeros = kN * kStateDim * (kStride + 1) + boundary_entries();
  static constexpr int kHessianNonzeros = kN * kStride * (kStride + 1) / 2;
  static void jacobian_structure(int* rows, int* cols) {
    int k = 0;
    const auto put = [&](int r, int c) { rows[k] = r, cols[k] = c, ++k; };
    for (int i = 0; i < kN; ++i) {
      for (int r = 0; r < kStateDim; ++r) {
        for (int c = 0; c < kStride; ++c) put(kStateDim * i + r, kStride * i + c);
        put(kStateDim * i + r, kStride * (i + 1) + r);
      }
    }
    const auto b = boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      put(kContinuity + r, b[r].a);
      if (b[r].b >= 0) put(kContinuity + r, b[r].b);
    }
  }
  static void hessian_structure(int* rows, int* cols) {
    int k = 0;
    for (int i = 0; i < kN; ++i) {
      for (int r = 0; r < kStride; ++r) {
        for (int c = 0; c <= r; ++c, ++k) rows[k] = kStride * i + r, cols[k] = kStride * i + c;
      }
    }
  }

  // obj_factor * Hess(f) + sum_j y_j Hess(c_j); f and the boundary rows are linear.
  [[nodiscard]] bool lagrangian_hessian(const Vector& x, double /*obj_factor*/,
                                        const ConVector& y, Hessian& hess) {
    hess.setZero();
    StepDerivatives d;
    for (int i = 0; i < kN; ++i) {
      const StateVector w = y.template segment<kStateDim>(kStateDim * i);
      if (!interval_derivatives<true>(i, x, w, d)) return false;
      hess.template block<kStride, kStride>(kStride * i, kStride * i) = d.hessian;
    }
    return true;
  }

  // Appendix A (53)-(58) and B (59)-(64): z0 and the controls as printed,
  // the later states by forward RK4 simulation. Appendix B starts from the
  // close-hauled optimum; the paper's printed (37)-(39) are used, so that the
  // tack guesses do not depend on another solve.
  [[nodiscard]] bool initial_guess(Vector& x) {
    x.setZero();
    constexpr double pi = std::numbers::pi;
    if constexpr (kManoeuvre == Manoeuvre::kCloseHauled) {
      x[state_index(0, kGamma)] = deg_to_rad(-0.75);  // (53)
      x[state_index(0, kVx)] = 2.0;                   // (55)
      x[state_index(0, kVy)] = 2.0;
      for (int i = 0; i < kN; ++i) {
        x[control_index(i, kOmega)] = 0.0;             // (56)
        x[control_index(i, kAlpha)] = deg_to_rad(5.0);  // (57)
      }
    } else {
      const double alpha_opt = deg_to_rad(9.6073);  // (38)
      x[state_index(0, kGamma)] = deg_to_rad(-0.3922);  // (59) with (39)
      x[state_index(0, kVx)] = 4.6432;                  // (61) with (37)
      x[state_index(0, kVy)] = 3.8115;
      for (int i = 0; i < kN; ++i) {
        const double phase = (i + 1) * pi / kN;
        x[control_index(i, kOmega)] = -deg_to_rad(0.6) * std::cos(phase);  // (62)
        x[control_index(i, kAlpha)] = alpha_opt * std::sin(phase);         // (63)
      }
    }
    for (int i = 0; i < kN; ++i) {  // (58), (64)
      State<double> z, next;
      Control<double> q;
      for (int k = 0; k < kStateDim; ++k) z[k] = x[state_index(i, k)];
      for (int k = 0; k < kControlDim; ++k) q[k] = x[control_index(i, k)];
      if (!record(rk4_step(z, q, dt_, params_, next))) return false;
      for (int k = 0; k < kStateDim; ++k) x[state_index(i + 1, k)] = next[k];
    }
    return true;
  }

 private:
  void boundary_residual(const Vector& x, ConVector& c) const {
    const auto rows = boundary_rows();
    for (int r = 0; r < kBoundary; ++r) {
      double v = rows[r].sign_a * x[rows[r].a];
      if (rows[r].b >= 0) v += rows[r].sign_b * x[rows[r].b];
      c[kContinuity + r] = v;
    }
  }
  bool record(ModelStatus s) {
    model_status_ = s;
    return s == ModelStatus::kOk;
  }

  double dt_;
  ModelParams params_;
  ModelStatus model_status_ = ModelStatus::kOk;
};

// The paper's three problems (SPEC.md, "The problems").
using CloseHauled = ShootingOcp<1, Manoeuvre::kCloseHauled>;
using Tack7 = ShootingOcp<7, Manoeuvre::kTack>;
using Tack10 = ShootingOcp<10, Manoeuvre::kTack>;

}  // namespace sailopt
