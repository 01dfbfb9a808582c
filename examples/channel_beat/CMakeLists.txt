# SPDX-License-Identifier: BSD-2-Clause
# The sailboat's channel beat in closed loop, 120 s (main.cpp).
add_executable(example_channel_beat main.cpp)
target_link_libraries(example_channel_beat PRIVATE sailopt::sailopt)
target_compile_options(example_channel_beat PRIVATE -O2 -Wall -Wextra -Wpedantic -Werror)
# References: the paper's close-hauled VMG, 4.6432 m/s (37), the best steady
# speed to windward in a 5 m/s wind. A controller that beats well keeps at
# least 85% of it on average (3.9467 m/s; the gusts may lift it by up to 5%,
# 4.8754 m/s), stays in the channel (no excursion beyond its side, 0.5 m of
# slack for the 0.3 s period), tacks at least 4 times in 120 s (the channel
# is 40 m wide, the boat crosses it in about 10 s) and never falls back.
add_test(NAME example_channel_beat_sails_to_windward
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:example_channel_beat>
          "-DEXPECT=average vmg|3.9467|4.8754;max channel excursion|0|0.5;tacks|4|40;fallbacks|0|0;steps|400|400"
          -P ${SAILOPT_EXAMPLE_CHECK})
