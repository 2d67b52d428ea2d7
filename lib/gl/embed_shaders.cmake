# cmake -DSHADER_DIR=dir -DOUT=file.cpp -P embed_shaders.cmake
# Writes every SHADER_DIR/*.glsl into one C++ file of raw string literals
# (lib/gl/embedded_shaders.h), so that the binary needs no shader files at run time.
file(GLOB names RELATIVE "${SHADER_DIR}" "${SHADER_DIR}/*.glsl")
list(SORT names)
set(entries "")
foreach(name IN LISTS names)
  file(READ "${SHADER_DIR}/${name}" text)
  string(FIND "${text}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${SHADER_DIR}/${name} contains )glsl\" which ends the raw string literal it is embedded in")
  endif()
  string(APPEND entries "    {\"${name}\", R\"glsl(${text})glsl\"},\n")
endforeach()
list(LENGTH names count)
file(WRITE "${OUT}" "// Generated from shaders/*.glsl by lib/gl/embed_shaders.cmake; do not edit.
#include <bccvol/gl/embedded_shaders.h>

namespace bcc {

const EmbeddedShader kEmbeddedShaders[] = {
${entries}};
const std::size_t kEmbeddedShaderCount = ${count};

}  // namespace bcc
")
