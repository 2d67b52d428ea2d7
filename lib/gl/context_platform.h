#pragma once
// The ways of making a headless context, behind one interface so that create_context can
// try them in order. Each opener appends one line per attempt to `log` ("path: ok" or
// "path: why it failed") and returns null when none of its attempts worked.
#include <bccvol/gl/context.h>

#include <glad/gl.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace bcc {

struct GlContext::Platform {
    virtual ~Platform() = default;
    // The context's own GetProcAddress, for glad (the context is current).
    virtual GLADapiproc proc(const char* name) const = 0;
    std::string path;
};

// device < 0: every device, hardware before software; else that index only.
std::unique_ptr<GlContext::Platform> open_egl_device(int device, std::vector<std::string>& log);
std::unique_ptr<GlContext::Platform> open_egl_surfaceless(std::vector<std::string>& log);
std::unique_ptr<GlContext::Platform> open_osmesa(std::vector<std::string>& log);

// The context versions asked for, best first (docs/DESIGN.md §render: 4.5 core, 3.3 at least).
struct GlVersion {
    int major, minor;
};
inline constexpr GlVersion kGlVersions[] = {{4, 5}, {3, 3}};

// A broken Mesa (GALLIUM_DRIVER=bogus, MESA_EXTENSION_OVERRIDE=-GL_ARB_texture_rg) crashes
// inside context creation rather than failing, before any check of ours could run, so the
// attempt is made first in a forked child with its output on /dev/null (Mesa's complaints
// would break the one-line error); one that hangs is killed after `seconds`. safe: the child
// made a context or failed cleanly (the caller's own attempt then says why); else why (a
// crash, a hang), naming `what`.
struct ProbeResult {
    bool safe;
    std::string why;
};
ProbeResult probe_in_child(const std::function<bool()>& attempt, const std::string& what, int seconds);
inline constexpr int kProbeSeconds = 30;

}  // namespace bcc
