#pragma once
// An off-screen colour target: one texture attached to one framebuffer object.
#include <bccvol/gl/objects.h>

namespace bcc {

class RenderTarget {
public:
    // internal_format: a colour-renderable format (GL_R32F for eval values).
    RenderTarget(int width, int height, GLenum internal_format);
    // Binds the framebuffer and sets the viewport to the whole target.
    void bind() const;
    // Rows bottom-up, as GL stores them; dst holds width*height pixels of format/type.
    void read(GLenum format, GLenum type, void* dst) const;
    int width() const { return width_; }
    int height() const { return height_; }

private:
    GlTexture texture_;
    GlFramebuffer framebuffer_;
    int width_, height_;
};

}  // namespace bcc
