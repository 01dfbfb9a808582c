/* SPDX-License-Identifier: BSD-2-Clause */
/* The C API tests' check: counts a failure and prints the condition and why
 * it must hold, then goes on. */
#ifndef SAILOPT_TEST_CAPI_CHECK_H
#define SAILOPT_TEST_CAPI_CHECK_H

#include <stdio.h>

static int failures = 0;

#define CHECK(cond, reason)                                                    \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++failures;                                                              \
      printf("%s:%d: FAILED %s\n  because %s\n", __FILE__, __LINE__, #cond, reason); \
    }                                                                          \
  } while (0)

#endif
