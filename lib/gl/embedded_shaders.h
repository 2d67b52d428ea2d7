#pragma once
// shaders/*.glsl as compiled into the binary (generated at build time by
// lib/gl/embed_shaders.cmake).
#include <cstddef>

namespace bcc {

struct EmbeddedShader {
    const char* name;  // file name in shaders/
    const char* text;
};
extern const EmbeddedShader kEmbeddedShaders[];
extern const std::size_t kEmbeddedShaderCount;

}  // namespace bcc
