#include <bccvol/gl/objects.h>
#include <bccvol/util/error.h>

#include <cstdio>
#include <string>

namespace bcc {

void check_gl(const char* what) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) return;
    const char* name = nullptr;
    switch (e) {
        case GL_INVALID_ENUM: name = "GL_INVALID_ENUM"; break;
        case GL_INVALID_VALUE: name = "GL_INVALID_VALUE"; break;
        case GL_INVALID_OPERATION: name = "GL_INVALID_OPERATION"; break;
        case GL_INVALID_FRAMEBUFFER_OPERATION: name = "GL_INVALID_FRAMEBUFFER_OPERATION"; break;
        case GL_OUT_OF_MEMORY: name = "GL_OUT_OF_MEMORY"; break;
    }
    char b[32];
    if (!name) {
        std::snprintf(b, sizeof b, "GL error 0x%04x", unsigned(e));
        name = b;
    }
    throw Error(std::string(what) + ": " + name);
}

}  // namespace bcc
