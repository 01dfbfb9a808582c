// SPDX-License-Identifier: BSD-2-Clause
// The C API's tack10 family (sailopt.h), N = sailopt::Tack10::kN.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(tack10, sailopt::Tack10, SAILOPT_TACK10_STORAGE_BYTES, double, sailopt_result)
