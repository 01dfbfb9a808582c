// SPDX-License-Identifier: BSD-2-Clause
// The C API's float tack7 family (sailopt.h, sailopt_f32_tack7_*): its own
// object file, so that an image linking only the float families carries no
// double solver.
#include "instance.hpp"

SAILOPT_CAPI_DEFINE(f32_tack7, sailopt::Tack7In<float>, SAILOPT_F32_TACK7_STORAGE_BYTES, float, sailopt_f32_result)
