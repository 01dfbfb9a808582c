// SPDX-License-Identifier: BSD-2-Clause
// The C API's float close-hauled family (sailopt.h, sailopt_f32_close_hauled_*): its own
// object file, so that an image linking only the float families carries no
// double solver.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(f32_close_hauled, sailopt::CloseHauledIn<float>, SAILOPT_F32_CLOSE_HAULED_STORAGE_BYTES, float, sailopt_f32_result)
