/* SPDX-License-Identifier: BSD-2-Clause */
/* The C API (sailopt.h) from C99: every function of every family, every
 * error code, NULL pointers, short and misaligned buffers, foreign handles,
 * and the solve outcomes reachable from the C API. Exits non-zero if any
 * check fails; each check states why it must hold. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sailopt.h"


/* Heap storage is fine in a host test: aligned up by hand, since C99 has no
 * aligned allocation; `offset` bytes past the aligned start to misalign it. */
static void* aligned_block(void** owner, size_t bytes, size_t offset) {
  unsigned char* raw = malloc(bytes + 2 * SAILOPT_STORAGE_ALIGN);
  uintptr_t at = ((uintptr_t)raw + SAILOPT_STORAGE_ALIGN - 1) / SAILOPT_STORAGE_ALIGN * SAILOPT_STORAGE_ALIGN;
  *owner = raw;
  if (raw == NULL) abort();
  return (void*)(at + offset);
}

static void test_status_strings(void) {
  static const struct { int code; const char* name; } names[] = {
      {SAILOPT_OK, "ok"},
      {SAILOPT_ITERATION_LIMIT, "iteration_limit"},
      {SAILOPT_LOCALLY_INFEASIBLE, "locally_infeasible"},
      {SAILOPT_LINE_SEARCH_FAILURE, "line_search_failure"},
      {SAILOPT_QP_FAILURE, "qp_failure"},
      {SAILOPT_EVALUATION_FAILURE, "evaluation_failure"},
      {SAILOPT_INVALID_INPUT, "invalid_input"},
      {SAILOPT_ERROR_NULL, "error_null"},
      {SAILOPT_ERROR_BUFFER_TOO_SMALL, "error_buffer_too_small"},
      {SAILOPT_ERROR_MISALIGNED, "error_misaligned"},
      {SAILOPT_ERROR_NOT_INITIALISED, "error_not_initialised"},
      {SAILOPT_ERROR_BAD_VALUE, "error_bad_value"},
      {SAILOPT_ERROR_NO_RESULT, "error_no_result"},
      {SAILOPT_ERROR_NO_MEASUREMENT, "error_no_measurement"},
      {SAILOPT_ERROR_WRONG_MODE, "error_wrong_mode"},
      {SAILOPT_ERROR_NOT_PREPARED, "error_not_prepared"},
      {25, "unknown"},
      {7, "unknown"},
      {-1, "unknown"},
  };
  static const struct { int code; const char* name; } control_names[] = {
      {SAILOPT_CONTROL_CONVERGED, "converged"},
      {SAILOPT_CONTROL_ITERATION_CAP, "iteration_cap"},
      {SAILOPT_CONTROL_RTI_STEP, "rti_step"},
      {SAILOPT_CONTROL_BAD_MEASUREMENT, "bad_measurement"},
      {SAILOPT_CONTROL_MODEL_FAILURE, "model_failure"},
      {SAILOPT_CONTROL_SOLVER_FAILURE, "solver_failure"},
      {6, "unknown"},
      {-1, "unknown"},
  };
  size_t i;
  for (i = 0; i < sizeof names / sizeof names[0]; ++i) {
    CHECK(strcmp(sailopt_status_string((sailopt_status)names[i].code), names[i].name) == 0,
          "each status has the C++ library's name, and a value outside the enum is unknown");
  }
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_OPTIMAL), "optimal") == 0, "QpStatus::kOptimal's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_INFEASIBLE), "infeasible") == 0, "QpStatus::kInfeasible's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_UNBOUNDED), "unbounded") == 0, "QpStatus::kUnbounded's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_NON_CONVEX), "non_convex") == 0, "QpStatus::kNonConvex's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_INVALID_SETTINGS), "invalid_settings") == 0,
        "QpStatus::kInvalidSettings's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_ITERATION_LIMIT), "iteration_limit") == 0,
        "QpStatus::kIterationLimit's name");
  CHECK(strcmp(sailopt_qp_status_string(SAILOPT_QP_NUMERICAL_FAILURE), "numerical_failure") == 0,
        "QpStatus::kNumericalFailure's name");
  CHECK(strcmp(sailopt_qp_status_string((sailopt_qp_status)7), "unknown") == 0, "7 is no QpStatus");
  CHECK(strcmp(sailopt_model_status_string(SAILOPT_MODEL_OK), "ok") == 0, "ModelStatus::kOk's name");
  CHECK(strcmp(sailopt_model_status_string(SAILOPT_MODEL_ZERO_BOAT_SPEED), "zero_boat_speed") == 0,
        "ModelStatus::kZeroBoatSpeed's name");
  CHECK(strcmp(sailopt_model_status_string(SAILOPT_MODEL_ZERO_APPARENT_WIND), "zero_apparent_wind") == 0,
        "ModelStatus::kZeroApparentWind's name");
  CHECK(strcmp(sailopt_model_status_string(SAILOPT_MODEL_NON_FINITE), "non_finite") == 0,
        "ModelStatus::kNonFinite's name");
  CHECK(strcmp(sailopt_model_status_string(SAILOPT_MODEL_NO_WIND), "no_wind") == 0, "BeatStatus::kNoWind's name");
  CHECK(strcmp(sailopt_model_status_string((sailopt_model_status)-1), "unknown") == 0, "-1 is no ModelStatus");
  CHECK(strcmp(sailopt_model_status_string((sailopt_model_status)5), "unknown") == 0, "5 is no BeatStatus");
  for (i = 0; i < sizeof control_names / sizeof control_names[0]; ++i) {
    CHECK(strcmp(sailopt_control_status_string((sailopt_control_status)control_names[i].code),
                 control_names[i].name) == 0, "sailopt::ControlStatus's names; 6 and -1 are none");
  }
}

/* The argument checks of one family, sailopt_<name>_*, with N intervals.
 * `foreign` is a live handle of another family. */
