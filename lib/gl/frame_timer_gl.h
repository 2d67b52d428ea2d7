#pragma once
// FrameTimer (lib/eval/frame_timer.h) on the GL: each frame by GlRayCaster in the context
// and with the shaders it is given, which it keeps (one context at a time, gl/context.h).
#include <bccvol/eval/frame_timer.h>
#include <bccvol/gl/context.h>
#include <bccvol/gl/shader_library.h>

namespace bcc {

class GlFrameTimer final : public FrameTimer {
public:
    GlFrameTimer(GlContext context, ShaderLibrary shaders);
    double frame_ms(const Volume& v, const Kernel& k, Fetch fetch, const Scene& scene, int frames) override;
    std::string renderer() const override;

private:
    GlContext context_;
    ShaderLibrary shaders_;
};

}  // namespace bcc
