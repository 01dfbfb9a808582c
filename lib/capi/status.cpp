// SPDX-License-Identifier: BSD-2-Clause
// The C API's status names (sailopt.h). The solve outcomes and causes use the
// C++ library's names (to_string in core/sqp.hpp, core/qp.hpp, channel_beat.hpp),
// so that C and C++ callers, the CLI and the firmware print the same words.
#include "instance.hpp"
#include "sailopt/models/sailboat/channel_beat.hpp"

extern "C" {

const char* sailopt_status_string(sailopt_status status) {
  const int code = static_cast<int>(status);
  if (code == SAILOPT_OK) return "ok";
  if (code > SAILOPT_OK && code <= SAILOPT_INVALID_INPUT) {
    return sailopt::to_string(static_cast<sailopt::SqpStatus>(code));
  }
  switch (code) {
    case SAILOPT_ERROR_NULL: return "error_null";
    case SAILOPT_ERROR_BUFFER_TOO_SMALL: return "error_buffer_too_small";
    case SAILOPT_ERROR_MISALIGNED: return "error_misaligned";
    case SAILOPT_ERROR_NOT_INITIALISED: return "error_not_initialised";
    case SAILOPT_ERROR_BAD_VALUE: return "error_bad_value";
    case SAILOPT_ERROR_NO_RESULT: return "error_no_result";
    case SAILOPT_ERROR_NO_MEASUREMENT: return "error_no_measurement";
    case SAILOPT_ERROR_WRONG_MODE: return "error_wrong_mode";
    case SAILOPT_ERROR_NOT_PREPARED: return "error_not_prepared";
    default: return "unknown";
  }
}

const char* sailopt_qp_status_string(sailopt_qp_status status) {
  const int code = static_cast<int>(status);
  if (code < SAILOPT_QP_OPTIMAL || code > SAILOPT_QP_INVALID_SETTINGS) return "unknown";
  return sailopt::to_string(static_cast<sailopt::QpStatus>(code));
}

const char* sailopt_model_status_string(sailopt_model_status status) {
  const int code = static_cast<int>(status);
  // BeatStatus: ModelStatus's names and values, and the controller's kNoWind.
  if (code < SAILOPT_MODEL_OK || code > SAILOPT_MODEL_NO_WIND) return "unknown";
  return sailopt::to_string(static_cast<sailopt::BeatStatus>(code));
}

}  // extern "C"
