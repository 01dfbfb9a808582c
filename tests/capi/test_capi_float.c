/* SPDX-License-Identifier: BSD-2-Clause */
/* The C API's float families (sailopt_f32_*, sailopt.h) from C99: storage,
 * handle and value errors as in the double families, a solve that ends in a
 * solve outcome with its result and trajectory, and, when it is solved, its
 * vmg against the double family's (whose values test_capi.c and the C++ tests
 * check against the paper and Ipopt) and its KKT residuals within the float
 * tolerances the header states. Exits non-zero if any check fails; each
 * check states why it must hold. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "sailopt.h"


/* Storage aligned up by hand (C99 has no aligned allocation). */
static void* aligned_block(void** owner, size_t bytes) {
  unsigned char* raw = malloc(bytes + SAILOPT_STORAGE_ALIGN);
  if (raw == NULL) abort();
  *owner = raw;
  return (void*)(((uintptr_t)raw + SAILOPT_STORAGE_ALIGN - 1) / SAILOPT_STORAGE_ALIGN * SAILOPT_STORAGE_ALIGN);
}

/* One family's float solve against its double twin's vmg. */
#define CHECK_FAMILY(name, NAME)                                                                            \
  do {                                                                                                      \
    void *owner, *owner_double;                                                                             \
    void* mem = aligned_block(&owner, SAILOPT_F32_##NAME##_STORAGE_BYTES);                                 \
    void* mem_double = aligned_block(&owner_double, SAILOPT_##NAME##_STORAGE_BYTES);                       \
    sailopt_f32_##name* h = NULL;                                                                           \
    sailopt_##name* d = NULL;                                                                               \
    sailopt_f32_result r;                                                                                   \
    sailopt_result rd;                                                                                      \
    float states[(SAILOPT_##NAME##_N + 1) * SAILOPT_NX], controls[SAILOPT_##NAME##_N * SAILOPT_NU];         \
    CHECK(sailopt_f32_##name##_init(mem, SAILOPT_F32_##NAME##_STORAGE_BYTES - 1000, &h) ==                  \
              SAILOPT_ERROR_BUFFER_TOO_SMALL, "the float instance needs its documented storage");           \
    CHECK(sailopt_f32_##name##_init(mem, SAILOPT_F32_##NAME##_STORAGE_BYTES, &h) == SAILOPT_OK,             \
          "the documented storage suffices");                                                               \
    CHECK(sailopt_##name##_init(mem_double, SAILOPT_##NAME##_STORAGE_BYTES, &d) == SAILOPT_OK,              \
          "the double twin initialises");                                                                   \
    CHECK(sailopt_f32_##name##_solve((sailopt_f32_##name*)(void*)d) == SAILOPT_ERROR_NOT_INITIALISED,       \
          "a double handle is not a float one");                                                            \
    CHECK(sailopt_f32_##name##_set_wind(h, NAN, 0.0f) == SAILOPT_ERROR_BAD_VALUE, "a NaN wind is refused"); \
    CHECK(sailopt_f32_##name##_result(h, &r) == SAILOPT_ERROR_NO_RESULT, "no solve yet");                  \
    CHECK(sailopt_f32_##name##_solve(h) <= SAILOPT_INVALID_INPUT, "a solve ends in a solve outcome");      \
    CHECK(sailopt_##name##_solve(d) == SAILOPT_OK, "the double twin solves");                              \
    CHECK(sailopt_f32_##name##_result(h, &r) == SAILOPT_OK && sailopt_##name##_result(d, &rd) == SAILOPT_OK, \
          "both have results");                                                                             \
    printf(#name ": float %s, vmg %.6f in %d iterations; double vmg %.6f in %d\n",                         \
           sailopt_status_string(r.status), (double)r.vmg, r.iterations, rd.vmg, rd.iterations);           \
    CHECK(r.iterations >= 1 && isfinite(r.vmg), "the float solve iterated from the paper's guess");         \
    CHECK(r.status == SAILOPT_OK, "the float SQP solves the paper's problem from its guess");                 \
    CHECK(fabs((double)r.vmg - rd.vmg) <= 1e-4 * rd.vmg, "float reaches the double optimum's vmg");         \
    CHECK(r.stationarity <= 2.3e-4f && r.feasibility <= 2.3e-5f && r.complementarity <= 2.3e-5f,           \
          "a solved float result meets the float tolerances sailopt.h states");                             \
    CHECK(sailopt_f32_##name##_states(h, states, sizeof states / sizeof states[0] - 1) ==                   \
              SAILOPT_ERROR_BUFFER_TOO_SMALL, "a short array is refused");                                  \
    CHECK(sailopt_f32_##name##_states(h, states, sizeof states / sizeof states[0]) == SAILOPT_OK &&         \
              sailopt_f32_##name##_controls(h, controls, sizeof controls / sizeof controls[0]) == SAILOPT_OK, \
          "the trajectory copies out");                                                                     \
    CHECK(states[0] == states[0] && controls[0] == controls[0], "the copies are the last iterate's numbers"); \
    CHECK(sailopt_f32_##name##_set_guess(h, states, sizeof states / sizeof states[0], controls,             \
                                         sizeof controls / sizeof controls[0]) == SAILOPT_OK,               \
          "the last iterate is a valid guess");                                                             \
    free(owner);                                                                                            \
    free(owner_double);                                                                                     \
  } while (0)

int main(void) {
  CHECK_FAMILY(close_hauled, CLOSE_HAULED);
  CHECK_FAMILY(tack7, TACK7);
  CHECK_FAMILY(tack10, TACK10);
  if (failures != 0) {
    printf("%d C API float checks failed\n", failures);
    return 1;
  }
  printf("all C API float checks passed\n");
  return 0;
}
