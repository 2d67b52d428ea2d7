#pragma once
// Headless OpenGL (docs/DESIGN.md §render): the EGL device platform, then EGL surfaceless, then
// OSMesa. libEGL and libOSMesa are dlopen'ed, never linked, and every GL call goes
// through glad loaded with the context's own GetProcAddress: libOSMesa exports every gl*
// symbol, so a linked one would silently take calls meant for another driver.
#include <memory>
#include <string>

namespace bcc {

enum class GlBackend { Auto, Egl, OSMesa };
const char* to_string(GlBackend b);
GlBackend parse_gl_backend(const std::string& s);  // "auto" | "egl" | "osmesa"; UsageError

struct GlInfo {
    std::string vendor, renderer, version, glsl;
    std::string path;  // how it was made: "egl-device 0 (software)", "egl-surfaceless", "osmesa"
    int major = 0, minor = 0;
};

class GlContext {
public:
    struct Platform;  // one per way of making a context (gl/context_platform.h)

    explicit GlContext(std::unique_ptr<Platform> p);
    GlContext(GlContext&&) noexcept;
    GlContext& operator=(GlContext&&) noexcept;
    ~GlContext();

    const GlInfo& info() const { return info_; }

private:
    std::unique_ptr<Platform> platform_;
    GlInfo info_;
};

// A GL 4.5 core context (3.3 at least), current on the calling thread, with glad loaded
// from it. glad's function pointers are process-wide: keep one context alive at a time.
// device: EGL device index (UsageError when there is no such device); -1 tries hardware
// devices before software ones.
// log (optional) receives one line per attempt, also on success. With no context the
// Error names every attempt and why it failed.
GlContext create_context(GlBackend backend, int device = -1, std::string* log = nullptr);

}  // namespace bcc
