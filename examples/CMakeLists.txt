# SPDX-License-Identifier: BSD-2-Clause
# The host build's examples: every folder with a CMakeLists.txt except the
# Cortex-M image (cortex_m_image), which the firmware build adds.
file(GLOB example_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS example_dirs)
  get_filename_component(name ${dir} NAME)
  if(EXISTS ${dir}/CMakeLists.txt AND NOT name STREQUAL "cortex_m_image")
    add_subdirectory(${dir})
  endif()
endforeach()
