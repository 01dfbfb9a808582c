/* SPDX-License-Identifier: BSD-2-Clause */
/* sailopt's C API (C99, usable from C and C++): the paper's sailboat problems
 * (close-hauled, tack7, tack10) solved by sailopt's SQP, with caller-owned memory.
 *
 * One opaque handle type per shipped instantiation:
 *   sailopt_close_hauled  N = 1,  dt = 0.1 s   (paper section IV, (33))
 *   sailopt_tack7         N = 7,  dt = 0.3 s   (section V, (46), errata E2, E3)
 *   sailopt_tack10        N = 10, dt = 0.3 s
 * and for each the same family of functions, sailopt_<name>_<verb>:
 *   init            places the solver in the caller's storage
 *   set_wind        the true wind (m/s), the problem's parameters (26)
 *   set_guess       the initial guess: states (N+1) x 5 and controls N x 2
 *   clear_guess     back to the paper's guess (appendix A/B), the default
 *   set_max_iterations  the SQP's iteration limit (default 100)
 *   solve           one cold SQP solve from the guess
 *   result          status, its cause, iterations, objective, vmg, KKT residuals
 *   states/controls the last iterate's trajectory
 * and one more handle, sailopt_controller: the N = 10 receding-horizon
 * controller of the channel beat (its own family, at the end of this file).
 *
 * Memory: nothing is allocated. The caller provides storage of at least
 * SAILOPT_<NAME>_STORAGE_BYTES bytes aligned to SAILOPT_STORAGE_ALIGN, e.g.
 *   static _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char mem[SAILOPT_TACK10_STORAGE_BYTES];  (C11)
 * The handle points into that storage and stays valid while it is neither
 * freed, moved nor reused; there is no deinit. Not thread-safe per handle;
 * separate handles are independent.
 *
 * Errors: every function returns a sailopt_status. A NULL pointer, a buffer
 * too short or misaligned, a handle not made by init, or a non-finite value
 * (but the controller's measurements, see there) gives an error code and
 * changes nothing; none of them crashes.
 *
 * Layouts (row-major, SI units, radians):
 *   state   [gamma, px, py, vx, vy]   (SAILOPT_NX = 5)
 *   control [omega, alpha]            (SAILOPT_NU = 2)
 *   states  node 0..N, SAILOPT_NX doubles each; controls interval 0..N-1. */
#ifndef SAILOPT_H
#define SAILOPT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SAILOPT_VERSION_MAJOR 0
#define SAILOPT_VERSION_MINOR 1
#define SAILOPT_VERSION_PATCH 0

#define SAILOPT_NX 5
#define SAILOPT_NU 2
#define SAILOPT_CLOSE_HAULED_N 1
#define SAILOPT_TACK7_N 7
#define SAILOPT_TACK10_N 10

/* Storage per instance, bytes: an upper bound on every supported target
 * (x86-64 host, Cortex-M7), checked against sizeof at compile time
 * (lib/capi/instance.hpp) and by init at run time. A call also needs stack:
 * the QP solver's workspace lives in the QP call's frame, not in the
 * instance. Peak stack measured on the Cortex-M7 (firmware/c_example, QEMU):
 * close-hauled 8.8 KB, tack10 18.8 KB, a controller period 23.5 KB (SQP)
 * and 26.2 KB (RTI's first, a cold SQP solve). */
#define SAILOPT_STORAGE_ALIGN 16
#define SAILOPT_CLOSE_HAULED_STORAGE_BYTES 3584
#define SAILOPT_TACK7_STORAGE_BYTES 14848
#define SAILOPT_TACK10_STORAGE_BYTES 21760
#define SAILOPT_CONTROLLER_STORAGE_BYTES 42496
#define SAILOPT_F32_CLOSE_HAULED_STORAGE_BYTES 2048
#define SAILOPT_F32_TACK7_STORAGE_BYTES 7936
#define SAILOPT_F32_TACK10_STORAGE_BYTES 11264

