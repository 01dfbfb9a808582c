// SPDX-License-Identifier: BSD-2-Clause
// One byte more than a region of the part holds, in RAM (.bss), in flash
// (.rodata) or in the CCM (.ccm): the link must fail with "region `RAM'
// overflowed", "region `FLASH' overflowed" or "region `CCM' overflowed"
// (tests firmware_link_fails_beyond_part_*). kBytes comes from the board
// (boards/<board>/board.cmake).
#include <cstddef>

#include "board.hpp"

namespace {
#ifdef SAILOPT_CANARY_FLASH
constexpr std::size_t kBytes = SAILOPT_CANARY_FLASH + 1;
const volatile unsigned char filler[kBytes] = {1};
#elif defined(SAILOPT_CANARY_CCM)
constexpr std::size_t kBytes = SAILOPT_CANARY_CCM + 1;
[[gnu::section(".ccm")]] volatile unsigned char filler[kBytes];
#else
constexpr std::size_t kBytes = SAILOPT_CANARY_RAM + 1;
volatile unsigned char filler[kBytes];
#endif
}  // namespace

int main() {
  board::write(filler[kBytes - 1] == 0 ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return 0;
}
