// SPDX-License-Identifier: BSD-2-Clause
// The C API's implementation for one instantiation (sailopt.h): the object
// that lives in the caller's storage, and the checked operations on it. Each
// <name>.cpp defines its handle type from Instance<Nlp> and the extern "C"
// functions with SAILOPT_CAPI_DEFINE. No heap, no exceptions, no I/O. The
// float families (sailopt_f32_*) are the same code on a float Nlp: their
// arrays, arguments and results are float, as the solve's arithmetic.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>

#include "sailopt.h"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt::capi {

// The C enums mirror the C++ ones value by value: the mappings below are casts.
static_assert(SAILOPT_OK == static_cast<int>(SqpStatus::kSolved));
static_assert(SAILOPT_ITERATION_LIMIT == static_cast<int>(SqpStatus::kIterationLimit));
static_assert(SAILOPT_LOCALLY_INFEASIBLE == static_cast<int>(SqpStatus::kLocallyInfeasible));
static_assert(SAILOPT_LINE_SEARCH_FAILURE == static_cast<int>(SqpStatus::kLineSearchFailure));
static_assert(SAILOPT_QP_FAILURE == static_cast<int>(SqpStatus::kQpFailure));
static_assert(SAILOPT_EVALUATION_FAILURE == static_cast<int>(SqpStatus::kEvaluationFailure));
static_assert(SAILOPT_INVALID_INPUT == static_cast<int>(SqpStatus::kInvalidInput));
static_assert(SAILOPT_QP_OPTIMAL == static_cast<int>(QpStatus::kOptimal));
static_assert(SAILOPT_QP_INFEASIBLE == static_cast<int>(QpStatus::kInfeasible));
static_assert(SAILOPT_QP_UNBOUNDED == static_cast<int>(QpStatus::kUnbounded));
static_assert(SAILOPT_QP_NON_CONVEX == static_cast<int>(QpStatus::kNonConvex));
static_assert(SAILOPT_QP_ITERATION_LIMIT == static_cast<int>(QpStatus::kIterationLimit));
static_assert(SAILOPT_QP_NUMERICAL_FAILURE == static_cast<int>(QpStatus::kNumericalFailure));
static_assert(SAILOPT_QP_INVALID_SETTINGS == static_cast<int>(QpStatus::kInvalidSettings));
static_assert(SAILOPT_MODEL_OK == static_cast<int>(ModelStatus::kOk));
static_assert(SAILOPT_MODEL_ZERO_BOAT_SPEED == static_cast<int>(ModelStatus::kZeroBoatSpeed));
static_assert(SAILOPT_MODEL_ZERO_APPARENT_WIND == static_cast<int>(ModelStatus::kZeroApparentWind));
static_assert(SAILOPT_MODEL_NON_FINITE == static_cast<int>(ModelStatus::kNonFinite));
static_assert(SAILOPT_NX == kStateDim && SAILOPT_NU == kControlDim);

// The C result struct of a scalar: sailopt_result (double), sailopt_f32_result.
template <class Real>
struct CResultOf;
template <>
struct CResultOf<double> {
  using type = sailopt_result;
};
template <>
struct CResultOf<float> {
  using type = sailopt_f32_result;
};

template <class Nlp>
struct Instance {
  using Solver = OcpSqp<Nlp>;
  using Vector = typename Nlp::Vector;
  using Real = typename Nlp::Scalar;
  using CResult = typename CResultOf<Real>::type;
  static constexpr int kN = Nlp::kN, kNx = Nlp::kNx, kNu = Nlp::kNu;
  static constexpr std::size_t kStateValues = static_cast<std::size_t>((kN + 1) * kNx);
  static constexpr std::size_t kControlValues = static_cast<std::size_t>(kN * kNu);
  // Distinct per instantiation, so that a handle of another family is refused.
  static constexpr std::uint32_t kMagic = 0x5A110000u | (sizeof(Real) == 4 ? 0x8000u : 0u) |
                                          (static_cast<std::uint32_t>(Nlp::Problem::kKind) << 8) |
                                          static_cast<std::uint32_t>(kN);

  std::uint32_t magic = kMagic;
  Nlp nlp;
  Solver sqp;
  Vector guess = Vector::Zero();  // the caller's guess, if has_guess
  bool has_guess = false;
  bool has_result = false;
  CResult result{};
  const typename Solver::Result* last = nullptr;  // the trajectory of the last solve, in sqp
};

inline bool aligned(const void* p, std::size_t alignment) {
  return reinterpret_cast<std::uintptr_t>(p) % alignment == 0;
}

