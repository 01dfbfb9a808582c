// SPDX-License-Identifier: BSD-2-Clause
// board_c.h: the C face of board.hpp and format.hpp.
#include "board_c.h"

#include "board.hpp"
#include "footprint.hpp"
#include "format.hpp"

extern "C" {

void board_write(const char* text) { board::write(text); }
void board_write_integer(int64_t value) { board::write(format::integer(value).data()); }
void board_write_double(double value) { board::write(format::g17(value).data()); }
void board_instruction_counter_start(void) { board::instruction_counter_start(); }
uint64_t board_instruction_counter_read(void) { return board::instruction_counter_read(); }
void board_stack_paint(void) { board::stack_paint(); }
size_t board_stack_peak_bytes(void) { return board::stack_peak_bytes(); }
size_t board_stack_size_bytes(void) { return board::stack_size_bytes(); }
int board_write_footprint(size_t stack_peak_bytes) { return write_footprint(stack_peak_bytes) ? 1 : 0; }

}  // extern "C"
