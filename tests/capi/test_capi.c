/* The C API (sailopt.h) from C99: every function of every family, every
 * error code, NULL pointers, short and misaligned buffers, foreign handles,
 * and the solve outcomes reachable from the C API. Exits non-zero if any
 * check fails; each check states why it must hold. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sailopt.h"

static int failures = 0;

#define CHECK(cond, reason)                                                    \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++failures;                                                              \
      printf("%s:%d: FAILED %s\n  because %s\n", __FILE__, __LINE__, #cond, reason); \
    }                                                                          \
  } while (0)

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
      {7, "unknown"},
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
  CHECK(strcmp(sailopt_model_status_string((sailopt_model_status)-1), "unknown") == 0, "-1 is no ModelStatus");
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

  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_OK, "the paper's guess converges (README: 14 iterations)");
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
        "from the solution only the multipliers (which start at zero) are to find: 2 iterations here, 14 cold");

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
  CHECK(sailopt_close_hauled_set_guess(h, zero_speed, kStates, us, kControls) == SAILOPT_OK,
        "values are the solver's to check");
  CHECK(sailopt_close_hauled_solve(h) == SAILOPT_INVALID_INPUT, "the SQP refuses a non-finite guess");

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

int main(void) {
  test_status_strings();
  test_close_hauled_solves();
  test_tacks_solve();
  printf(failures == 0 ? "all C API checks passed\n" : "%d C API checks failed\n", failures);
  return failures == 0 ? 0 : 1;
}
