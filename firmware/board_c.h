/* SPDX-License-Identifier: BSD-2-Clause */
/* The board for images written in C (firmware/c_example): console output,
 * numbers formatted without newlib's stdio (which allocates, no_heap.cpp),
 * the instruction counter and the stack high-water mark of board.hpp. */
#pragma once
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void board_write(const char* text);
void board_write_integer(int64_t value);
void board_write_double(double value); /* as printf("%.17g") on the host */
void board_instruction_counter_start(void);
uint64_t board_instruction_counter_read(void);
void board_stack_paint(void);
size_t board_stack_peak_bytes(void);
size_t board_stack_size_bytes(void);
/* The footprint line (footprint.hpp); 0 if the RAM budget is exceeded. */
int board_write_footprint(size_t stack_peak_bytes);

#ifdef __cplusplus
}
#endif
