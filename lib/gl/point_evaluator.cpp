#include <bccvol/gl/point_evaluator.h>
#include <bccvol/gl/program.h>
#include <bccvol/gl/render_target.h>

#include <algorithm>
#include <chrono>

namespace bcc {

namespace {

GlProgram variant_program(const KernelVariant& v, const ShaderLibrary& lib) {
    check_variant(v);
    return build_program(lib, variant_defines(v), {"fullscreen_vertex.glsl"},
                         {kernel_shader_file(v.kernel), "eval_fragment.glsl"});
}

VolumeTextures variant_textures(const Volume& vol, const KernelVariant& v) {
    check_lattice(v.kernel, vol.spec, "the volume");
    return VolumeTextures(vol, texture_layout(v.kernel, v.fetch), v.fetch);
}

}  // namespace

GlPointEvaluator::GlPointEvaluator(const Volume& v, const KernelVariant& variant, const ShaderLibrary& lib)
    : program_(variant_program(variant, lib)),
      textures_(variant_textures(v, variant)),
      vao_(make_vertex_array()),
      points_(make_texture()),
      points_location_(uniform_location(program_, "u_points")) {
    glBindTexture(GL_TEXTURE_2D, points_.id());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    // One untimed draw: drivers that compile shaders at first use (llvmpipe) do it here.
    float value = 0;
    draw(std::vector<float>(4, 0.0f), 1, 1, &value);
}

double GlPointEvaluator::draw(const std::vector<float>& texels, int width, int height, float* values) {
    RenderTarget target(width, height, GL_R32F);
    target.bind();
    // Unit 0 holds the points, the volume's textures follow; bound at every draw, so that
    // several evaluators can take turns.
    textures_.bind(program_, 1);
    glUniform1i(points_location_, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, points_.id());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, texels.data());
    glBindVertexArray(vao_.id());
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    target.read(GL_RED, GL_FLOAT, values);
    check_gl("evaluating points");
    return secs;
}

std::vector<float> GlPointEvaluator::operator()(const std::vector<std::array<float, 3>>& pts) {
    std::vector<float> out(pts.size()), texels, values;
    for (std::size_t first = 0; first < pts.size(); first += kBatch) {
        const std::size_t n = std::min<std::size_t>(kBatch, pts.size() - first);
        const int height = int((n + kWidth - 1) / kWidth);
        texels.assign(std::size_t(kWidth) * height * 4, 0.0f);
        for (std::size_t j = 0; j < n; ++j) std::copy(pts[first + j].begin(), pts[first + j].end(), &texels[4 * j]);
        values.resize(std::size_t(kWidth) * height);
        draw_seconds_ += draw(texels, kWidth, height, values.data());
        std::copy(values.begin(), values.begin() + std::ptrdiff_t(n), out.begin() + std::ptrdiff_t(first));
    }
    return out;
}

}  // namespace bcc
