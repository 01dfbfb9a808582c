# The Cortex-M7 image for QEMU mps2-an500 and its tests (cross builds only,
# toolchain cross/arm-none-eabi.cmake). Every image gets the startup code, the
# linker script and the heap ban through sailopt_board.

# Unoptimised, Eigen keeps branches that would free heap memory (dead at -O2:
# fixed sizes never allocate), and the heap ban below rejects the link.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  message(FATAL_ERROR "The firmware builds as Release or RelWithDebInfo (-O2), not Debug.")
endif()

# The RAM budget of the target and the part of it reserved for the stack. The
# link fails if stack + .data + .bss exceed the budget (mps2-an500.ld).
set(SAILOPT_FW_STACK_BYTES 65536 CACHE STRING "Stack reserved for the firmware, bytes")
set(SAILOPT_FW_RAM_BUDGET_BYTES 81920 CACHE STRING "RAM the firmware may use: stack + .data + .bss, bytes")

set(linker_script ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an500.ld)

# An OBJECT library, so that every object (vector table, __wrap__sbrk) is on
# each image's link line rather than picked from an archive on demand.
add_library(sailopt_board OBJECT startup.c board.cpp board_c.cpp format.cpp json_line.cpp no_heap.cpp)
target_include_directories(sailopt_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(sailopt_board PUBLIC cxx_std_20)
# PUBLIC: warnings are errors in every firmware source, images included.
target_compile_options(sailopt_board PUBLIC -Wall -Wextra -Wpedantic -Werror)
target_link_options(sailopt_board INTERFACE
  -T${linker_script}
  -nostartfiles           # startup.c is the only startup code
  --specs=rdimon.specs    # newlib with semihosting syscalls
  -Wl,--gc-sections
  -Wl,--wrap=_sbrk        # the heap ban, see no_heap.cpp
  # An image may set its own (target properties SAILOPT_STACK_BYTES, SAILOPT_RAM_BUDGET_BYTES).
  "-Wl,--defsym=__stack_size=$<IF:$<BOOL:$<TARGET_PROPERTY:SAILOPT_STACK_BYTES>>,$<TARGET_PROPERTY:SAILOPT_STACK_BYTES>,${SAILOPT_FW_STACK_BYTES}>"
  "-Wl,--defsym=__ram_budget=$<IF:$<BOOL:$<TARGET_PROPERTY:SAILOPT_RAM_BUDGET_BYTES>>,$<TARGET_PROPERTY:SAILOPT_RAM_BUDGET_BYTES>,${SAILOPT_FW_RAM_BUDGET_BYTES}>")

# sailopt_firmware_image(<name> <source>...): an ELF image with a link map.
function(sailopt_firmware_image name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sailopt_board)
  target_link_options(${name} PRIVATE -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS ${linker_script})
endfunction()

sailopt_firmware_image(sailopt_fw main.cpp)
target_link_libraries(sailopt_fw PRIVATE sailopt::sailopt)

# The controller's closed loop (issue 11), full SQP and real-time iteration.
# Its controller lives in .bss (56 KB), so it reserves less stack than the
# paper image, and its own RAM budget.
set(SAILOPT_MPC_FW_STACK_BYTES 57344)  # bytes
set(SAILOPT_MPC_FW_RAM_BUDGET_BYTES 122880)  # bytes
foreach(variant sailopt_mpc_fw sailopt_mpc_rti_fw)
  sailopt_firmware_image(${variant} mpc_main.cpp)
  target_link_libraries(${variant} PRIVATE sailopt::sailopt)
  set_target_properties(${variant} PROPERTIES SAILOPT_STACK_BYTES ${SAILOPT_MPC_FW_STACK_BYTES}
                                              SAILOPT_RAM_BUDGET_BYTES ${SAILOPT_MPC_FW_RAM_BUDGET_BYTES})
endforeach()
target_compile_definitions(sailopt_mpc_rti_fw PRIVATE SAILOPT_MPC_RTI)

sailopt_firmware_image(firmware_selftest selftest.cpp)

# The C API from C (c_example/main.c, compiled as C), same board and heap ban.
# Its handles' storage is one static arena in .bss (the controller's 54 KB),
# as the controller images' controller: their stack and RAM budget.
sailopt_firmware_image(sailopt_c_example_fw c_example/main.c)
target_link_libraries(sailopt_c_example_fw PRIVATE sailopt::sailopt_c)
set_target_properties(sailopt_c_example_fw PROPERTIES SAILOPT_STACK_BYTES ${SAILOPT_MPC_FW_STACK_BYTES}
                                                      SAILOPT_RAM_BUDGET_BYTES ${SAILOPT_MPC_FW_RAM_BUDGET_BYTES})

# Allocates, so it must fail to link; built only by the firmware_heap_ban test.
sailopt_firmware_image(heap_canary heap_canary.cpp)
set_target_properties(heap_canary PROPERTIES EXCLUDE_FROM_ALL TRUE)

if(SAILOPT_BUILD_TESTS)
  # Run in QEMU through CMAKE_CROSSCOMPILING_EMULATOR (cross/qemu-run.sh).
  add_test(NAME firmware_runs COMMAND sailopt_fw)
  add_test(NAME firmware_selftest COMMAND firmware_selftest)
  add_test(NAME firmware_c_example_runs COMMAND sailopt_c_example_fw)
  set_tests_properties(firmware_runs firmware_selftest PROPERTIES
    PASS_REGULAR_EXPRESSION "DONE[\r\n]+PASS"
    FAIL_REGULAR_EXPRESSION "FAIL")
  # ... and the C example's last control period of each mode, a safe control
  # that is no fallback, then PASS.
  set(period_ok "[^\r\n]*\"fallback\":0,\"safe\":1,")
  set_tests_properties(firmware_c_example_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "\"mode\":\"sqp\",\"step\":3,${period_ok}.*\"mode\":\"rti\",\"step\":3,${period_ok}.*DONE[\r\n]+PASS"
    FAIL_REGULAR_EXPRESSION "FAIL")

  # Instruction counts, like all the output, must be the same on every run.
  add_test(NAME firmware_deterministic
    COMMAND ${CMAKE_COMMAND} -DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}
            -DELF=$<TARGET_FILE:sailopt_fw> -P ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.cmake)

  add_test(NAME firmware_heap_ban
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target heap_canary)
  # LC_ALL=C: English linker messages; "." stands for the quote character.
  set_tests_properties(firmware_heap_ban PROPERTIES
    ENVIRONMENT LC_ALL=C
    PASS_REGULAR_EXPRESSION "undefined reference to .sailopt_heap_is_forbidden_on_target")

  find_program(SAILOPT_ARM_SIZE arm-none-eabi-size REQUIRED)
  add_test(NAME mpc_firmware_runs COMMAND sailopt_mpc_fw)
  set_tests_properties(mpc_firmware_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "DONE[\r\n]+PASS" FAIL_REGULAR_EXPRESSION "FAIL" TIMEOUT 900
    ENVIRONMENT SAILOPT_QEMU_TIMEOUT=900)
  add_test(NAME mpc_firmware_size
    COMMAND ${CMAKE_COMMAND} -DSIZE=${SAILOPT_ARM_SIZE} -DELF=$<TARGET_FILE:sailopt_mpc_fw>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake)

  add_test(NAME firmware_size
    COMMAND ${CMAKE_COMMAND} -DSIZE=${SAILOPT_ARM_SIZE} -DELF=$<TARGET_FILE:sailopt_fw>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/size_report.cmake)
endif()
