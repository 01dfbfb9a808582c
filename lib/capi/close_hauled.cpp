// SPDX-License-Identifier: BSD-2-Clause
// The C API's close-hauled family (sailopt.h), N = sailopt::CloseHauled::kN.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(close_hauled, sailopt::CloseHauled, SAILOPT_CLOSE_HAULED_STORAGE_BYTES, double, sailopt_result)
