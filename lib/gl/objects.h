#pragma once
// Owning handles for GL object names: deleted when they go out of scope, movable.
#include <glad/gl.h>

#include <utility>

namespace bcc {

template <class Delete>
class GlName {
public:
    GlName() = default;
    explicit GlName(GLuint id) : id_(id) {}
    GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
    GlName& operator=(GlName&& o) noexcept {
        std::swap(id_, o.id_);
        return *this;
    }
    ~GlName() {
        if (id_) Delete()(id_);
    }
    GLuint id() const { return id_; }

private:
    GLuint id_ = 0;
};

struct DeleteTexture {
    void operator()(GLuint n) const { glDeleteTextures(1, &n); }
};
struct DeleteFramebuffer {
    void operator()(GLuint n) const { glDeleteFramebuffers(1, &n); }
};
struct DeleteVertexArray {
    void operator()(GLuint n) const { glDeleteVertexArrays(1, &n); }
};
struct DeleteShader {
    void operator()(GLuint n) const { glDeleteShader(n); }
};
struct DeleteProgram {
    void operator()(GLuint n) const { glDeleteProgram(n); }
};

using GlTexture = GlName<DeleteTexture>;
using GlFramebuffer = GlName<DeleteFramebuffer>;
using GlVertexArray = GlName<DeleteVertexArray>;
using GlShader = GlName<DeleteShader>;
using GlProgram = GlName<DeleteProgram>;

inline GlTexture make_texture() {
    GLuint n = 0;
    glGenTextures(1, &n);
    return GlTexture(n);
}
inline GlFramebuffer make_framebuffer() {
    GLuint n = 0;
    glGenFramebuffers(1, &n);
    return GlFramebuffer(n);
}
inline GlVertexArray make_vertex_array() {
    GLuint n = 0;
    glGenVertexArrays(1, &n);
    return GlVertexArray(n);
}

// Throws Error "<what>: GL_INVALID_...": the GL state after a step that must not fail.
void check_gl(const char* what);

}  // namespace bcc