typedef enum sailopt_status {
  /* The call succeeded; after solve: a KKT point within the tolerances. */
  SAILOPT_OK = 0,
  /* Solve outcomes, one per sailopt::SqpStatus (core/sqp.hpp). */
  SAILOPT_ITERATION_LIMIT = 1,
  SAILOPT_LOCALLY_INFEASIBLE = 2,
  SAILOPT_LINE_SEARCH_FAILURE = 3,
  SAILOPT_QP_FAILURE = 4,          /* cause: sailopt_result.qp_status */
  SAILOPT_EVALUATION_FAILURE = 5,  /* cause: sailopt_result.model_status */
  SAILOPT_INVALID_INPUT = 6,       /* non-finite guess or inconsistent problem data */
  /* Errors of the call itself: nothing was changed. */
  SAILOPT_ERROR_NULL = 16,             /* a pointer argument is NULL */
  SAILOPT_ERROR_BUFFER_TOO_SMALL = 17, /* storage or output array too short */
  SAILOPT_ERROR_MISALIGNED = 18,       /* storage not aligned to SAILOPT_STORAGE_ALIGN */
  SAILOPT_ERROR_NOT_INITIALISED = 19,  /* the handle was not made by this family's init */
  SAILOPT_ERROR_BAD_VALUE = 20,        /* a non-finite number or an out-of-range count */
  SAILOPT_ERROR_NO_RESULT = 21,        /* no solve has produced a trajectory yet */
  /* The controller's call order (sailopt_controller_*). */
  SAILOPT_ERROR_NO_MEASUREMENT = 22,   /* step or prepare before the first set_state */
  SAILOPT_ERROR_WRONG_MODE = 23,       /* prepare or feedback on a controller in SQP mode */
  SAILOPT_ERROR_NOT_PREPARED = 24      /* feedback without a prepare since the last control */
} sailopt_status;

/* The cause of SAILOPT_QP_FAILURE: sailopt::QpStatus (core/qp.hpp). */
typedef enum sailopt_qp_status {
  SAILOPT_QP_OPTIMAL = 0,
  SAILOPT_QP_INFEASIBLE = 1,
  SAILOPT_QP_UNBOUNDED = 2,
  SAILOPT_QP_NON_CONVEX = 3,
  SAILOPT_QP_ITERATION_LIMIT = 4,
  SAILOPT_QP_NUMERICAL_FAILURE = 5,
  SAILOPT_QP_INVALID_SETTINGS = 6
} sailopt_qp_status;

/* The cause of SAILOPT_EVALUATION_FAILURE: sailopt::ModelStatus (model.hpp);
 * of the controller's fallbacks: sailopt::BeatStatus (channel_beat.hpp), the
 * same values and SAILOPT_MODEL_NO_WIND. */
typedef enum sailopt_model_status {
  SAILOPT_MODEL_OK = 0,
  SAILOPT_MODEL_ZERO_BOAT_SPEED = 1,    /* |v| ~ 0: (12), (19) undefined */
  SAILOPT_MODEL_ZERO_APPARENT_WIND = 2, /* |s| ~ 0: (11), (18) undefined */
  SAILOPT_MODEL_NON_FINITE = 3,
  SAILOPT_MODEL_NO_WIND = 4             /* controller: |w| below 0.5 m/s, no upwind direction */
} sailopt_model_status;

typedef struct sailopt_result {
  sailopt_status status;             /* of the last solve */
  sailopt_qp_status qp_status;       /* SAILOPT_QP_OPTIMAL unless status is SAILOPT_QP_FAILURE */
  sailopt_model_status model_status; /* SAILOPT_MODEL_OK unless status is SAILOPT_EVALUATION_FAILURE */
  int iterations;                    /* SQP iterations */
  int qp_iterations;                 /* QP working-set changes, summed */
  double objective;                  /* -v_{z,x,N} (32) or -p_{z,x,N} (45) */
  double vmg;                        /* m/s: v_{z,x,N}, or p_{z,x,N} / (N dt) for a tack */
  double stationarity;               /* KKT residuals, infinity norms */
  double feasibility;
  double complementarity;
} sailopt_result;

/* Static names: "ok", "iteration_limit", ..., as the CLI's JSON prints them
 * (SAILOPT_OK is "solved" there); "unknown" for a value outside the enum. */
const char* sailopt_status_string(sailopt_status status);
const char* sailopt_qp_status_string(sailopt_qp_status status);
const char* sailopt_model_status_string(sailopt_model_status status);

typedef struct sailopt_close_hauled sailopt_close_hauled;
typedef struct sailopt_tack7 sailopt_tack7;
typedef struct sailopt_tack10 sailopt_tack10;

/* close-hauled, N = 1 */
sailopt_status sailopt_close_hauled_init(void* storage, size_t storage_bytes, sailopt_close_hauled** handle);
sailopt_status sailopt_close_hauled_set_wind(sailopt_close_hauled* h, double wind_x, double wind_y);
sailopt_status sailopt_close_hauled_set_guess(sailopt_close_hauled* h, const double* states, size_t n_states,
                                              const double* controls, size_t n_controls);
