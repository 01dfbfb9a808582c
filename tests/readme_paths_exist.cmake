# SPDX-License-Identifier: BSD-2-Clause
# Fails unless every relative link and every file path that README.md,
# CHANGELOG.md's neighbours and docs/*.md name exists in the source tree.
#   cmake -DROOT=<source dir> -P readme_paths_exist.cmake
# A link ](target) is resolved from its document's folder. A path in
# backticks (a word with a slash, such as `lib/include/sailopt.h` or
# `ocp/problem.hpp`) may be named from the root, from the document's
# folder or from the library's include folders. Generated paths (build/...,
# <prefix>/...), patterns (*, ...) and names in capitals (A_NUM/DEN) are
# not files of the tree.
file(GLOB docs ${ROOT}/docs/*.md)
list(PREPEND docs ${ROOT}/README.md)
set(bases "" "lib/include/sailopt/" "lib/include/" "lib/include/sailopt/models/sailboat/")
set(missing "")
foreach(doc IN LISTS docs)
  file(READ ${doc} text)
  # CMake lists split at ";" except inside [ ]: neither may reach a list.
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "[" "{" text "${text}")
  string(REPLACE "]" "}" text "${text}")
  get_filename_component(dir ${doc} DIRECTORY)
  file(RELATIVE_PATH name ${ROOT} ${doc})
  # Links: ](target), without a scheme or an anchor of their own.
  string(REGEX MATCHALL "}[(][^)#]+[)#]" links "${text}")
  foreach(link IN LISTS links)
    string(REGEX REPLACE "^}[(]([^)#]+)[)#]$" "\\1" target "${link}")
    if(target MATCHES "^[a-z]+:")
      continue()
    endif()
    if(NOT EXISTS ${dir}/${target})
      list(APPEND missing "${name}: link ${target}")
    endif()
  endforeach()
  # Paths in backticks.
  string(REGEX MATCHALL "`[A-Za-z0-9_./+-]+/[A-Za-z0-9_./+-]*`" paths "${text}")
  foreach(path IN LISTS paths)
    string(REGEX REPLACE "^`(.*)`$" "\\1" path "${path}")
    string(REGEX REPLACE "/$" "" path "${path}")
    if(path MATCHES "^build/" OR path MATCHES "^[0-9]" OR NOT path MATCHES "[a-z]" OR NOT path MATCHES "/")
      continue()
    endif()
    set(found FALSE)
    foreach(base IN LISTS bases)
      if(EXISTS ${ROOT}/${base}${path} OR EXISTS ${dir}/${path})
        set(found TRUE)
      endif()
    endforeach()
    if(NOT found)
      list(APPEND missing "${name}: path ${path}")
    endif()
  endforeach()
endforeach()
if(missing)
  list(REMOVE_DUPLICATES missing)
  string(REPLACE ";" "\n  " missing "${missing}")
  message(FATAL_ERROR "named but not in the tree:\n  ${missing}")
endif()
