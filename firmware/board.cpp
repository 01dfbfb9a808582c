// SPDX-License-Identifier: BSD-2-Clause
#include "board.hpp"

#include <cstring>

#include "board_port.h"
#include "memory_map.h"

namespace {

// SysTick registers (ARMv7-M architecture reference manual, B3.3).
struct SysTick {
  volatile std::uint32_t ctrl;
  volatile std::uint32_t load;
  volatile std::uint32_t val;
  volatile std::uint32_t calib;
};
SysTick& systick() { return *reinterpret_cast<SysTick*>(0xE000E010u); }

constexpr std::uint32_t kCtrlEnable = 1u << 0;
constexpr std::uint32_t kCtrlTickInterrupt = 1u << 1;
constexpr std::uint32_t kCtrlProcessorClock = 1u << 2;
constexpr std::uint32_t kReload = 0xFFFFFF;  // 24-bit down-counter, period 2^24 ticks
constexpr std::uint64_t kPeriod = std::uint64_t{kReload} + 1;

volatile std::uint32_t wraps = 0;  // SysTick interrupts since the counter was enabled
std::uint64_t start_ticks = 0;

// Ticks since SysTick was enabled (plus a constant). VAL counts down and
// reloads kReload after 0; the wrap interrupt comes as VAL reaches 0, so while
// VAL reads 0 `wraps` already counts the new period: hence
// (kPeriod - val) mod kPeriod. Re-read if a wrap came between the two reads.
// firmware_selftest checks the count across wraps.
std::uint64_t ticks() {
  std::uint32_t count;
  std::uint32_t val;
  do {
    count = wraps;
    val = systick().val;
  } while (count != wraps);
  return count * kPeriod + ((kPeriod - val) & kReload);
}

}  // namespace

extern "C" void SysTick_Handler() { wraps = wraps + 1; }

namespace board {

void instruction_counter_start() {
  if ((systick().ctrl & kCtrlEnable) == 0) {
    systick().load = kReload;
    systick().val = 0;  // any write clears the counter
    systick().ctrl = kCtrlEnable | kCtrlTickInterrupt | kCtrlProcessorClock;
  }
  start_ticks = ticks();
}

std::uint64_t instruction_counter_read() {
  return (ticks() - start_ticks) * BOARD_INSTRUCTIONS_PER_TICK_NUM / BOARD_INSTRUCTIONS_PER_TICK_DEN;
}

void stack_paint() { stack_paint_below_sp(); }

std::size_t stack_peak_bytes() {
  const std::uint32_t* p = __stack_bottom;
  while (p < __stack_top && *p == kStackPaint) {
    ++p;
  }
  return static_cast<std::size_t>(__stack_top - p) * sizeof(*p);
}

std::size_t stack_size_bytes() {
  return static_cast<std::size_t>(__stack_top - __stack_bottom) * sizeof(std::uint32_t);
}

std::size_t static_ram_bytes() {
  return static_cast<std::size_t>(__data_end - __data_start + (__bss_end - __bss_start)) * sizeof(std::uint32_t);
}

std::size_t ram_budget_bytes() { return reinterpret_cast<std::uintptr_t>(__ram_budget); }
std::size_t flash_bytes() { return reinterpret_cast<std::uintptr_t>(__flash_used); }
std::size_t part_ram_bytes() { return reinterpret_cast<std::uintptr_t>(__part_ram_bytes); }
std::size_t part_flash_bytes() { return reinterpret_cast<std::uintptr_t>(__part_flash_bytes); }

void write(const char* text) { board_port_write(text, std::strlen(text)); }

}  // namespace board
