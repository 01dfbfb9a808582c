# SPDX-License-Identifier: BSD-2-Clause
# Fails unless README contains the file SNIPPET verbatim, apart from its
# licence line (the documents show the code, not its SPDX header).
file(READ ${README} readme)
file(READ ${SNIPPET} snippet)
string(REGEX REPLACE "[^\n]*SPDX-License-Identifier[^\n]*\n" "" snippet "${snippet}")
string(FIND "${readme}" "${snippet}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README} does not show ${SNIPPET} as it is")
endif()
