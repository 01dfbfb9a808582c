# SPDX-License-Identifier: BSD-2-Clause
# A user's Cortex-M image: a model of one's own, solved by sailopt on the
# board chosen with SAILOPT_BOARD, built with sailopt_firmware_image() from
# outside sailopt's firmware/. As its own project (sailopt a subdirectory,
# which then builds the library and the board support only):
#   cmake -S examples/cortex_m_image -B build/cortex_m_image \
#         --toolchain $PWD/cross/arm-none-eabi.cmake -DSAILOPT_BOARD=stm32f405
#   cmake --build build/cortex_m_image --target cortex_m_image
#   cross/qemu-run.sh build/cortex_m_image/cortex_m_image.elf
# sailopt's own firmware build adds it too, and CTest runs it in QEMU.
cmake_minimum_required(VERSION 3.25)
project(cortex_m_image LANGUAGES C CXX ASM)
if(PROJECT_IS_TOP_LEVEL)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. sailopt)
endif()

sailopt_firmware_image(cortex_m_image main.cpp)
target_link_libraries(cortex_m_image PRIVATE sailopt::sailopt)
# The stack it reserves and the RAM (stack + .data + .bss) it may use, checked
# when it links and, with the measured peak stack, when it runs.
set_target_properties(cortex_m_image PROPERTIES SAILOPT_STACK_BYTES 32768 SAILOPT_RAM_BUDGET_BYTES 57344)

if(TARGET sailopt_fw AND SAILOPT_BUILD_TESTS)  # inside sailopt's own firmware build
  add_test(NAME example_cortex_m_image COMMAND cortex_m_image)
  set_tests_properties(example_cortex_m_image PROPERTIES
    PASS_REGULAR_EXPRESSION "\"status\":\"solved\".*\"summary\":\"footprint\".*DONE[\r\n]+PASS"
    FAIL_REGULAR_EXPRESSION "FAIL")
endif()
