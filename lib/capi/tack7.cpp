// SPDX-License-Identifier: BSD-2-Clause
// The C API's tack7 family (sailopt.h), N = sailopt::Tack7::kN.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(tack7, sailopt::Tack7, SAILOPT_TACK7_STORAGE_BYTES, double, sailopt_result)
