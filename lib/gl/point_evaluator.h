#pragma once
// A kernel variant's GLSL reconstruction of a volume at given lattice coordinates (CC
// index space, BCC doubled grid), one fragment per point (shaders/eval_fragment.glsl) into
// an R32F target read back as float. Needs a current context (create_context).
#include <bccvol/gl/kernel_variant.h>
#include <bccvol/gl/objects.h>
#include <bccvol/gl/shader_library.h>
#include <bccvol/gl/volume_textures.h>

#include <array>
#include <vector>

namespace bcc {

class GlPointEvaluator {
public:
    // Throws UsageError for a variant that does not exist, Error for shader errors.
    GlPointEvaluator(const Volume& v, const KernelVariant& variant, const ShaderLibrary& lib);
    // The reconstruction at each point, drawn in batches of at most kBatch points.
    std::vector<float> operator()(const std::vector<std::array<float, 3>>& lattice_points);
    // Draw time so far (each batch's draw up to glFinish), without uploads and read-back.
    double draw_seconds() const { return draw_seconds_; }

    static constexpr int kWidth = 1024;
    static constexpr int kBatch = kWidth * 1024;

private:
    // One draw of width x height points (RGBA texels) into values; returns its seconds.
    double draw(const std::vector<float>& texels, int width, int height, float* values);

    GlProgram program_;
    VolumeTextures textures_;
    GlVertexArray vao_;
    GlTexture points_;
    GLint points_location_;
    double draw_seconds_ = 0;
};

}  // namespace bcc
