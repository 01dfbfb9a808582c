# SPDX-License-Identifier: BSD-2-Clause
# Every example folder with a CMakeLists.txt but cortex_m_image, a firmware
# image that the cross build adds (the top-level CMakeLists.txt).
file(GLOB example_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS example_dirs)
  if(EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/cortex_m_image$")
    add_subdirectory(${dir})
  endif()
endforeach()