// A handle made by this family's init: non-NULL, aligned, with its magic.
template <class Handle>
sailopt_status check(const Handle* h) {
  if (h == nullptr) return SAILOPT_ERROR_NULL;
  if (!aligned(h, alignof(Handle))) return SAILOPT_ERROR_NOT_INITIALISED;
  if (h->magic != Handle::kMagic) return SAILOPT_ERROR_NOT_INITIALISED;
  return SAILOPT_OK;
}

template <class Handle>
sailopt_status init(void* storage, std::size_t bytes, Handle** handle) {
  if (storage == nullptr || handle == nullptr) return SAILOPT_ERROR_NULL;
  if (bytes < sizeof(Handle)) return SAILOPT_ERROR_BUFFER_TOO_SMALL;
  if (!aligned(storage, SAILOPT_STORAGE_ALIGN)) return SAILOPT_ERROR_MISALIGNED;
  *handle = new (storage) Handle();
  return SAILOPT_OK;
}

template <class Handle>
sailopt_status set_wind(Handle* h, typename Handle::Real wind_x, typename Handle::Real wind_y) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (!std::isfinite(wind_x) || !std::isfinite(wind_y)) return SAILOPT_ERROR_BAD_VALUE;
  h->nlp.data().parameters = {wind_x, wind_y};
  return SAILOPT_OK;
}

// Fewer values than the layout needs: too small; more: the caller's layout is
// not this problem's. Values are not checked here: the SQP refuses a
// non-finite guess (SAILOPT_INVALID_INPUT), as in C++.
inline sailopt_status check_count(std::size_t given, std::size_t needed) {
  if (given < needed) return SAILOPT_ERROR_BUFFER_TOO_SMALL;
  return given == needed ? SAILOPT_OK : SAILOPT_ERROR_BAD_VALUE;
}

template <class Handle>
sailopt_status set_guess(Handle* h, const typename Handle::Real* states, std::size_t n_states,
                         const typename Handle::Real* controls, std::size_t n_controls) {
  using Nlp = decltype(h->nlp);
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (states == nullptr || controls == nullptr) return SAILOPT_ERROR_NULL;
  if (const sailopt_status s = check_count(n_states, Handle::kStateValues); s != SAILOPT_OK) return s;
  if (const sailopt_status s = check_count(n_controls, Handle::kControlValues); s != SAILOPT_OK) return s;
  for (std::size_t i = 0; i < Handle::kStateValues; ++i)  // all checked before any is stored
    if (!std::isfinite(states[i])) return SAILOPT_ERROR_BAD_VALUE;
  for (std::size_t i = 0; i < Handle::kControlValues; ++i)
    if (!std::isfinite(controls[i])) return SAILOPT_ERROR_BAD_VALUE;
  for (int i = 0; i <= Handle::kN; ++i) {
    for (int k = 0; k < Handle::kNx; ++k) h->guess[Nlp::state_index(i, k)] = states[i * Handle::kNx + k];
    if (i == Handle::kN) break;
    for (int k = 0; k < Handle::kNu; ++k) h->guess[Nlp::control_index(i, k)] = controls[i * Handle::kNu + k];
  }
  h->has_guess = true;
  return SAILOPT_OK;
}

template <class Handle>
sailopt_status clear_guess(Handle* h) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  h->has_guess = false;
  return SAILOPT_OK;
}

// A new iteration limit for the next solve; the last result is forgotten,
// as a solve with other settings would replace it.
template <class Handle>
sailopt_status set_max_iterations(Handle* h, int max_iterations) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (max_iterations < 1) return SAILOPT_ERROR_BAD_VALUE;
  auto settings = h->sqp.settings();
  settings.max_iterations = max_iterations;
  h->sqp.set_settings(settings);
  h->has_result = false;
  h->last = nullptr;
  return SAILOPT_OK;
}

template <class Handle, class Result>
void record(Handle* h, const Result& r) {
  typename Handle::CResult& out = h->result;
  out.status = static_cast<sailopt_status>(r.status);
  out.qp_status = static_cast<sailopt_qp_status>(r.qp_status);
  out.model_status = static_cast<sailopt_model_status>(h->nlp.last_eval_status());
  if (r.status != SqpStatus::kEvaluationFailure) out.model_status = SAILOPT_MODEL_OK;
  out.iterations = r.iterations;
  out.qp_iterations = r.qp_iterations;
  out.objective = r.objective;
  out.vmg = vmg(h->nlp, r.x);
  out.stationarity = r.kkt.stationarity;
  out.feasibility = r.kkt.feasibility;
  out.complementarity = r.kkt.complementarity;
  h->last = &r;
}

// The paper's guess is simulated forward with the current wind; when that
// simulation fails there is no iterate, only the model's cause.
template <class Handle>
void record_guess_failure(Handle* h) {
  h->result = typename Handle::CResult{};
  h->result.status = SAILOPT_EVALUATION_FAILURE;
  h->result.model_status = static_cast<sailopt_model_status>(h->nlp.last_eval_status());
  h->result.objective = h->result.vmg = NAN;
  h->result.stationarity = h->result.feasibility = h->result.complementarity = INFINITY;
  h->last = nullptr;
}

