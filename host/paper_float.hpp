// SPDX-License-Identifier: BSD-2-Clause
// `sailopt paper --float`: the paper's problems in double and in float side
// by side (docs/benchmarks.md).
#pragma once

namespace sailopt_host {
int command_paper_float();
}