sailopt_status sailopt_close_hauled_clear_guess(sailopt_close_hauled* h);
sailopt_status sailopt_close_hauled_set_max_iterations(sailopt_close_hauled* h, int max_iterations);
sailopt_status sailopt_close_hauled_solve(sailopt_close_hauled* h);
sailopt_status sailopt_close_hauled_result(const sailopt_close_hauled* h, sailopt_result* result);
sailopt_status sailopt_close_hauled_states(const sailopt_close_hauled* h, double* states, size_t capacity);
sailopt_status sailopt_close_hauled_controls(const sailopt_close_hauled* h, double* controls, size_t capacity);

/* tack7, N = 7 */
sailopt_status sailopt_tack7_init(void* storage, size_t storage_bytes, sailopt_tack7** handle);
sailopt_status sailopt_tack7_set_wind(sailopt_tack7* h, double wind_x, double wind_y);
sailopt_status sailopt_tack7_set_guess(sailopt_tack7* h, const double* states, size_t n_states,
                                       const double* controls, size_t n_controls);
sailopt_status sailopt_tack7_clear_guess(sailopt_tack7* h);
sailopt_status sailopt_tack7_set_max_iterations(sailopt_tack7* h, int max_iterations);
sailopt_status sailopt_tack7_solve(sailopt_tack7* h);
sailopt_status sailopt_tack7_result(const sailopt_tack7* h, sailopt_result* result);
sailopt_status sailopt_tack7_states(const sailopt_tack7* h, double* states, size_t capacity);
sailopt_status sailopt_tack7_controls(const sailopt_tack7* h, double* controls, size_t capacity);

/* tack10, N = 10 */
sailopt_status sailopt_tack10_init(void* storage, size_t storage_bytes, sailopt_tack10** handle);
sailopt_status sailopt_tack10_set_wind(sailopt_tack10* h, double wind_x, double wind_y);
sailopt_status sailopt_tack10_set_guess(sailopt_tack10* h, const double* states, size_t n_states,
                                        const double* controls, size_t n_controls);
sailopt_status sailopt_tack10_clear_guess(sailopt_tack10* h);
sailopt_status sailopt_tack10_set_max_iterations(sailopt_tack10* h, int max_iterations);
sailopt_status sailopt_tack10_solve(sailopt_tack10* h);
sailopt_status sailopt_tack10_result(const sailopt_tack10* h, sailopt_result* result);
sailopt_status sailopt_tack10_states(const sailopt_tack10* h, double* states, size_t capacity);
sailopt_status sailopt_tack10_controls(const sailopt_tack10* h, double* controls, size_t capacity);

/* The same three families in single precision, sailopt_f32_<name>_*: the
 * model, the derivatives, the QP and the SQP compute in float with the float
 * tolerances of sailopt's settings.hpp (stationarity 2.3e-4, feasibility and
 * complementarity 2.3e-5), for an FPU without double (Cortex-M4F, M33), where
 * each double operation is a library call. Arrays, arguments and results are
 * float; statuses, layouts and errors as above. Why a second set of
 * functions and not a configure option: one library and one header serve
 * both precisions (the host tests one against the other), a caller cannot
 * pair a float library with a double header by mistake, and each family is
 * an object file of its own, so an image that calls only these links no
 * double solver. docs/c-api.md. */
typedef struct sailopt_f32_result {
  sailopt_status status;
  sailopt_qp_status qp_status;
  sailopt_model_status model_status;
  int iterations;
  int qp_iterations;
  float objective;
  float vmg;
  float stationarity;
  float feasibility;
  float complementarity;
} sailopt_f32_result;

typedef struct sailopt_f32_close_hauled sailopt_f32_close_hauled;
typedef struct sailopt_f32_tack7 sailopt_f32_tack7;
typedef struct sailopt_f32_tack10 sailopt_f32_tack10;

sailopt_status sailopt_f32_close_hauled_init(void* storage, size_t storage_bytes, sailopt_f32_close_hauled** handle);
sailopt_status sailopt_f32_close_hauled_set_wind(sailopt_f32_close_hauled* h, float wind_x, float wind_y);
sailopt_status sailopt_f32_close_hauled_set_guess(sailopt_f32_close_hauled* h, const float* states, size_t n_states,
                                                  const float* controls, size_t n_controls);
