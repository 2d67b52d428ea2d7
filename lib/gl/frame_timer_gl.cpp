#include <bccvol/gl/frame_timer_gl.h>
#include <bccvol/render/ray_caster_gl.h>

#include <utility>

namespace bcc {

GlFrameTimer::GlFrameTimer(GlContext context, ShaderLibrary shaders)
    : context_(std::move(context)), shaders_(std::move(shaders)) {}

double GlFrameTimer::frame_ms(const Volume& v, const Kernel& k, Fetch fetch, const Scene& scene, int frames) {
    GlRayCaster caster(v, {k, Form::PP, fetch}, scene, shaders_);
    return 1e3 * caster.median_frame_seconds(frames);
}

std::string GlFrameTimer::renderer() const { return context_.info().renderer; }

}  // namespace bcc
