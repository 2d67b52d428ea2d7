// EGL contexts without a window: on a device (EGL_EXT_device_enumeration +
// EGL_EXT_platform_device) or on Mesa's surfaceless platform.
#include <bccvol/gl/context_platform.h>
#include <bccvol/util/error.h>

#define EGL_NO_X11  // no X11 types in eglplatform.h: nothing here talks to a display server
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <dlfcn.h>

#include <cstdlib>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <type_traits>

namespace bcc {

namespace {

// libEGL stays loaded for the life of the process: drivers register exit handlers and
// unloading them early is a known source of crashes.
struct Egl {
    std::string missing;  // why EGL cannot be used at all; empty when it can
    std::string client_extensions;
    PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
    PFNEGLGETERRORPROC GetError = nullptr;
    PFNEGLQUERYSTRINGPROC QueryString = nullptr;
    PFNEGLINITIALIZEPROC Initialize = nullptr;
    PFNEGLBINDAPIPROC BindAPI = nullptr;
    PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
    PFNEGLCREATEPBUFFERSURFACEPROC CreatePbufferSurface = nullptr;
    PFNEGLDESTROYSURFACEPROC DestroySurface = nullptr;
    PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
    PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceStringEXT = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;

    Egl() {
        // Mesa's libEGL prints a warning line per failed screen ("failed to create dri2
        // screen") on stderr; what failed is in the one-line error already. A user's own
        // EGL_LOG_LEVEL is kept.
        ::setenv("EGL_LOG_LEVEL", "fatal", 0);
        void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            missing = std::string("cannot load libEGL.so.1 (") + dlerror() + ")";
            return;
        }
        auto sym = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
            if (!fn && missing.empty()) missing = std::string("libEGL.so.1 lacks ") + name;
        };
        sym(GetProcAddress, "eglGetProcAddress");
        sym(GetError, "eglGetError");
        sym(QueryString, "eglQueryString");
        sym(Initialize, "eglInitialize");
        sym(BindAPI, "eglBindAPI");
        sym(ChooseConfig, "eglChooseConfig");
        sym(CreateContext, "eglCreateContext");
        sym(DestroyContext, "eglDestroyContext");
        sym(CreatePbufferSurface, "eglCreatePbufferSurface");
        sym(DestroySurface, "eglDestroySurface");
        sym(MakeCurrent, "eglMakeCurrent");
        if (!missing.empty()) return;
        if (const char* e = QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS)) client_extensions = e;
        auto ext = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(GetProcAddress(name));
        };
        ext(QueryDevicesEXT, "eglQueryDevicesEXT");
        ext(QueryDeviceStringEXT, "eglQueryDeviceStringEXT");
        ext(GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
    }
};

const Egl& egl() {
    static const Egl e;
    return e;
}

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

std::string egl_error() {
    const EGLint e = egl().GetError();
    switch (e) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        default: {
            char b[32];
            std::snprintf(b, sizeof b, "EGL error 0x%04x", unsigned(e));
            return b;
        }
    }
}

// Displays are left initialized: EGL does not count initializations, so terminating one
// would pull it from under any other context made on the same device.
class EglPlatform final : public GlContext::Platform {
public:
    EglPlatform(EGLDisplay d, EGLContext c, EGLSurface s) : dpy_(d), ctx_(c), surface_(s) {}
    ~EglPlatform() override {
        const Egl& e = egl();
        e.MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        e.DestroyContext(dpy_, ctx_);
        if (surface_ != EGL_NO_SURFACE) e.DestroySurface(dpy_, surface_);
    }
    GLADapiproc proc(const char* name) const override {
        return reinterpret_cast<GLADapiproc>(egl().GetProcAddress(name));
    }

private:
    EGLDisplay dpy_;
    EGLContext ctx_;
    EGLSurface surface_;
};