sailopt_status sailopt_f32_close_hauled_clear_guess(sailopt_f32_close_hauled* h);
sailopt_status sailopt_f32_close_hauled_set_max_iterations(sailopt_f32_close_hauled* h, int max_iterations);
sailopt_status sailopt_f32_close_hauled_solve(sailopt_f32_close_hauled* h);
sailopt_status sailopt_f32_close_hauled_result(const sailopt_f32_close_hauled* h, sailopt_f32_result* result);
sailopt_status sailopt_f32_close_hauled_states(const sailopt_f32_close_hauled* h, float* states, size_t capacity);
sailopt_status sailopt_f32_close_hauled_controls(const sailopt_f32_close_hauled* h, float* controls, size_t capacity);

sailopt_status sailopt_f32_tack7_init(void* storage, size_t storage_bytes, sailopt_f32_tack7** handle);
sailopt_status sailopt_f32_tack7_set_wind(sailopt_f32_tack7* h, float wind_x, float wind_y);
sailopt_status sailopt_f32_tack7_set_guess(sailopt_f32_tack7* h, const float* states, size_t n_states,
                                           const float* controls, size_t n_controls);
sailopt_status sailopt_f32_tack7_clear_guess(sailopt_f32_tack7* h);
sailopt_status sailopt_f32_tack7_set_max_iterations(sailopt_f32_tack7* h, int max_iterations);
sailopt_status sailopt_f32_tack7_solve(sailopt_f32_tack7* h);
sailopt_status sailopt_f32_tack7_result(const sailopt_f32_tack7* h, sailopt_f32_result* result);
sailopt_status sailopt_f32_tack7_states(const sailopt_f32_tack7* h, float* states, size_t capacity);
sailopt_status sailopt_f32_tack7_controls(const sailopt_f32_tack7* h, float* controls, size_t capacity);

sailopt_status sailopt_f32_tack10_init(void* storage, size_t storage_bytes, sailopt_f32_tack10** handle);
sailopt_status sailopt_f32_tack10_set_wind(sailopt_f32_tack10* h, float wind_x, float wind_y);
sailopt_status sailopt_f32_tack10_set_guess(sailopt_f32_tack10* h, const float* states, size_t n_states,
                                            const float* controls, size_t n_controls);
sailopt_status sailopt_f32_tack10_clear_guess(sailopt_f32_tack10* h);
sailopt_status sailopt_f32_tack10_set_max_iterations(sailopt_f32_tack10* h, int max_iterations);
sailopt_status sailopt_f32_tack10_solve(sailopt_f32_tack10* h);
sailopt_status sailopt_f32_tack10_result(const sailopt_f32_tack10* h, sailopt_f32_result* result);
sailopt_status sailopt_f32_tack10_states(const sailopt_f32_tack10* h, float* states, size_t capacity);
sailopt_status sailopt_f32_tack10_controls(const sailopt_f32_tack10* h, float* controls, size_t capacity);

/* The channel beat's receding-horizon controller (the C++ class
 * sailopt::Controller of ocp/controller.hpp on models/sailboat/channel_beat.hpp):
 * beat to windward in a channel 40 m wide, N = 10 intervals of 0.3 s, the
 * measured true wind as the parameters. Every control period:
 *   set_wind, set_state   the measurement (taken as given: a non-finite or
 *                         windless one is the controller's to refuse, below)
 *   step                  SQP mode: at most max_iterations SQP iterations,
 *                         warm-started from the last plan; RTI mode: prepare
 *                         and feedback in one call
 *   prepare, feedback     RTI mode (one real-time iteration split at the
 *                         measurement): prepare takes 2 SQP iterations
 *                         at the plan's predicted state (and the tack start
 *                         near a side), then linearises there with the wind
 *                         known before the measurement; feedback embeds the
 *                         state set last and solves one QP
 *   result                the control to apply and how it was found
 *   states, controls      the plan, for the next period (see below)
 * The first step or prepare after init or reset starts the plan cold from
 * the state set last (RTI: a full SQP solve, to the SQP's tolerances).
 *
 * A step always gives a control (SAILOPT_OK): when the measurement is
 * refused or the solver fails, the controller falls back to the last plan's
 * control for this period (fallback = 1, status says why), finite and within
 * its bounds. safe = 1: the control is within its bounds and every planned
 * state within its bounds.
 *
 * Layouts: the controller's state [gamma, px, py, vx, vy, alpha_prev]
 * (alpha_prev the sail angle applied in the last period, rad), its controls
 * [omega, alpha, s] (s >= 0 the channel's slack, m). The plan after a step
 * is that step's solution shifted one interval forward, the start of the
 * next solve: node 0 is the state predicted at the next measurement, the
 * last interval repeats the last control. */
