file(READ "${IN}" content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," content "${content}")
file(WRITE "${OUT}" "// generated from ${IN}\nnamespace isc::embedded {\nstatic const char ${SYMBOL}_data[] = {${content} '\\0'};\nextern const char* const ${SYMBOL} = ${SYMBOL}_data;\n}\n")
