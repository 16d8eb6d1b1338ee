# Writes OUTPUT: the file INPUT as the C++ string flexmdo::dashboard::kIndexHtml.
file(READ ${INPUT} text)
string(FIND "${text}" ")FLEXMDO_PAGE" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )FLEXMDO_PAGE")
endif()
file(WRITE ${OUTPUT} "// Generated from ${INPUT} by embed_page.cmake: do not edit.\nnamespace flexmdo::dashboard {\nextern const char* const kIndexHtml;\nconst char* const kIndexHtml = R\"FLEXMDO_PAGE(${text})FLEXMDO_PAGE\";\n}\n")
