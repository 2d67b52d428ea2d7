#pragma once
// A rendered frame's time, for plan (docs/DESIGN.md §plan). Declared in bccvol_lib, which has
// no GL, and implemented where the GL is (GlFrameTimer, lib/gl/frame_timer_gl.h, in
// bccvol_gl): what plan times and which variant wins (lib/eval/plan_frames.h) is library
// work, and a test drives it with a timer of its own and no context.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/render/scene.h>

#include <string>

namespace bcc {

class FrameTimer {
public:
    virtual ~FrameTimer() = default;
    // Milliseconds per frame of `scene` cast through v reconstructed by k's pp-form with
    // `fetch` texture fetches: the median of `frames` (>= 1) frames after an untimed one.
    // UsageError for a variant k does not have (LIN where fetch_lin == 0).
    virtual double frame_ms(const Volume& v, const Kernel& k, Fetch fetch, const Scene& scene, int frames) = 0;
    // What the frames run on, as reports name it (GL_RENDERER for GlFrameTimer).
    virtual std::string renderer() const = 0;
};

}  // namespace bcc
