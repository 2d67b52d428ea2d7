#include <bccvol/gl/context_platform.h>
#include <bccvol/util/error.h>

#include <utility>

namespace bcc {

const char* to_string(GlBackend b) {
    switch (b) {
        case GlBackend::Egl: return "egl";
        case GlBackend::OSMesa: return "osmesa";
        default: return "auto";
    }
}

GlBackend parse_gl_backend(const std::string& s) {
    if (s == "auto") return GlBackend::Auto;
    if (s == "egl") return GlBackend::Egl;
    if (s == "osmesa") return GlBackend::OSMesa;
    throw UsageError("unknown GL backend '" + s + "' (expected auto, egl or osmesa)");
}

GlContext::GlContext(std::unique_ptr<Platform> p) : platform_(std::move(p)) {
    const int version = gladLoadGLUserPtr(
        [](void* self, const char* name) { return static_cast<const Platform*>(self)->proc(name); }, platform_.get());
    if (!version) throw Error(platform_->path + ": glad could not load OpenGL from the context");
    info_.major = GLAD_VERSION_MAJOR(version);
    info_.minor = GLAD_VERSION_MINOR(version);
    auto str = [](GLenum e) {
        const GLubyte* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("(none)");
    };
    info_.vendor = str(GL_VENDOR);
    info_.renderer = str(GL_RENDERER);
    info_.version = str(GL_VERSION);
    info_.glsl = str(GL_SHADING_LANGUAGE_VERSION);
    info_.path = platform_->path;
    if (info_.major * 10 + info_.minor < 33)
        throw Error(info_.path + ": OpenGL " + info_.version + " (" + info_.renderer + "), expected 3.3 core or newer");
}

GlContext::GlContext(GlContext&&) noexcept = default;
GlContext& GlContext::operator=(GlContext&&) noexcept = default;
GlContext::~GlContext() = default;

GlContext create_context(GlBackend backend, int device, std::string* log) {
    std::vector<std::string> tried;
    std::vector<std::unique_ptr<GlContext::Platform> (*)(int, std::vector<std::string>&)> openers;
    if (backend != GlBackend::OSMesa) {
        openers.push_back(open_egl_device);
        openers.push_back([](int, std::vector<std::string>& t) { return open_egl_surfaceless(t); });
    }
    if (backend != GlBackend::Egl) openers.push_back([](int, std::vector<std::string>& t) { return open_osmesa(t); });
    // One line: every user-facing error is one line on stderr.
    auto lines = [&] {
        std::string s;
        for (const std::string& t : tried) s += (s.empty() ? "" : "; ") + t;
        return s;
    };
    for (auto open : openers) {
        std::unique_ptr<GlContext::Platform> p = open(device, tried);
        if (!p) continue;
        try {
            GlContext c(std::move(p));
            if (log) *log = lines();
            return c;
        } catch (const Error& e) {  // a context too old to use: try the next way
            tried.push_back(e.what());
        }
    }
    if (log) *log = lines();
    throw Error(std::string("no OpenGL context (--gl ") + to_string(backend) + "); expected a GL 3.3+ core context, tried: " + lines());
}

}  // namespace bcc
