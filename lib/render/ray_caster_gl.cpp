#include <bccvol/gl/program.h>
#include <bccvol/render/ray_caster_gl.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace bcc {

namespace {

// Entries of the transfer function's texture: finer than any hand-written control points.
constexpr int kTransferEntries = 1024;

const Scene& checked_size(const Scene& s) {
    GLint max_texture = 0, max_viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
    const int max_w = std::min(max_texture, max_viewport[0]), max_h = std::min(max_texture, max_viewport[1]);
    if (s.width < 1 || s.height < 1 || s.width > max_w || s.height > max_h)
        throw UsageError("--size: expected 1x1 to " + std::to_string(max_w) + "x" + std::to_string(max_h) +
                         " (GL_MAX_TEXTURE_SIZE, GL_MAX_VIEWPORT_DIMS of " +
                         reinterpret_cast<const char*>(glGetString(GL_RENDERER)) + "), given " +
                         std::to_string(s.width) + "x" + std::to_string(s.height));
    return s;
}

GlProgram raycast_program(const KernelVariant& v, const Scene& s, const ShaderLibrary& lib, bool count) {
    check_variant(v);
    std::string defines = variant_defines(v) + "#define MAX_STEPS " + std::to_string(kMaxStepsPerRay) + "\n";
    if (s.transfer) defines += "#define RAYCAST_TF\n";
    if (s.skip) defines += "#define SKIP\n";
    if (count) defines += "#define COUNT_FETCHES\n";
    return build_program(lib, defines, {"fullscreen_vertex.glsl"}, {kernel_shader_file(v.kernel), "raycast_fragment.glsl"});
}

VolumeTextures raycast_textures(const Volume& vol, const KernelVariant& v) {
    check_lattice(v.kernel, vol.spec, "the volume");
    return VolumeTextures(vol, texture_layout(v.kernel, v.fetch), v.fetch);
}

GlTexture transfer_texture(const Scene& s) {
    if (!s.transfer) return GlTexture();
    GlTexture t = make_texture();
    glBindTexture(GL_TEXTURE_1D, t.id());
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    const std::vector<float> table = s.transfer->table(kTransferEntries);
    glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, kTransferEntries, 0, GL_RGBA, GL_FLOAT, table.data());
    check_gl("uploading the transfer function");
    return t;
}

// The scene's brick classes as a texture (docs/DESIGN.md §render), built on the CPU once per caster.
GlTexture brick_class_texture(const Volume& v, const Kernel& k, const Scene& s, SkipStats& stats) {
    stats.on = s.skip;
    if (!s.skip) return GlTexture();
    const auto t0 = std::chrono::steady_clock::now();
    const BrickGrid g = build_brick_grid(v, k);
    // Against the float iso-value the shader compares with.
    const std::vector<BrickClass> classes =
        s.transfer ? classify_transfer(g, *s.transfer, kTransferEntries) : classify_iso(g, double(float(s.iso)));
    // One texel per brick: class + 4 x skip radius (shaders/brick_grid.glsl decodes it).
    const std::vector<int> radius = skip_radius(g, classes);
    std::vector<float> texels(classes.size());
    for (std::size_t i = 0; i < classes.size(); ++i) texels[i] = float(int(classes[i]) + 4 * radius[i]);
    stats.brick_voxels = kBrickVoxels;
    stats.brick = g.brick;
    stats.bricks = classes.size();
    stats.skippable = count_skippable(classes);
    stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r32f_texture_3d(g.dims, texels.data(), Fetch::NN);
}

std::array<float, 3> f3(const Vec3& v, double scale = 1.0) {
    return {float(v[0] * scale), float(v[1] * scale), float(v[2] * scale)};
}

}  // namespace

GlRayCaster::GlRayCaster(const Volume& v, const KernelVariant& variant, const Scene& scene, const ShaderLibrary& lib)
    : variant_(variant),
      scene_(checked_size(scene)),
      lib_(lib),
      spec_(v.spec),
      program_(raycast_program(variant, scene, lib, false)),
      textures_(raycast_textures(v, variant)),
      target_(scene.width, scene.height, GL_RGBA32F),
      vao_(make_vertex_array()),
      transfer_(transfer_texture(scene)),
      brick_class_(brick_class_texture(v, variant.kernel, scene, skip_stats_)) {}

