# Turns one SPIR-V binary into a C++ source defining a uint32_t array.
# Usage: cmake -DINPUT=x.spv -DOUTPUT=x.cpp -DNAME=x -P spirv_to_cpp.cmake
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR remainder "${hex_length} % 8")
if(NOT remainder EQUAL 0 OR hex_length EQUAL 0)
  message(FATAL_ERROR "${INPUT}: not a SPIR-V binary (size must be a non-zero multiple of 4 bytes)")
endif()
# SPIR-V words are little-endian on every host we build on; reorder bytes into 0xWWWWWWWW words.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "(0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,0x[0-9a-f]+u,)" "\\1\n" words "${words}")
file(WRITE "${OUTPUT}.tmp" "// Generated from ${NAME}.comp; do not edit.\n#include <cstddef>\n#include <cstdint>\nnamespace copvk::shaders::generated {\nextern const std::uint32_t ${NAME}[] = {\n${words}\n};\nextern const std::size_t ${NAME}_words = sizeof(${NAME}) / sizeof(${NAME}[0]);\n}\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
