#pragma once
// GLSL programs from the shader library: every stage is a list of files (with their
// includes) after the same preamble: the #version all shaders are written for, then
// `defines`.
// Compile and link errors throw bcc::Error with the messages mapped to FILE:LINE.
#include <bccvol/gl/objects.h>
#include <bccvol/gl/shader_library.h>

#include <string>
#include <vector>

namespace bcc {

// GLSL 3.30 core: what a GL 3.3 core context (the minimum, docs/DESIGN.md §render) compiles.
inline constexpr const char* kGlslVersion = "#version 330 core\n";

using ShaderFiles = std::vector<std::string>;
GlProgram build_program(const ShaderLibrary& lib, const std::string& defines, const ShaderFiles& vertex,
                        const ShaderFiles& fragment);

// The location of a uniform the program must use; Error naming it when the program has
// none (a shader and the C++ that drives it disagree).
GLint uniform_location(const GlProgram& p, const char* name);

}  // namespace bcc
