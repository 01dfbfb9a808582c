// SPDX-License-Identifier: BSD-2-Clause
// The fuzz targets' input: bytes read one at a time, 0 once they run out (so
// a short input means "defaults" for everything after it).
#pragma once

#include <cstddef>
#include <cstdint>

namespace sailopt::fuzz {

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

}  // namespace sailopt::fuzz
