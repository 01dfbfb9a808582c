// SPDX-License-Identifier: BSD-2-Clause
// The footprint line every image prints before DONE:
//   {"summary":"footprint","static_ram_bytes":..,"stack_peak_bytes":..,
//    "ram_bytes":..,"ram_budget_bytes":..,"flash_bytes":..,
//    "part_ram_bytes":..,"part_flash_bytes":..}
// ram_bytes is what the image needs: static RAM (.data + .bss) plus the peak
// stack measured by painting; flash_bytes what a programmer writes to flash.
#pragma once

#include <cstddef>

// Prints the line; false (and a message) if ram_bytes exceeds the RAM budget
// the image was linked with (the link itself checked static + reserved stack).
bool write_footprint(std::size_t stack_peak_bytes);