void GlRayCaster::draw(const GlProgram& p, bool geometry, bool strict) {
    auto loc = [&](const char* name) { return strict ? uniform_location(p, name) : glGetUniformLocation(p.id(), name); };
    auto vec3 = [&](const char* name, const std::array<float, 3>& x) { glUniform3f(loc(name), x[0], x[1], x[2]); };
    target_.bind();
    // Unit 0: the transfer function; the volume's textures follow (one or two), then the bricks.
    textures_.bind(p, 1);
    if (scene_.skip) {
        glActiveTexture(GL_TEXTURE3);
        glBindTexture(GL_TEXTURE_3D, brick_class_.id());
        glUniform1i(loc("u_brick_class"), 3);
        glUniform1f(loc("u_brick"), float(skip_stats_.brick));
    }
    const CameraFrame fr = camera_frame(scene_.camera);
    const double half_height = std::tan(0.5 * scene_.camera.fov_deg * 3.14159265358979323846 / 180.0);
    glUniform2f(loc("u_size"), float(scene_.width), float(scene_.height));
    vec3("u_eye", f3(scene_.camera.eye));
    vec3("u_forward", f3(fr.forward));
    vec3("u_right", f3(fr.right, half_height * scene_.width / scene_.height));
    vec3("u_up", f3(fr.up, half_height));
    vec3("u_box_lo", f3(spec_.box.lo));
    vec3("u_box_hi", f3(spec_.box.hi));
    const Vec3 h = spec_.step();
    vec3("u_to_lattice", {float(1 / h[0]), float(1 / h[1]), float(1 / h[2])});
    glUniform1f(loc("u_step"), float(world_step(spec_, scene_.step)));
    vec3("u_background", f3(scene_.background));
    if (scene_.transfer) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_1D, transfer_.id());
        glUniform1i(loc("u_tf"), 0);
        glUniform2f(loc("u_tf_range"), float(scene_.transfer->points.front().value),
                    float(scene_.transfer->points.back().value));
        glUniform1f(loc("u_step_voxels"), float(scene_.step));
    } else {
        glUniform1f(loc("u_iso"), float(scene_.iso));
        glUniform1f(loc("u_gradient_step"), float(scene_.gradient_step));
        vec3("u_color", f3(scene_.color));
        glUniform1i(loc("u_geometry"), geometry ? 1 : 0);
    }
    glBindVertexArray(vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    check_gl("ray casting");
}

std::vector<float> GlRayCaster::read_rgba() {
    std::vector<float> px(std::size_t(scene_.width) * scene_.height * 4);
    target_.read(GL_RGBA, GL_FLOAT, px.data());
    flip_rows(px, scene_.width, scene_.height, 4);
    return px;
}

Image GlRayCaster::colour() {
    draw(program_, false, true);
    const std::vector<float> px = read_rgba();
    Image img(scene_.width, scene_.height);
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) {
        std::vector<float>& ch = img.channel(names[c]);
        for (std::size_t i = 0; i < ch.size(); ++i) ch[i] = px[4 * i + c];
    }
    return img;
}

Image GlRayCaster::geometry() {
    if (scene_.transfer) throw Error("depth and normals belong to an iso-surface; this scene has a transfer function");
    draw(program_, true, true);
    const std::vector<float> px = read_rgba();
    Image img(scene_.width, scene_.height);
    std::vector<float>& depth = img.channel("depth");
    std::vector<float>* n[3] = {&img.channel("normal.x"), &img.channel("normal.y"), &img.channel("normal.z")};
    for (std::size_t i = 0; i < depth.size(); ++i) {
        // The shader marks a miss with depth -1: a float target has no portable infinity.
        depth[i] = px[4 * i + 3] < 0 ? std::numeric_limits<float>::infinity() : px[4 * i + 3];
        for (int a = 0; a < 3; ++a) (*n[a])[i] = px[4 * i + a];
    }
    return img;
}

double GlRayCaster::median_frame_seconds(int frames) {
    draw(program_, false, true);
    std::vector<double> t;
    for (int i = 0; i < frames; ++i) {
        glFinish();
        const auto t0 = std::chrono::steady_clock::now();
        draw(program_, false, true);
        glFinish();
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    const std::size_t m = t.size() / 2;
    return t.size() % 2 ? t[m] : 0.5 * (t[m - 1] + t[m]);
}

FetchCount GlRayCaster::count_fetches() {
    const GlProgram counting = raycast_program(variant_, scene_, lib_, true);
    draw(counting, false, false);
    const std::vector<float> px = read_rgba();
    FetchCount c;
    c.min = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < px.size(); i += 4) {
        if (px[i + 1] == 0) continue;  // the ray missed the box
        const double per = px[i] / px[i + 1];
        c.min = std::min(c.min, per);
        c.max = std::max(c.max, per);
        c.fetches += px[i];
        c.reconstructions += px[i + 1];
        ++c.pixels;
    }
    if (c.pixels == 0) c.min = 0;
    return c;
}

}  // namespace bcc