#define SAILOPT_CONTROLLER_N 10
#define SAILOPT_CONTROLLER_NX 6
#define SAILOPT_CONTROLLER_NU 3
#define SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS 10

typedef enum sailopt_controller_mode {
  SAILOPT_CONTROLLER_SQP = 0, /* sailopt::ControllerMode::kSqp */
  SAILOPT_CONTROLLER_RTI = 1  /* kRti: acados' real-time iteration */
} sailopt_controller_mode;

/* How the control was found: sailopt::ControlStatus value for value. */
typedef enum sailopt_control_status {
  SAILOPT_CONTROL_CONVERGED = 0,       /* SQP: KKT tolerances met within max_iterations */
  SAILOPT_CONTROL_ITERATION_CAP = 1,   /* SQP: the cap first; the last iterate's control */
  SAILOPT_CONTROL_RTI_STEP = 2,        /* RTI: the period's one QP step */
  SAILOPT_CONTROL_BAD_MEASUREMENT = 3, /* fallback: non-finite or refused (model_status) */
  SAILOPT_CONTROL_MODEL_FAILURE = 4,   /* fallback: the model fails at the state (model_status) */
  SAILOPT_CONTROL_SOLVER_FAILURE = 5   /* fallback: sqp_status, qp_status */
} sailopt_control_status;

/* The control to apply and how it was found (sailopt::ControlResult). */
typedef struct sailopt_control {
  sailopt_control_status status;     /* of the last step or feedback */
  sailopt_status sqp_status;         /* SAILOPT_OK .. SAILOPT_INVALID_INPUT: the SQP's outcome in SQP
                                        mode; RTI: SAILOPT_QP_FAILURE if its QP failed, else SAILOPT_OK */
  sailopt_qp_status qp_status;       /* the failing QP's status */
  sailopt_model_status model_status; /* the cause of BAD_MEASUREMENT and MODEL_FAILURE */
  double control[SAILOPT_NU];        /* apply this: [omega (rad/s), alpha (rad)] */
  double slack;                      /* m, the planned channel slack s of this interval */
  int safe;                          /* 1: the control and the plan within their bounds */
  int fallback;                      /* 1: the control is the last plan's */
  int iterations;                    /* SQP iterations of this call (RTI: 1 + its preparation's, fallbacks: 0 or more) */
  double stationarity;               /* SQP mode: KKT residuals of the last iterate, infinity */
  double feasibility;                /* norms; RTI mode: not computed, INFINITY */
  double complementarity;
} sailopt_control;

const char* sailopt_control_status_string(sailopt_control_status status);

typedef struct sailopt_controller sailopt_controller;

/* mode: SQP or RTI; max_iterations >= 1: SQP mode's cap per step (the
 * default SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS), unused by RTI. The
 * wind starts as the paper's (26), (-5, 0) m/s; there is no state yet. */
sailopt_status sailopt_controller_init(void* storage, size_t storage_bytes, sailopt_controller_mode mode,
                                       int max_iterations, sailopt_controller** handle);
sailopt_status sailopt_controller_set_wind(sailopt_controller* h, double wind_x, double wind_y);
sailopt_status sailopt_controller_set_state(sailopt_controller* h, const double* state, size_t n_state);
sailopt_status sailopt_controller_step(sailopt_controller* h);
sailopt_status sailopt_controller_prepare(sailopt_controller* h);
sailopt_status sailopt_controller_feedback(sailopt_controller* h);
/* Forgets the plan (not the wind or state): the next step starts cold. */
sailopt_status sailopt_controller_reset(sailopt_controller* h);
/* A cold plan from the caller's guess, taken now (after a state is set):
 * (N+1) x NX states, the first replaced by the measured state, and N x NU
 * controls, row-major as sailopt_controller_states/controls give them (a
 * path around an obstacle need not be a simulated one). Non-finite values
 * are refused (SAILOPT_ERROR_BAD_VALUE); a guess along which the model
 * fails gives the problem's own guess, as reset does. */
sailopt_status sailopt_controller_reset_to(sailopt_controller* h, const double* states, size_t n_states,
                                           const double* controls, size_t n_controls);
sailopt_status sailopt_controller_result(const sailopt_controller* h, sailopt_control* control);
/* The plan: (N+1) x SAILOPT_CONTROLLER_NX states, N x SAILOPT_CONTROLLER_NU controls. */
sailopt_status sailopt_controller_states(const sailopt_controller* h, double* states, size_t capacity);
sailopt_status sailopt_controller_controls(const sailopt_controller* h, double* controls, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* SAILOPT_H */
