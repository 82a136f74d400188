# Writes OUTPUT, a C++ file defining `const char NAME[]` with the text of INPUT,
# so the viewer page ships inside the forage binary.
file(READ ${INPUT} text)
string(FIND "${text}" ")FORAGE_EMBED\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter")
endif()
file(WRITE ${OUTPUT}.tmp "// Generated from ${INPUT} by tools/viewer/embed_text.cmake.\nnamespace forage::tools {\nextern const char ${NAME}[];\nconst char ${NAME}[] = R\"FORAGE_EMBED(${text})FORAGE_EMBED\";\n}  // namespace forage::tools\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