template <class Handle>
sailopt_status solve(Handle* h) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  h->has_result = true;
  typename Handle::Vector x0 = h->guess;
  if (!h->has_guess && !h->nlp.initial_guess(x0)) {
    record_guess_failure(h);
  } else {
    record(h, h->sqp.solve(h->nlp, x0));
  }
  return h->result.status;
}

template <class Handle>
sailopt_status result(const Handle* h, typename Handle::CResult* out) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (out == nullptr) return SAILOPT_ERROR_NULL;
  if (!h->has_result) return SAILOPT_ERROR_NO_RESULT;
  *out = h->result;
  return SAILOPT_OK;
}

// Copies node i's state (kStates) or interval i's control of the last iterate.
template <bool kStates, class Handle>
sailopt_status trajectory(const Handle* h, typename Handle::Real* out, std::size_t capacity) {
  using Nlp = decltype(h->nlp);
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (out == nullptr) return SAILOPT_ERROR_NULL;
  constexpr int kRows = kStates ? Handle::kN + 1 : Handle::kN;
  constexpr int kCols = kStates ? Handle::kNx : Handle::kNu;
  if (capacity < static_cast<std::size_t>(kRows * kCols)) return SAILOPT_ERROR_BUFFER_TOO_SMALL;
  if (h->last == nullptr) return SAILOPT_ERROR_NO_RESULT;
  for (int i = 0; i < kRows; ++i) {
    for (int k = 0; k < kCols; ++k) {
      out[i * kCols + k] = h->last->x[kStates ? Nlp::state_index(i, k) : Nlp::control_index(i, k)];
    }
  }
  return SAILOPT_OK;
}

}  // namespace sailopt::capi

// The handle type sailopt_<name> and its extern "C" family, for one Nlp,
// with the compile-time checks of the header's storage constants: enough,
// and within 512 bytes (the header rounds sizeof up to 256 bytes). REAL and
// RESULT: double and sailopt_result, or float and sailopt_f32_result.
#define SAILOPT_CAPI_DEFINE(name, NLP, STORAGE_BYTES, REAL, RESULT)                                         \
  struct sailopt_##name : sailopt::capi::Instance<NLP> {};                                                  \
  static_assert(sizeof(sailopt_##name) <= (STORAGE_BYTES), "raise " #STORAGE_BYTES " in sailopt.h");        \
  static_assert((STORAGE_BYTES) - sizeof(sailopt_##name) < 512, "lower " #STORAGE_BYTES " in sailopt.h");    \
  static_assert(alignof(sailopt_##name) <= SAILOPT_STORAGE_ALIGN, "raise SAILOPT_STORAGE_ALIGN");          \
  extern "C" {                                                                                              \
  sailopt_status sailopt_##name##_init(void* storage, size_t bytes, sailopt_##name** h) {                   \
    return sailopt::capi::init(storage, bytes, h);                                                          \
  }                                                                                                         \
  sailopt_status sailopt_##name##_set_wind(sailopt_##name* h, REAL wind_x, REAL wind_y) {                   \
    return sailopt::capi::set_wind(h, wind_x, wind_y);                                                      \
  }                                                                                                         \
  sailopt_status sailopt_##name##_set_guess(sailopt_##name* h, const REAL* states, size_t n_states,         \
                                            const REAL* controls, size_t n_controls) {                      \
    return sailopt::capi::set_guess(h, states, n_states, controls, n_controls);                             \
  }                                                                                                         \
  sailopt_status sailopt_##name##_clear_guess(sailopt_##name* h) { return sailopt::capi::clear_guess(h); } \
  sailopt_status sailopt_##name##_set_max_iterations(sailopt_##name* h, int max_iterations) {               \
    return sailopt::capi::set_max_iterations(h, max_iterations);                                            \
  }                                                                                                         \
  sailopt_status sailopt_##name##_solve(sailopt_##name* h) { return sailopt::capi::solve(h); }              \
  sailopt_status sailopt_##name##_result(const sailopt_##name* h, RESULT* result) {                         \
    return sailopt::capi::result(h, result);                                                                \
  }                                                                                                         \
  sailopt_status sailopt_##name##_states(const sailopt_##name* h, REAL* states, size_t capacity) {          \
    return sailopt::capi::trajectory<true>(h, states, capacity);                                            \
  }                                                                                                         \
  sailopt_status sailopt_##name##_controls(const sailopt_##name* h, REAL* controls, size_t capacity) {      \
    return sailopt::capi::trajectory<false>(h, controls, capacity);                                         \
  }                                                                                                         \
  }
