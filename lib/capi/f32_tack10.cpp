// SPDX-License-Identifier: BSD-2-Clause
// The C API's float tack10 family (sailopt.h, sailopt_f32_tack10_*): its own
// object file, so that an image linking only the float families carries no
// double solver.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(f32_tack10, sailopt::Tack10In<float>, SAILOPT_F32_TACK10_STORAGE_BYTES, float, sailopt_f32_result)
