// SPDX-License-Identifier: BSD-2-Clause
// Board support shared by every board: instruction counter, stack high-water
// mark, memory figures, console output (through the board's port.c). Only
// firmware code includes this.
#pragma once

#include <cstddef>
#include <cstdint>

namespace board {

// Instructions counted by SysTick under QEMU's -icount shift=3, at the
// board's ratio of instructions to ticks (boards/<board>/board_config.h).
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
// Flash the image occupies (vector table .. .data's initial values), bytes.
std::size_t flash_bytes();
// The part's RAM (every region) and flash, bytes.
std::size_t part_ram_bytes();
std::size_t part_flash_bytes();

// Writes a NUL-terminated string to the board's console.
void write(const char* text);

}  // namespace board
