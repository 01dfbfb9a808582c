# Fails unless README contains the file SNIPPET verbatim.
file(READ ${README} readme)
file(READ ${SNIPPET} snippet)
string(FIND "${readme}" "${snippet}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README} does not show ${SNIPPET} as it is")
endif()
