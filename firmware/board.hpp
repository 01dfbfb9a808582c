// SPDX-License-Identifier: BSD-2-Clause
// Board support for the QEMU mps2-an500 image: instruction counter, stack
// high-water mark, console output. Only firmware code includes this.
#pragma once

#include <cstddef>
#include <cstdint>

namespace board {

// SysTick runs on the 25 MHz processor clock, which QEMU derives from its
// virtual clock; with -icount shift=3 that clock advances 8 ns per instruction,
// so one tick is exactly 5 instructions (checked by firmware_selftest).
inline constexpr std::uint64_t kInstructionsPerTick = 5;

// Starts (or restarts) counting. The first call enables SysTick.
void instruction_counter_start();
// Instructions executed since the last instruction_counter_start(), to within
// one tick; the same on every run of the same image.
std::uint64_t instruction_counter_read();

// Repaints the unused stack below the caller, so that the next
// stack_peak_bytes() reports the peak of what runs after this call.
void stack_paint();
// Deepest stack use since the last paint (boot or stack_paint()), in bytes
// from the top of the stack: it includes the frames of main and its callers.
std::size_t stack_peak_bytes();
// Size of the stack reserved by the linker script. A peak equal to it means
// the stack overflowed.
std::size_t stack_size_bytes();
// Static RAM of the image: .data + .bss, bytes.
std::size_t static_ram_bytes();
// The RAM budget the image was linked with (static RAM + stack), bytes.
std::size_t ram_budget_bytes();

// Writes a NUL-terminated string to QEMU's standard output (semihosting).
void write(const char* text);

}  // namespace board
