#include <bccvol/gl/render_target.h>
#include <bccvol/util/error.h>

#include <cstdio>
#include <string>

namespace bcc {

RenderTarget::RenderTarget(int width, int height, GLenum internal_format)
    : texture_(make_texture()), framebuffer_(make_framebuffer()), width_(width), height_(height) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width < 1 || height < 1 || width > max_size || height > max_size)
        throw Error("render target " + std::to_string(width) + "x" + std::to_string(height) +
                    ": expected 1.." + std::to_string(max_size) + " pixels per side");
    // GL 3.3 has no glTexStorage: glTexImage2D wants a pixel format matching the texture's.
    GLenum format = GL_RGBA, type = GL_FLOAT;
    switch (internal_format) {
        case GL_R32F: format = GL_RED; break;
        case GL_RGBA32F: break;
        case GL_RGBA8: type = GL_UNSIGNED_BYTE; break;
        default: throw Error("render target: expected GL_R32F, GL_RGBA32F or GL_RGBA8");
    }
    GLint previous = 0;  // leave the active unit's binding as it was
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
    glBindTexture(GL_TEXTURE_2D, texture_.id());
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal_format), width, height, 0, format, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, GLuint(previous));
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_.id(), 0);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", unsigned(status));
        throw Error("render target " + std::to_string(width) + "x" + std::to_string(height) +
                    ": framebuffer incomplete (status " + code + ")");
    }
    check_gl("render target");
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

void RenderTarget::read(GLenum format, GLenum type, void* dst) const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, format, type, dst);
    check_gl("reading the render target");
}

}  // namespace bcc