#define TEST_ARGUMENT_CHECKS(name, NAME, foreign)                                                          \
  do {                                                                                                     \
    enum { kStates = (SAILOPT_##NAME##_N + 1) * SAILOPT_NX, kControls = SAILOPT_##NAME##_N * SAILOPT_NU }; \
    void* owner;                                                                                           \
    void* mem = aligned_block(&owner, SAILOPT_##NAME##_STORAGE_BYTES, 0);                                 \
    void* odd = (unsigned char*)mem + 8;                                                                   \
    sailopt_##name* h = NULL;                                                                              \
    sailopt_##name* bad;                                                                                   \
    sailopt_result r;                                                                                      \
    double xs[kStates + 1], us[kControls + 1];                                                             \
    memset(xs, 0, sizeof xs);                                                                              \
    memset(us, 0, sizeof us);                                                                              \
    CHECK(sailopt_##name##_init(NULL, SAILOPT_##NAME##_STORAGE_BYTES, &h) == SAILOPT_ERROR_NULL,          \
          "init refuses NULL storage");                                                                    \
    CHECK(sailopt_##name##_init(mem, SAILOPT_##NAME##_STORAGE_BYTES, NULL) == SAILOPT_ERROR_NULL,         \
          "init refuses a NULL handle pointer");                                                           \
    CHECK(sailopt_##name##_init(mem, SAILOPT_##NAME##_STORAGE_BYTES / 2, &h) ==                           \
              SAILOPT_ERROR_BUFFER_TOO_SMALL && h == NULL,                                                 \
          "init refuses half the storage and leaves the handle alone");                                   \
    CHECK(sailopt_##name##_init(mem, 0, &h) == SAILOPT_ERROR_BUFFER_TOO_SMALL, "init refuses 0 bytes");   \
    CHECK(sailopt_##name##_init(odd, SAILOPT_##NAME##_STORAGE_BYTES, &h) == SAILOPT_ERROR_MISALIGNED,     \
          "8 bytes past a 16-byte boundary is not SAILOPT_STORAGE_ALIGN-aligned");                         \
    /* A zeroed buffer and another family's handle are not handles of this family. */                     \
    memset(mem, 0, SAILOPT_##NAME##_STORAGE_BYTES);                                                        \
    bad = (sailopt_##name*)mem;                                                                            \
    CHECK(sailopt_##name##_solve(bad) == SAILOPT_ERROR_NOT_INITIALISED, "zeroed memory is no handle");     \
    CHECK(sailopt_##name##_solve((sailopt_##name*)odd) == SAILOPT_ERROR_NOT_INITIALISED,                   \
          "a misaligned pointer is no handle");                                                            \
    CHECK(sailopt_##name##_solve((sailopt_##name*)(void*)(foreign)) == SAILOPT_ERROR_NOT_INITIALISED,     \
          "another family's handle is refused");                                                           \
    CHECK(sailopt_##name##_set_wind(bad, -5.0, 0.0) == SAILOPT_ERROR_NOT_INITIALISED, "set_wind checks"); \
    CHECK(sailopt_##name##_set_guess(bad, xs, kStates, us, kControls) == SAILOPT_ERROR_NOT_INITIALISED,   \
          "set_guess checks the handle");                                                                  \
    CHECK(sailopt_##name##_clear_guess(bad) == SAILOPT_ERROR_NOT_INITIALISED, "clear_guess checks");       \
    CHECK(sailopt_##name##_set_max_iterations(bad, 10) == SAILOPT_ERROR_NOT_INITIALISED, "checks");        \
    CHECK(sailopt_##name##_result(bad, &r) == SAILOPT_ERROR_NOT_INITIALISED, "result checks the handle");  \
    CHECK(sailopt_##name##_states(bad, xs, kStates) == SAILOPT_ERROR_NOT_INITIALISED, "states checks");    \
    CHECK(sailopt_##name##_controls(bad, us, kControls) == SAILOPT_ERROR_NOT_INITIALISED, "checks");       \
    /* NULL handles. */                                                                                    \
    CHECK(sailopt_##name##_set_wind(NULL, -5.0, 0.0) == SAILOPT_ERROR_NULL, "set_wind: NULL handle");      \
    CHECK(sailopt_##name##_set_guess(NULL, xs, kStates, us, kControls) == SAILOPT_ERROR_NULL, "NULL");     \
    CHECK(sailopt_##name##_clear_guess(NULL) == SAILOPT_ERROR_NULL, "clear_guess: NULL handle");           \
    CHECK(sailopt_##name##_set_max_iterations(NULL, 10) == SAILOPT_ERROR_NULL, "NULL handle");             \
    CHECK(sailopt_##name##_solve(NULL) == SAILOPT_ERROR_NULL, "solve: NULL handle");                       \
    CHECK(sailopt_##name##_result(NULL, &r) == SAILOPT_ERROR_NULL, "result: NULL handle");                 \
    CHECK(sailopt_##name##_states(NULL, xs, kStates) == SAILOPT_ERROR_NULL, "states: NULL handle");        \
    CHECK(sailopt_##name##_controls(NULL, us, kControls) == SAILOPT_ERROR_NULL, "controls: NULL handle");  \
    /* A live handle: bad arguments change nothing. */                                                     \
    CHECK(sailopt_##name##_init(mem, SAILOPT_##NAME##_STORAGE_BYTES, &h) == SAILOPT_OK && h == mem,        \
          "init succeeds on enough aligned storage, and the handle is the storage");                       \
    CHECK(sailopt_##name##_result(h, &r) == SAILOPT_ERROR_NO_RESULT, "no solve yet");                      \
    CHECK(sailopt_##name##_result(h, NULL) == SAILOPT_ERROR_NULL, "result: NULL output");                  \
    CHECK(sailopt_##name##_states(h, xs, kStates) == SAILOPT_ERROR_NO_RESULT, "no trajectory yet");        \
    CHECK(sailopt_##name##_controls(h, us, kControls) == SAILOPT_ERROR_NO_RESULT, "no trajectory yet");    \
    CHECK(sailopt_##name##_states(h, NULL, kStates) == SAILOPT_ERROR_NULL, "states: NULL output");         \
    CHECK(sailopt_##name##_controls(h, NULL, kControls) == SAILOPT_ERROR_NULL, "controls: NULL output");   \
    CHECK(sailopt_##name##_states(h, xs, kStates - 1) == SAILOPT_ERROR_BUFFER_TOO_SMALL, "one short");     \
    CHECK(sailopt_##name##_controls(h, us, kControls - 1) == SAILOPT_ERROR_BUFFER_TOO_SMALL, "one short"); \
    CHECK(sailopt_##name##_set_wind(h, NAN, 0.0) == SAILOPT_ERROR_BAD_VALUE, "a NaN wind is refused");     \
    CHECK(sailopt_##name##_set_wind(h, -5.0, INFINITY) == SAILOPT_ERROR_BAD_VALUE, "an infinite wind");    \
    CHECK(sailopt_##name##_set_max_iterations(h, 0) == SAILOPT_ERROR_BAD_VALUE, "a limit below 1");        \
    CHECK(sailopt_##name##_set_guess(h, NULL, kStates, us, kControls) == SAILOPT_ERROR_NULL, "NULL states");\
    CHECK(sailopt_##name##_set_guess(h, xs, kStates, NULL, kControls) == SAILOPT_ERROR_NULL, "NULL ctrls"); \
    CHECK(sailopt_##name##_set_guess(h, xs, kStates - 1, us, kControls) == SAILOPT_ERROR_BUFFER_TOO_SMALL,  \
          "one state value short");                                                                        \
    CHECK(sailopt_##name##_set_guess(h, xs, kStates, us, kControls - 1) == SAILOPT_ERROR_BUFFER_TOO_SMALL,  \
          "one control value short");                                                                      \
    CHECK(sailopt_##name##_set_guess(h, xs, kStates + 1, us, kControls) == SAILOPT_ERROR_BAD_VALUE,         \
          "a longer layout is another problem's");                                                         \
    CHECK(sailopt_##name##_set_guess(h, xs, kStates, us, kControls + 1) == SAILOPT_ERROR_BAD_VALUE,         \
          "a longer layout is another problem's");                                                         \
    CHECK(sailopt_##name##_set_wind(h, -5.0, 0.0) == SAILOPT_OK, "the paper's wind (26) is accepted");    \
    CHECK(sailopt_##name##_set_max_iterations(h, 100) == SAILOPT_OK, "the default limit is accepted");    \
    CHECK(sailopt_##name##_clear_guess(h) == SAILOPT_OK, "clear_guess on a live handle");                  \
    free(owner);                                                                                           \
  } while (0)

/* Solves close-hauled through the C API: the paper's (37), then warm, then
 * each reachable failure with its cause. */
static void test_close_hauled_solves(void) {
  enum { kStates = (SAILOPT_CLOSE_HAULED_N + 1) * SAILOPT_NX, kControls = SAILOPT_CLOSE_HAULED_N * SAILOPT_NU };
  void* owner;
  void* mem = aligned_block(&owner, SAILOPT_CLOSE_HAULED_STORAGE_BYTES, 0);
  sailopt_close_hauled* h;
  sailopt_result r;
  double xs[kStates], us[kControls], zero_speed[kStates];
  int cold_iterations;
  CHECK(sailopt_close_hauled_init(mem, SAILOPT_CLOSE_HAULED_STORAGE_BYTES, &h) == SAILOPT_OK, "enough storage");

  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_OK, "the paper's guess converges (README: 15 iterations)");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_OK && r.status == SAILOPT_OK, "the result is the solve's");
  CHECK(fabs(r.vmg - 4.6432) < 5e-5, "v_x = 4.6432 m/s, the paper's (37) to its printed digits");
  CHECK(fabs(r.objective + r.vmg) < 1e-12, "the objective is -v_{z,x,N} (32)");
  CHECK(r.stationarity <= 1e-8 && r.feasibility <= 1e-9 && r.complementarity <= 1e-9,
        "solved means within SqpSettings' tolerances");
  CHECK(r.iterations > 0 && r.qp_iterations > 0, "the paper's guess is not a KKT point");
  CHECK(r.qp_status == SAILOPT_QP_OPTIMAL && r.model_status == SAILOPT_MODEL_OK, "no cause on success");
  CHECK(sailopt_close_hauled_states(h, xs, kStates) == SAILOPT_OK, "a trajectory after a solve");
  CHECK(sailopt_close_hauled_controls(h, us, kControls) == SAILOPT_OK, "controls after a solve");
  CHECK(xs[SAILOPT_NX + 3] == r.vmg, "vmg is v_x at node N: states are row-major [gamma, px, py, vx, vy]");
  CHECK(fabs(xs[1]) < 1e-9 && fabs(xs[2]) < 1e-9, "(29) p_{z,0} = 0");
  CHECK(fabs(us[1] - 9.6073 * 3.14159265358979 / 180) < 1e-5, "alpha = 9.6073 deg, the paper's (38)");
  cold_iterations = r.iterations;

  CHECK(sailopt_close_hauled_set_guess(h, xs, kStates, us, kControls) == SAILOPT_OK, "the solution as a guess");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_OK, "a warm start at the solution stays solved");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_OK && r.iterations <= 3 && r.iterations < cold_iterations,
        "from the solution only the multipliers (which start at zero) are to find: 2 iterations here, 15 cold");

  CHECK(sailopt_close_hauled_clear_guess(h) == SAILOPT_OK, "back to the paper's guess");
  CHECK(sailopt_close_hauled_set_max_iterations(h, 1) == SAILOPT_OK, "a limit of one iteration");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_ERROR_NO_RESULT, "a new limit forgets the last result");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_ITERATION_LIMIT, "the paper's guess needs more than one");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_OK && r.status == SAILOPT_ITERATION_LIMIT &&
            r.iterations == 1, "the result says so, after exactly the limit");
  CHECK(sailopt_close_hauled_states(h, xs, kStates) == SAILOPT_OK, "a failed solve still has its last iterate");
  CHECK(sailopt_close_hauled_set_max_iterations(h, 100) == SAILOPT_OK, "the default limit again");

  memcpy(zero_speed, xs, sizeof xs);
  zero_speed[3] = zero_speed[4] = zero_speed[SAILOPT_NX + 3] = zero_speed[SAILOPT_NX + 4] = 0.0;
  CHECK(sailopt_close_hauled_set_guess(h, zero_speed, kStates, us, kControls) == SAILOPT_OK, "any finite guess");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_EVALUATION_FAILURE, "|v| = 0 is a singular point of the model");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_OK && r.model_status == SAILOPT_MODEL_ZERO_BOAT_SPEED,
        "the cause is kept: (12), (19) undefined at |v| = 0");

  zero_speed[0] = NAN;
  CHECK(sailopt_close_hauled_set_guess(h, zero_speed, kStates, us, kControls) == SAILOPT_ERROR_BAD_VALUE,
        "a NaN state in the guess is refused");
  zero_speed[0] = 0.0;
  us[kControls - 1] = INFINITY;
  CHECK(sailopt_close_hauled_set_guess(h, zero_speed, kStates, us, kControls) == SAILOPT_ERROR_BAD_VALUE,
        "an infinite control in the guess is refused");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_EVALUATION_FAILURE && sailopt_close_hauled_result(h, &r) == SAILOPT_OK &&
            r.model_status == SAILOPT_MODEL_ZERO_BOAT_SPEED,
        "a refused guess changes nothing: the zero-speed guess set before is still the one solved from");

  /* The paper's guess starts at v = (2, 2) m/s (55): that wind is no apparent wind. */
  CHECK(sailopt_close_hauled_clear_guess(h) == SAILOPT_OK && sailopt_close_hauled_set_wind(h, 2.0, 2.0) == SAILOPT_OK,
        "a finite wind");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_EVALUATION_FAILURE, "the guess's simulation fails at s = 0");
  CHECK(sailopt_close_hauled_result(h, &r) == SAILOPT_OK && r.model_status == SAILOPT_MODEL_ZERO_APPARENT_WIND &&
            r.iterations == 0, "the cause is kept: (11), (18) undefined at |s| = 0, before any iteration");
  CHECK(sailopt_close_hauled_states(h, xs, kStates) == SAILOPT_ERROR_NO_RESULT, "no iterate when the guess failed");
  free(owner);
}

/* tack7 and tack10 solve from the paper's guess (README: 14 and 13 iterations). */
static void test_tacks_solve(void) {
  void* owner7;
  void* owner10;
  sailopt_tack7* t7;
  sailopt_tack10* t10;
  sailopt_result r;
  double xs[(SAILOPT_TACK10_N + 1) * SAILOPT_NX], us[SAILOPT_TACK10_N * SAILOPT_NU];
  CHECK(sailopt_tack7_init(aligned_block(&owner7, SAILOPT_TACK7_STORAGE_BYTES, 0), SAILOPT_TACK7_STORAGE_BYTES,
                           &t7) == SAILOPT_OK, "enough storage");
  CHECK(sailopt_tack10_init(aligned_block(&owner10, SAILOPT_TACK10_STORAGE_BYTES, 0), SAILOPT_TACK10_STORAGE_BYTES,
                            &t10) == SAILOPT_OK, "enough storage");
  CHECK(sailopt_tack7_solve(t7) == SAILOPT_OK, "tack7 converges from appendix B");
  CHECK(sailopt_tack7_result(t7, &r) == SAILOPT_OK && fabs(r.vmg - 4.1579) < 1e-4,
        "the verified local optimum of the README, vmg 4.1579 m/s");
  CHECK(sailopt_tack10_solve(t10) == SAILOPT_OK, "tack10 converges from appendix B");
  CHECK(sailopt_tack10_result(t10, &r) == SAILOPT_OK && fabs(r.vmg - 4.3452) < 1e-4,
        "the verified local optimum of the README, vmg 4.3452 m/s");
  CHECK(sailopt_tack10_states(t10, xs, sizeof xs / sizeof xs[0]) == SAILOPT_OK, "a trajectory");
  CHECK(sailopt_tack10_controls(t10, us, sizeof us / sizeof us[0]) == SAILOPT_OK, "controls");
  CHECK(fabs(xs[SAILOPT_TACK10_N * SAILOPT_NX + 1] / (SAILOPT_TACK10_N * 0.3) - r.vmg) < 1e-12,
        "vmg = p_{z,x,N} / (N dt), (51)-(52)");
  CHECK(fabs(xs[SAILOPT_TACK10_N * SAILOPT_NX] + xs[0]) < 1e-8, "(44) gamma_N = -gamma_0: the boat has tacked");
  {
    void* owner;
    void* mem = aligned_block(&owner, SAILOPT_CLOSE_HAULED_STORAGE_BYTES, 0);
    sailopt_close_hauled* ch;
    CHECK(sailopt_close_hauled_init(mem, SAILOPT_CLOSE_HAULED_STORAGE_BYTES, &ch) == SAILOPT_OK, "storage");
    TEST_ARGUMENT_CHECKS(close_hauled, CLOSE_HAULED, t10);
    TEST_ARGUMENT_CHECKS(tack7, TACK7, ch);
    TEST_ARGUMENT_CHECKS(tack10, TACK10, t7);
    free(owner);
  }
  free(owner7);
  free(owner10);
}

/* The controller (sailopt_controller_*): the channel beat's N = 10 MPC. */
#define DEG (3.14159265358979323846 / 180.0)
enum {
  kCtlStates = (SAILOPT_CONTROLLER_N + 1) * SAILOPT_CONTROLLER_NX,
  kCtlControls = SAILOPT_CONTROLLER_N * SAILOPT_CONTROLLER_NU
};
/* The task's start (channel_beat.hpp): the close-hauled optimum (37)-(39) on
 * the starboard board at the centre line, alpha_prev the sail's angle there. */
static const double kBeatStart[SAILOPT_CONTROLLER_NX] = {-0.3922 * DEG, 0.0, 0.0, 4.6432, 3.8115, 9.6073 * DEG};

static sailopt_controller* controller_in(void** owner, sailopt_controller_mode mode, int max_iterations) {
  sailopt_controller* h = NULL;
  void* mem = aligned_block(owner, SAILOPT_CONTROLLER_STORAGE_BYTES, 0);
  CHECK(sailopt_controller_init(mem, SAILOPT_CONTROLLER_STORAGE_BYTES, mode, max_iterations, &h) == SAILOPT_OK &&
            h == mem, "init succeeds on enough aligned storage, and the handle is the storage");
  if (h == NULL) abort();
  return h;
}

/* Every function refuses NULL, and memory no controller init made. */
static void test_controller_handles(sailopt_controller* bad, sailopt_status expected, const char* reason) {
  double xs[kCtlStates], us[kCtlControls];
  sailopt_control c;
  CHECK(sailopt_controller_set_wind(bad, -5.0, 0.0) == expected, reason);
  CHECK(sailopt_controller_set_state(bad, kBeatStart, SAILOPT_CONTROLLER_NX) == expected, reason);
  CHECK(sailopt_controller_step(bad) == expected, reason);
  CHECK(sailopt_controller_prepare(bad) == expected, reason);
  CHECK(sailopt_controller_feedback(bad) == expected, reason);
  CHECK(sailopt_controller_reset(bad) == expected, reason);
  CHECK(sailopt_controller_result(bad, &c) == expected, reason);
  CHECK(sailopt_controller_states(bad, xs, kCtlStates) == expected, reason);
  CHECK(sailopt_controller_controls(bad, us, kCtlControls) == expected, reason);
  memset(xs, 0, sizeof xs);
  memset(us, 0, sizeof us);
  CHECK(sailopt_controller_reset_to(bad, xs, kCtlStates, us, kCtlControls) == expected, reason);
}

static void test_controller_arguments(void) {
  void* owner;
  void* mem = aligned_block(&owner, SAILOPT_CONTROLLER_STORAGE_BYTES, 0);
  void* odd = (unsigned char*)mem + 8;
  void* tack_owner;
  void* live_owner;
  void* tack_mem = aligned_block(&tack_owner, SAILOPT_TACK7_STORAGE_BYTES, 0);
  sailopt_tack7* tack;
  sailopt_controller* h = NULL;
  const size_t bytes = SAILOPT_CONTROLLER_STORAGE_BYTES;
  CHECK(sailopt_controller_init(NULL, bytes, SAILOPT_CONTROLLER_SQP, 10, &h) == SAILOPT_ERROR_NULL, "NULL storage");
  CHECK(sailopt_controller_init(mem, bytes, SAILOPT_CONTROLLER_SQP, 10, NULL) == SAILOPT_ERROR_NULL,
        "a NULL handle pointer");
  CHECK(sailopt_controller_init(mem, bytes - 512, SAILOPT_CONTROLLER_SQP, 10, &h) == SAILOPT_ERROR_BUFFER_TOO_SMALL,
        "the C++ side asserts that the constant is less than 512 bytes over sizeof");
  CHECK(sailopt_controller_init(odd, bytes, SAILOPT_CONTROLLER_RTI, 10, &h) == SAILOPT_ERROR_MISALIGNED,
        "8 bytes past a 16-byte boundary");
  CHECK(sailopt_controller_init(mem, bytes, (sailopt_controller_mode)2, 10, &h) == SAILOPT_ERROR_BAD_VALUE,
        "2 is no mode");
  CHECK(sailopt_controller_init(mem, bytes, SAILOPT_CONTROLLER_SQP, 0, &h) == SAILOPT_ERROR_BAD_VALUE,
        "a cap below one iteration");
  CHECK(h == NULL, "a refused init leaves the handle alone");
  test_controller_handles(NULL, SAILOPT_ERROR_NULL, "a NULL handle is refused");
  memset(mem, 0, bytes);
  test_controller_handles((sailopt_controller*)mem, SAILOPT_ERROR_NOT_INITIALISED, "zeroed memory is no handle");
  test_controller_handles((sailopt_controller*)odd, SAILOPT_ERROR_NOT_INITIALISED, "a misaligned pointer");
  CHECK(sailopt_tack7_init(tack_mem, SAILOPT_TACK7_STORAGE_BYTES, &tack) == SAILOPT_OK, "enough storage");
  test_controller_handles((sailopt_controller*)(void*)tack, SAILOPT_ERROR_NOT_INITIALISED,
                          "a problem's handle is no controller");
  CHECK(sailopt_tack7_solve((sailopt_tack7*)controller_in(&live_owner, SAILOPT_CONTROLLER_SQP, 10)) ==
            SAILOPT_ERROR_NOT_INITIALISED, "and a controller is no problem's handle");
  free(live_owner);
  free(tack_owner);
  free(owner);
}

/* Call order and buffers on a live controller: errors that change nothing. */
static void test_controller_call_order(void) {
  void* owner;
  sailopt_controller* h = controller_in(&owner, SAILOPT_CONTROLLER_SQP, SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS);
  sailopt_control c;
  double xs[kCtlStates], us[kCtlControls];
  CHECK(sailopt_controller_step(h) == SAILOPT_ERROR_NO_MEASUREMENT, "no state set yet");
  CHECK(sailopt_controller_result(h, &c) == SAILOPT_ERROR_NO_RESULT, "no control yet");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_ERROR_NO_RESULT, "no plan yet");
  CHECK(sailopt_controller_controls(h, us, kCtlControls) == SAILOPT_ERROR_NO_RESULT, "no plan yet");
  CHECK(sailopt_controller_prepare(h) == SAILOPT_ERROR_WRONG_MODE, "prepare is RTI's");
  CHECK(sailopt_controller_feedback(h) == SAILOPT_ERROR_WRONG_MODE, "feedback is RTI's");
  CHECK(sailopt_controller_set_state(h, NULL, SAILOPT_CONTROLLER_NX) == SAILOPT_ERROR_NULL, "NULL state");
  CHECK(sailopt_controller_set_state(h, kBeatStart, SAILOPT_NX) == SAILOPT_ERROR_BUFFER_TOO_SMALL,
        "the paper's 5 values lack alpha_prev");
  CHECK(sailopt_controller_set_state(h, xs, SAILOPT_CONTROLLER_NX + 1) == SAILOPT_ERROR_BAD_VALUE,
        "7 values are another layout");
  CHECK(sailopt_controller_step(h) == SAILOPT_ERROR_NO_MEASUREMENT, "the refused states were not taken");
  CHECK(sailopt_controller_set_state(h, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "a state");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK, "a step with a state");
  CHECK(sailopt_controller_result(h, NULL) == SAILOPT_ERROR_NULL, "NULL output");
  CHECK(sailopt_controller_states(h, NULL, kCtlStates) == SAILOPT_ERROR_NULL, "NULL output");
  CHECK(sailopt_controller_controls(h, NULL, kCtlControls) == SAILOPT_ERROR_NULL, "NULL output");
  CHECK(sailopt_controller_states(h, xs, kCtlStates - 1) == SAILOPT_ERROR_BUFFER_TOO_SMALL, "one value short");
  CHECK(sailopt_controller_controls(h, us, kCtlControls - 1) == SAILOPT_ERROR_BUFFER_TOO_SMALL, "one short");
  CHECK(sailopt_controller_reset(h) == SAILOPT_OK, "reset a live controller");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_ERROR_NO_RESULT, "reset forgets the plan");
  CHECK(sailopt_controller_result(h, &c) == SAILOPT_OK, "but not the last control");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK,
        "the next step starts a plan cold from the state set last");
  free(owner);
}

/* Steps with the plan's prediction as the next measurement (a plant that is
 * the controller's own model); checks each control. Returns the last px. */
static double sail(sailopt_controller* h, int periods, sailopt_control_status expected, int max_iterations) {
  double xs[kCtlStates];
  sailopt_control c;
  int k;
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK, "the plan whose node 0 is the measurement");
  for (k = 0; k < periods; ++k) {
    const double px = xs[1];
    CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK, "a control");
    CHECK(c.status == expected && !c.fallback && c.safe, "steady sailing in the paper's wind needs no fallback");
    CHECK(c.iterations >= 0 && c.iterations <= max_iterations, "within the cap (0: the plan is already a KKT point)");
    CHECK(fabs(c.control[0]) <= 2.0 * DEG + 1e-12 && fabs(c.control[1]) <= 12.0 * DEG + 1e-12,
          "|omega| <= 2 deg/s (28), |alpha| <= 12 deg (27)");
    CHECK(c.slack >= 0.0 && c.slack < 1e-6, "near the centre line the channel needs no slack");
    CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK, "the plan after the step");
    CHECK(fabs(xs[5] - c.control[1]) < 1e-8, "the plan's node 0 follows the applied alpha (alpha_prev+ = alpha)");
    CHECK(xs[1] - px > 1.2 && xs[1] - px < 1.6,
          "one period (0.3 s) at vx ~ 4.6 m/s against the wind: px grows ~1.39 m");
    CHECK(sailopt_controller_set_state(h, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the next measurement");
  }
  return xs[1];
}

static void test_controller_sqp(void) {
  void* owner;
  sailopt_controller* h = controller_in(&owner, SAILOPT_CONTROLLER_SQP, 50);
  sailopt_control c;
  double xs[kCtlStates], us[kCtlControls];
  CHECK(sailopt_controller_set_state(h, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the start");
  CHECK(sailopt_controller_set_wind(h, -5.0, 0.0) == SAILOPT_OK, "the paper's wind (26)");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK, "a control");
  CHECK(c.status == SAILOPT_CONTROL_CONVERGED && c.sqp_status == SAILOPT_OK && c.iterations <= 50,
        "the first step's plan is solved to convergence from the cold guess (as in RTI mode)");
  CHECK(c.stationarity <= 1e-6 && c.feasibility <= 1e-6 && c.complementarity <= 1e-6,
        "converged means within the controller's KKT tolerances (1e-6, ControllerSettings)");
  CHECK(c.qp_status == SAILOPT_QP_OPTIMAL && c.model_status == SAILOPT_MODEL_OK, "no cause on success");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK, "a plan");
  CHECK(sailopt_controller_controls(h, us, kCtlControls) == SAILOPT_OK, "its controls");
  CHECK(fabs(xs[1] - 0.3 * kBeatStart[3]) < 0.1, "node 0 is predicted 0.3 s ahead: px ~ vx dt (1.43 m here)");
  CHECK(us[(SAILOPT_CONTROLLER_N - 1) * SAILOPT_CONTROLLER_NU + 1] ==
            us[(SAILOPT_CONTROLLER_N - 2) * SAILOPT_CONTROLLER_NU + 1], "the shift repeats the last control");
  CHECK(sailopt_controller_set_state(h, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the prediction as measurement");
  CHECK(sail(h, 6, SAILOPT_CONTROL_CONVERGED, 5) > 8.0,
        "warm-started from its plan a steady period needs a few iterations (the controller's default cap of 10 "
        "allows for 1-3 and the tack start); 7 periods make ~10 m");
  free(owner);
}

/* A cold start from the caller's trajectory: controller b, given a's
 * shifted plan as its guess at a's next state, solves its plan at once and
 * reaches the control a reaches warm. */
static void test_controller_reset_to(void) {
  void* owner_a;
  void* owner_b;
  sailopt_controller* a = controller_in(&owner_a, SAILOPT_CONTROLLER_SQP, 50);
  sailopt_controller* b = controller_in(&owner_b, SAILOPT_CONTROLLER_SQP, 50);
  double xs[kCtlStates] = {0}, us[kCtlControls] = {0};
  sailopt_control first, warm, guessed;
  CHECK(sailopt_controller_reset_to(b, xs, kCtlStates, us, kCtlControls) == SAILOPT_ERROR_NO_MEASUREMENT,
        "node 0 is the measurement: none set yet");
  CHECK(sailopt_controller_set_state(a, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK &&
            sailopt_controller_step(a) == SAILOPT_OK && sailopt_controller_result(a, &first) == SAILOPT_OK &&
            first.status == SAILOPT_CONTROL_CONVERGED,
        "a's cold first step");
  CHECK(sailopt_controller_states(a, xs, kCtlStates) == SAILOPT_OK &&
            sailopt_controller_controls(a, us, kCtlControls) == SAILOPT_OK, "a's plan, shifted one period");
  CHECK(sailopt_controller_set_state(a, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK &&
            sailopt_controller_set_state(b, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the same next state");
  CHECK(sailopt_controller_reset_to(b, NULL, kCtlStates, us, kCtlControls) == SAILOPT_ERROR_NULL, "NULL states");
  CHECK(sailopt_controller_reset_to(b, xs, kCtlStates - 1, us, kCtlControls) == SAILOPT_ERROR_BUFFER_TOO_SMALL,
        "one state value short");
  CHECK(sailopt_controller_reset_to(b, xs, kCtlStates, us, kCtlControls + 1) == SAILOPT_ERROR_BAD_VALUE,
        "one control value over: another layout");
  us[3] = NAN;
  CHECK(sailopt_controller_reset_to(b, xs, kCtlStates, us, kCtlControls) == SAILOPT_ERROR_BAD_VALUE, "a NaN");
  CHECK(sailopt_controller_controls(b, us, kCtlControls) == SAILOPT_ERROR_NO_RESULT, "the refusals made no plan");
  CHECK(sailopt_controller_controls(a, us, kCtlControls) == SAILOPT_OK, "a's controls again");
  CHECK(sailopt_controller_reset_to(b, xs, kCtlStates, us, kCtlControls) == SAILOPT_OK, "the guess taken");
  CHECK(sailopt_controller_step(a) == SAILOPT_OK && sailopt_controller_result(a, &warm) == SAILOPT_OK &&
            sailopt_controller_step(b) == SAILOPT_OK && sailopt_controller_result(b, &guessed) == SAILOPT_OK,
        "both step from the same state");
  CHECK(guessed.status == SAILOPT_CONTROL_CONVERGED && !guessed.fallback && warm.status == SAILOPT_CONTROL_CONVERGED,
        "both converge");
  CHECK(guessed.iterations <= warm.iterations,
        "the cold start from the trajectory solved the plan (as the SQP mode's reset does): the step needs no more "
        "iterations than a's warm one");
  CHECK(fabs(guessed.control[0] - warm.control[0]) < 1e-2 * DEG && fabs(guessed.control[1] - warm.control[1]) <
            1e-2 * DEG, "one KKT point: both within the 1e-6 KKT tolerances, controls equal to a hundredth of a degree");
  free(owner_b);
  free(owner_a);
}

/* A refused measurement or a failing model: the last plan's control. */
static void expect_fallback(sailopt_controller* h, sailopt_control_status status, sailopt_model_status cause,
                            const char* reason) {
  double us[kCtlControls];
  sailopt_control c;
  CHECK(sailopt_controller_controls(h, us, kCtlControls) == SAILOPT_OK, "the plan before the step");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK,
        "a fallback is a control too");
  CHECK(c.status == status && c.model_status == cause && c.fallback, reason);
  CHECK(c.control[0] == us[0] && c.control[1] == us[1], "the fallback is the plan's first control, within bounds");
}

static void test_controller_fallbacks(void) {
  void* owner;
  sailopt_controller* h = controller_in(&owner, SAILOPT_CONTROLLER_SQP, 50);
  double x[SAILOPT_CONTROLLER_NX];
  sailopt_control c;
  memcpy(x, kBeatStart, sizeof x);
  CHECK(sailopt_controller_set_state(h, x, SAILOPT_CONTROLLER_NX) == SAILOPT_OK && sailopt_controller_step(h) ==
            SAILOPT_OK, "a first plan");
  x[3] = NAN;
  CHECK(sailopt_controller_set_state(h, x, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "a measurement is taken as given");
  expect_fallback(h, SAILOPT_CONTROL_BAD_MEASUREMENT, SAILOPT_MODEL_NON_FINITE, "a NaN velocity is refused");
  x[3] = x[4] = 0.0;
  CHECK(sailopt_controller_set_state(h, x, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "a boat at rest");
  expect_fallback(h, SAILOPT_CONTROL_MODEL_FAILURE, SAILOPT_MODEL_ZERO_BOAT_SPEED, "(12), (19) undefined at |v| = 0");
  memcpy(x, kBeatStart, sizeof x);
  CHECK(sailopt_controller_set_state(h, x, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "a good state again");
  CHECK(sailopt_controller_set_wind(h, 0.1, 0.2) == SAILOPT_OK, "a wind is taken as given");
  expect_fallback(h, SAILOPT_CONTROL_BAD_MEASUREMENT, SAILOPT_MODEL_NO_WIND, "below 0.5 m/s no upwind direction");
  CHECK(sailopt_controller_set_wind(h, -5.0, INFINITY) == SAILOPT_OK, "an infinite wind, taken");
  expect_fallback(h, SAILOPT_CONTROL_BAD_MEASUREMENT, SAILOPT_MODEL_NON_FINITE, "and refused by the step");
  CHECK(sailopt_controller_set_wind(h, -5.0, 0.0) == SAILOPT_OK && sailopt_controller_step(h) == SAILOPT_OK &&
            sailopt_controller_result(h, &c) == SAILOPT_OK, "the paper's wind again");
  CHECK(!c.fallback && c.safe && c.status == SAILOPT_CONTROL_CONVERGED, "the controller recovers");
  free(owner);
}

static void test_controller_iteration_cap(void) {
  void* owner;
  sailopt_controller* h = controller_in(&owner, SAILOPT_CONTROLLER_SQP, 1);
  sailopt_control c;
  double jumped[SAILOPT_CONTROLLER_NX];
  int k;
  CHECK(sailopt_controller_set_state(h, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the start");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK, "a control");
  CHECK(c.status == SAILOPT_CONTROL_CONVERGED, "the first plan is solved to convergence, not to the per-call cap");
  /* A measurement far from the plan's prediction (heading +3 deg, v_x -0.5
   * m/s): the boat's lift and drag are nonlinear in both, so one SQP
   * iteration from the shifted plan is not a KKT point. */
  for (k = 0; k < SAILOPT_CONTROLLER_NX; ++k) jumped[k] = kBeatStart[k];
  jumped[0] += 3.0 * DEG;
  jumped[3] -= 0.5;
  CHECK(sailopt_controller_set_state(h, jumped, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "a jump");
  CHECK(sailopt_controller_step(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK, "a control");
  CHECK(c.status == SAILOPT_CONTROL_ITERATION_CAP && c.sqp_status == SAILOPT_ITERATION_LIMIT && c.iterations == 1,
        "one iteration after a jump is not a KKT point: the cap of 1 ends the call");
  CHECK(!c.fallback && fabs(c.control[0]) <= 2.0 * DEG && fabs(c.control[1]) <= 12.0 * DEG,
        "the last iterate's control is used, within its bounds");
  CHECK(c.stationarity > 1e-8 && isfinite(c.stationarity), "the residuals of that iterate: not converged");
  free(owner);
}

static void test_controller_rti(void) {
  void* sqp_owner;
  void* owner;
  sailopt_controller* sqp = controller_in(&sqp_owner, SAILOPT_CONTROLLER_SQP, 50);
  sailopt_controller* h = controller_in(&owner, SAILOPT_CONTROLLER_RTI, 10);
  sailopt_control c, reference;
  double xs[kCtlStates];
  CHECK(sailopt_controller_prepare(h) == SAILOPT_ERROR_NO_MEASUREMENT, "the first plan needs a state");
  CHECK(sailopt_controller_set_state(h, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the start");
  CHECK(sailopt_controller_feedback(h) == SAILOPT_ERROR_NOT_PREPARED, "feedback follows prepare");
  CHECK(sailopt_controller_prepare(h) == SAILOPT_OK, "the cold plan (a full SQP solve), linearised");
  CHECK(sailopt_controller_result(h, &c) == SAILOPT_ERROR_NO_RESULT, "prepare gives no control");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK && fabs(xs[1]) < 1e-12,
        "the cold plan starts at x0 (px = 0)");
  CHECK(sailopt_controller_feedback(h) == SAILOPT_OK && sailopt_controller_result(h, &c) == SAILOPT_OK, "control");
  CHECK(c.status == SAILOPT_CONTROL_RTI_STEP && c.iterations == 1 && !c.fallback && c.safe, "one QP step");
  CHECK(isinf(c.stationarity) && isinf(c.feasibility) && isinf(c.complementarity), "RTI computes no residuals");
  CHECK(sailopt_controller_feedback(h) == SAILOPT_ERROR_NOT_PREPARED, "one feedback per prepare");
  CHECK(sailopt_controller_set_state(sqp, kBeatStart, SAILOPT_CONTROLLER_NX) == SAILOPT_OK &&
            sailopt_controller_step(sqp) == SAILOPT_OK && sailopt_controller_result(sqp, &reference) == SAILOPT_OK,
        "the SQP controller from the same state, converged (test_controller_sqp)");
  CHECK(fabs(c.control[0] - reference.control[0]) < 1e-7 && fabs(c.control[1] - reference.control[1]) < 1e-7,
        "from its converged plan at the predicted x0, RTI's QP step is ~0: both give the KKT point's control");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK &&
            sailopt_controller_set_state(h, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the prediction as measurement");
  CHECK(sailopt_controller_prepare(h) == SAILOPT_OK && sailopt_controller_feedback(h) == SAILOPT_OK &&
            sailopt_controller_result(h, &c) == SAILOPT_OK && c.status == SAILOPT_CONTROL_RTI_STEP && c.safe,
        "a second period, split");
  CHECK(sailopt_controller_states(h, xs, kCtlStates) == SAILOPT_OK &&
            sailopt_controller_set_state(h, xs, SAILOPT_CONTROLLER_NX) == SAILOPT_OK, "the next measurement");
  /* 1 + 2: the feedback's QP step and the preparation's SQP iterations (the tack start is offered only near a side) */
  CHECK(sail(h, 5, SAILOPT_CONTROL_RTI_STEP, 3) > 8.0, "step = prepare + feedback; 7 periods make ~9.7 m");
  CHECK(sailopt_controller_reset(h) == SAILOPT_OK && sailopt_controller_feedback(h) == SAILOPT_ERROR_NOT_PREPARED,
        "reset drops the preparation with the plan");
  free(sqp_owner);
  free(owner);
}

int main(void) {
  test_status_strings();
  test_close_hauled_solves();
  test_tacks_solve();
  test_controller_arguments();
  test_controller_call_order();
  test_controller_sqp();
  test_controller_reset_to();
  test_controller_fallbacks();
  test_controller_iteration_cap();
  test_controller_rti();
  printf(failures == 0 ? "all C API checks passed\n" : "%d C API checks failed\n", failures);
  return failures == 0 ? 0 : 1;
}
