// SPDX-License-Identifier: BSD-2-Clause
// Number formatting without newlib's stdio, which allocates (no_heap.cpp):
// every printf-family path of newlib, nano or full, links malloc.
#pragma once

#include <array>
#include <cstdint>

namespace format {

// Sized for INT64_MIN and for the longest %.17g text, "-2.2250738585072014e-308".
inline constexpr std::size_t kIntegerChars = 21;
inline constexpr std::size_t kDoubleChars = 25;

// Decimal text of `value`, NUL-terminated.
std::array<char, kIntegerChars> integer(std::int64_t value);

// Text of `value` exactly as C's printf("%.17g") prints it with glibc (round
// to nearest, ties to even, on the exact binary value): enough digits that the
// host reads back the same double. NaN and infinities give "nan" and "inf",
// with a "-" if the sign bit is set.
std::array<char, kDoubleChars> g17(double value);

}  // namespace format
