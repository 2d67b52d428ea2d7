#pragma once
// The GL options, one group for every command that makes a context: --gl, --gl-device
// and (for commands that compile shaders) --shader-dir.
#include <bccvol/gl/context.h>
#include <bccvol/gl/shader_library.h>

#include <CLI/CLI.hpp>

#include <string>

namespace bcc::cli {

struct GlArgs {
    std::string backend = "auto";  // auto | egl | osmesa; "" with GlUse::Query until --gl is given
    int device = -1;
    std::string shader_dir;
};

enum class GlUse {
    Query,   // info: `--gl[=egl|osmesa]` is a flag that asks for the context itself
    Shaders  // eval, render, plan: `--gl auto|egl|osmesa`, plus --shader-dir
};

// `when` prefixes each help text ("gl: " where the options apply to one backend only).
void add_gl_options(CLI::App& s, GlArgs& g, GlUse use, const std::string& when = "");

// The context the options ask for; `log` as in create_context.
GlContext open_gl(const GlArgs& g, std::string* log = nullptr);
ShaderLibrary shader_library(const GlArgs& g);

}  // namespace bcc::cli
