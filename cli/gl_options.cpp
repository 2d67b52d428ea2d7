#include "gl_options.h"
#include "numeric_options.h"

namespace bcc::cli {

namespace {
constexpr int kMaxGlDevice = 1023;  // eglQueryDevicesEXT lists far fewer; bounds the int
}

void add_gl_options(CLI::App& s, GlArgs& g, GlUse use, const std::string& when) {
    if (use == GlUse::Query) {
        g.backend.clear();
        s.add_flag("--gl{auto}", g.backend, when + "the OpenGL context: vendor, renderer, version, path (--gl=egl, --gl=osmesa)");
        s.add_option("--gl-device", g.device, "with --gl: EGL device index (-1: hardware first)")
            ->check(integer_in(-1, kMaxGlDevice));
        return;
    }
    s.add_option("--gl", g.backend, when + "auto (EGL device, EGL surfaceless, OSMesa), egl or osmesa")->capture_default_str();
    s.add_option("--gl-device", g.device, when + "EGL device index (-1: hardware first)")
        ->capture_default_str()
        ->check(integer_in(-1, kMaxGlDevice));
    s.add_option("--shader-dir", g.shader_dir, when + "read shaders from this folder instead of the embedded ones");
}

GlContext open_gl(const GlArgs& g, std::string* log) { return create_context(parse_gl_backend(g.backend), g.device, log); }

ShaderLibrary shader_library(const GlArgs& g) { return ShaderLibrary(g.shader_dir); }

}  // namespace bcc::cli
