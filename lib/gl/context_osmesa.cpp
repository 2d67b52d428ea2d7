// OSMesa: Mesa's off-screen context, the last resort when EGL gives none.
#include <bccvol/gl/context_platform.h>

// glad's gl.h stands in for GL/gl.h, which osmesa.h expects to define these.
#ifndef GLAPI
#define GLAPI extern
#endif
#ifndef GLAPIENTRY
#define GLAPIENTRY
#endif
#include <GL/osmesa.h>

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>

namespace bcc {

namespace {

// Loaded once and kept for the life of the process (as libEGL, context_egl.cpp).
struct OSMesa {
    std::string missing;
    decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
    decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
    decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
    decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;

    OSMesa() {
        void* lib = nullptr;
        for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"})
            if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
        if (!lib) {
            missing = std::string("cannot load libOSMesa.so.8, .so.6 or .so (") + dlerror() + ")";
            return;
        }
        auto sym = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
            if (!fn && missing.empty()) missing = std::string("libOSMesa lacks ") + name;
        };
        sym(CreateContextAttribs, "OSMesaCreateContextAttribs");
        sym(DestroyContext, "OSMesaDestroyContext");
        sym(MakeCurrent, "OSMesaMakeCurrent");
        sym(GetProcAddress, "OSMesaGetProcAddress");
    }
};

const OSMesa& osmesa() {
    static const OSMesa o;
    return o;
}

OSMesaContext create(const OSMesa& o) {
    for (const GlVersion& v : kGlVersions) {
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, v.major, OSMESA_CONTEXT_MINOR_VERSION, v.minor, 0};
        if (OSMesaContext ctx = o.CreateContextAttribs(attribs, nullptr)) return ctx;
    }
    return nullptr;
}

// Once per process (docs/DESIGN.md §render): "" if a child made a context or failed cleanly.
const std::string& probe_once(const OSMesa& o) {
    static const std::string why =
        probe_in_child([&o] { return create(o) != nullptr; }, "OSMesaCreateContextAttribs", kProbeSeconds).why;
    return why;
}

class OSMesaPlatform final : public GlContext::Platform {
public:
    explicit OSMesaPlatform(OSMesaContext c) : ctx_(c) {}
    ~OSMesaPlatform() override { osmesa().DestroyContext(ctx_); }
    GLADapiproc proc(const char* name) const override {
        return reinterpret_cast<GLADapiproc>(osmesa().GetProcAddress(name));
    }
    // OSMesa needs a colour buffer to be current; rendering goes to framebuffer objects.
    bool make_current() { return osmesa().MakeCurrent(ctx_, pixel_, GL_UNSIGNED_BYTE, 1, 1); }

private:
    OSMesaContext ctx_;
    unsigned char pixel_[4] = {0, 0, 0, 0};
};

}  // namespace

std::unique_ptr<GlContext::Platform> open_osmesa(std::vector<std::string>& log) {
    const OSMesa& o = osmesa();
    if (!o.missing.empty()) {
        log.push_back("osmesa: " + o.missing);
        return nullptr;
    }
    if (const std::string& why = probe_once(o); !why.empty()) {
        log.push_back("osmesa: " + why);
        return nullptr;
    }
    OSMesaContext ctx = create(o);
    if (!ctx) {
        log.push_back("osmesa: OSMesaCreateContextAttribs failed for 4.5 and 3.3 core");
        return nullptr;
    }
    auto p = std::make_unique<OSMesaPlatform>(ctx);
    if (!p->make_current()) {
        log.push_back("osmesa: OSMesaMakeCurrent failed");
        return nullptr;
    }
    p->path = "osmesa";
    log.push_back("osmesa: ok");
    return p;
}

}  // namespace bcc