// A core context on an initialized-or-not display, current with no surface where the
// display allows that, else with a 1x1 pbuffer (rendering goes to framebuffer objects).
std::unique_ptr<GlContext::Platform> open_display(EGLDisplay dpy, const std::string& path, std::string& why) {
    const Egl& e = egl();
    if (dpy == EGL_NO_DISPLAY) {
        why = "no display (" + egl_error() + ")";
        return nullptr;
    }
    EGLint major = 0, minor = 0;
    if (!e.Initialize(dpy, &major, &minor)) {
        why = "eglInitialize: " + egl_error();
        return nullptr;
    }
    const char* exts = e.QueryString(dpy, EGL_EXTENSIONS);
    if (!e.BindAPI(EGL_OPENGL_API)) {
        why = "eglBindAPI(EGL_OPENGL_API): " + egl_error();
        return nullptr;
    }
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!e.ChooseConfig(dpy, config_attribs, &config, 1, &configs) || configs < 1) {
        if (!has_extension(exts, "EGL_KHR_no_config_context") && !has_extension(exts, "EGL_MESA_configless_context")) {
            why = "no OpenGL pbuffer config and no configless contexts";
            return nullptr;
        }
        config = nullptr;  // EGL_NO_CONFIG_KHR
    }
    EGLContext ctx = EGL_NO_CONTEXT;
    std::string create_error;
    for (const GlVersion& v : kGlVersions) {
        const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, v.major, EGL_CONTEXT_MINOR_VERSION, v.minor,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        ctx = e.CreateContext(dpy, config, EGL_NO_CONTEXT, attribs);
        if (ctx != EGL_NO_CONTEXT) break;
        create_error += (create_error.empty() ? "" : ", ") + std::to_string(v.major) + "." + std::to_string(v.minor) +
                        " core: " + egl_error();
    }
    if (ctx == EGL_NO_CONTEXT) {
        why = "eglCreateContext " + create_error;
        return nullptr;
    }
    EGLSurface surface = EGL_NO_SURFACE;
    if (!has_extension(exts, "EGL_KHR_surfaceless_context")) {
        const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        if (config) surface = e.CreatePbufferSurface(dpy, config, pbuffer_attribs);
        if (surface == EGL_NO_SURFACE) {
            why = "neither EGL_KHR_surfaceless_context nor a pbuffer (" + egl_error() + ")";
            e.DestroyContext(dpy, ctx);
            return nullptr;
        }
    }
    auto p = std::make_unique<EglPlatform>(dpy, ctx, surface);
    if (!e.MakeCurrent(dpy, surface, surface, ctx)) {
        why = "eglMakeCurrent: " + egl_error();
        return nullptr;
    }
    p->path = path;
    return p;
}

// Every display is probed (DESIGN §render): swrast_dri segfaults inside eglCreateContext under
// MESA_EXTENSION_OVERRIDE=-GL_ARB_texture_rg (issue 17), as OSMesa does under a bad driver.
// The child's display and context die with it; the parent's display is still uninitialized.
std::unique_ptr<GlContext::Platform> attempt(EGLDisplay dpy, const std::string& path, std::vector<std::string>& log) {
    std::string why;
    if (dpy != EGL_NO_DISPLAY) {
        const ProbeResult probe = probe_in_child(
            [&] {
                std::string ignored;
                return open_display(dpy, path, ignored) != nullptr;
            },
            "eglInitialize/eglCreateContext", kProbeSeconds);
        if (!probe.safe) {
            log.push_back(path + ": " + probe.why);
            return nullptr;
        }
    }
    auto p = open_display(dpy, path, why);
    log.push_back(path + ": " + (p ? "ok" : why));
    return p;
}

}  // namespace

std::unique_ptr<GlContext::Platform> open_egl_device(int device, std::vector<std::string>& log) {
    const Egl& e = egl();
    if (!e.missing.empty()) {
        log.push_back("egl-device: " + e.missing);
        return nullptr;
    }
    const char* ce = e.client_extensions.c_str();
    if (!e.QueryDevicesEXT || !e.QueryDeviceStringEXT || !e.GetPlatformDisplayEXT ||
        !has_extension(ce, "EGL_EXT_device_enumeration") || !has_extension(ce, "EGL_EXT_platform_device")) {
        log.push_back("egl-device: EGL lacks EGL_EXT_device_enumeration or EGL_EXT_platform_device");
        return nullptr;
    }
    EGLint n = 0;
    if (!e.QueryDevicesEXT(0, nullptr, &n) || n <= 0) {
        log.push_back("egl-device: no devices");
        return nullptr;
    }
    std::vector<EGLDeviceEXT> devices(std::size_t(n), nullptr);
    e.QueryDevicesEXT(n, devices.data(), &n);
    auto software = [&](int i) { return has_extension(e.QueryDeviceStringEXT(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software"); };
    std::vector<int> order;
    if (device >= 0) {
        // A device asked for by index that is not there is a mistake, not a reason to fall back.
        if (device >= n)
            throw UsageError("EGL device " + std::to_string(device) + ": expected a device index 0.." +
                             std::to_string(n - 1));
        order.push_back(device);
    } else {
        for (int i = 0; i < n; ++i) order.push_back(i);
        std::stable_partition(order.begin(), order.end(), [&](int i) { return !software(i); });
    }
    for (int i : order) {
        const std::string path = "egl-device " + std::to_string(i) + (software(i) ? " (software)" : " (hardware)");
        if (auto p = attempt(e.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), path, log)) return p;
    }
    return nullptr;
}

std::unique_ptr<GlContext::Platform> open_egl_surfaceless(std::vector<std::string>& log) {
    const Egl& e = egl();
    if (!e.missing.empty()) {
        log.push_back("egl-surfaceless: " + e.missing);
        return nullptr;
    }
    if (!e.GetPlatformDisplayEXT || !has_extension(e.client_extensions.c_str(), "EGL_MESA_platform_surfaceless")) {
        log.push_back("egl-surfaceless: EGL lacks EGL_MESA_platform_surfaceless");
        return nullptr;
    }
    return attempt(e.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                   "egl-surfaceless", log);
}

}  // namespace bcc
