#pragma once
// bccvol render's GL half (docs/DESIGN.md §render): a scene ray cast through a volume by a kernel
// variant's GLSL (shaders/raycast_fragment.glsl after the kernel's file) into an RGBA32F
// target, read back top row first. Needs a current context (create_context). Compiled into
// bccvol_gl, like every *_gl.cpp under lib/render/.
#include <bccvol/gl/kernel_variant.h>
#include <bccvol/gl/objects.h>
#include <bccvol/gl/render_target.h>
#include <bccvol/gl/shader_library.h>
#include <bccvol/gl/volume_textures.h>
#include <bccvol/io/image_file.h>
#include <bccvol/render/brick_grid.h>
#include <bccvol/render/scene.h>

#include <array>
#include <cstddef>

namespace bcc {

// Texture fetches per reconstruction, counted by the shader along every pixel's ray (the
// ray's samples, its bisection and its gradient), over the pixels whose ray reconstructs
// at all: Table 1's number when min == max.
struct FetchCount {
    double min = 0, max = 0;
    double fetches = 0, reconstructions = 0;  // totals over the image
    std::size_t pixels = 0;
};

// Empty-space skipping as built for a scene (Scene::skip): the brick grid's size and how
// many of its bricks the rays may step over.
struct SkipStats {
    bool on = false;
    int brick_voxels = 0;
    double brick = 0;  // side, lattice units
    std::size_t bricks = 0, skippable = 0;
    double build_seconds = 0;  // the grid and its classes, on the CPU (not in any frame time)
};

class GlRayCaster {
public:
    // UsageError for a variant that does not exist or an image larger than this GL's
    // GL_MAX_TEXTURE_SIZE / GL_MAX_VIEWPORT_DIMS; Error for a volume of the wrong lattice and
    // for shader errors.
    GlRayCaster(const Volume& v, const KernelVariant& variant, const Scene& scene, const ShaderLibrary& lib);

    // R, G, B: the image over the background, linear; A: the volume's opacity (1 where the
    // ray hit the iso-surface).
    Image colour();
    // Iso-surface scenes: depth (world distance from the eye to the hit, +inf where the ray
    // misses) and normal.x, normal.y, normal.z (the unit gradient of the reconstruction, in
    // world space, pointing to larger values; 0 at misses).
    Image geometry();
    // One untimed frame (llvmpipe compiles at first use), then `frames` colour frames, each
    // timed from glFinish to glFinish and not read back: the median seconds per frame.
    // frames >= 1.
    double median_frame_seconds(int frames);
    // The same rays through a copy of the program built with COUNT_FETCHES.
    FetchCount count_fetches();
    const SkipStats& skip_stats() const { return skip_stats_; }

private:
    // Draws into the target; `strict`: every uniform set must be in the program (the
    // counting program drops the shading ones, since its pixels hold counts).
    void draw(const GlProgram& p, bool geometry, bool strict);
    std::vector<float> read_rgba();  // rows top first

    const KernelVariant variant_;
    const Scene scene_;
    const ShaderLibrary lib_;
    const LatticeSpec spec_;
    GlProgram program_;
    VolumeTextures textures_;
    RenderTarget target_;
    GlVertexArray vao_;
    GlTexture transfer_;
    SkipStats skip_stats_;
    GlTexture brick_class_;  // Scene::skip: one BrickClass per brick
};

}  // namespace bcc
