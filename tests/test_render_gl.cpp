// The ray caster (lib/render/ray_caster_gl, shaders/raycast_fragment.glsl) and bccvol
// render, against analytic truth: the sphere-distance function's iso-surface is a sphere
// whose depth and normal are known at every pixel. Contexts are made inside the test cases
// (test discovery runs this binary at build time); where none can be made a case WARNs why
// and checks nothing.
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/gl/context.h>
#include <bccvol/io/image_file.h>
#include <bccvol/lattice/value_range.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/render/angle_error.h>
#include <bccvol/render/ray_caster_gl.h>
#include <bccvol/render/transfer_function.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include "cli_helpers.h"
#include "gl_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <sys/wait.h>
#include <unistd.h>

using namespace bcc;
using namespace bcc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The number after "key": in a one-line JSON object; NaN when absent.
double json_number(const std::string& json, const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    return at == std::string::npos ? std::nan("") : std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double angle_deg(const Vec3& a, const Vec3& b) {
    return std::acos(std::clamp(dot(a, b) / std::sqrt(dot(a, a) * dot(b, b)), -1.0, 1.0)) * 180 / kPi;
}

// The ray eye + t d (d unit) against the sphere of radius r around the origin.
struct SphereHit {
    double t;        // first intersection; NaN when the ray misses
    double closest;  // the ray's distance from the centre
    double cos_incidence;
};
SphereHit intersect_sphere(const Vec3& eye, const Vec3& d, double r) {
    const double b = dot(eye, d), c = dot(eye, eye) - r * r;
    const double closest = std::sqrt(std::max(0.0, dot(eye, eye) - b * b));
    if (b * b - c < 0) return {std::nan(""), closest, 0};
    const double t = -b - std::sqrt(b * b - c);
    const Vec3 x = {eye[0] + t * d[0], eye[1] + t * d[1], eye[2] + t * d[2]};
    return {t, closest, -dot(x, d) / r};
}

// Every variant a kernel has: both forms with NN fetches, LIN (pp-form) where Table 1 has it.
std::vector<KernelVariant> variants(const Kernel& k) {
    std::vector<KernelVariant> v = {{k, Form::PP, Fetch::NN}, {k, Form::B, Fetch::NN}};
    if (k.fetch_lin > 0) v.push_back({k, Form::PP, Fetch::LIN});
    return v;
}

// The sphere-distance function on the kernel's lattice, as the kernel must reconstruct it:
// prefiltered for a kernel that does not interpolate (the BCC B-splines with their default
// 1% epsilon).
Volume sphere_volume(const Kernel& k) {
    const LatticeSpec spec = k.lattice == LatticeKind::CC ? parse_lattice_size(LatticeKind::CC, "32", Box{}, 2)
                                                          : parse_lattice_size(LatticeKind::BCC, "24x24x48", Box{}, 2);
    return bcc::test::periodic_coefficients(resample_function(find_function("sphere"), spec), k);
}

// Camera above the sphere, looking down at a point above its centre: the sphere sits in the
// lower part of the image and the top rows see only background.
Scene sphere_scene(int size) {
    Scene s;
    s.camera = parse_lookat("0,-3,2,0,0,0.3", 30);
    s.width = s.height = size;
    s.iso = 0.5;
    return s;
}

// A context for one test case's kernel sections. Catch reruns the case from its top for
// each section, so with_context there would make a context per kernel; this one is made by
// the first run and given back by the last kernel's section (a guard, so also when that
// section fails), so that one context is alive at a time when the next case makes its own.
class CaseContext {
public:
    // The context, or nullptr after WARNing why there is none (as with_context: ctest shows
    // the case skipped).
    const GlInfo* get() {
        if (!tried_) {
            tried_ = true;
            try {
                context_ = std::make_unique<GlContext>(create_context(GlBackend::Auto));
            } catch (const Error& e) {
                why_ = e.what();
            }
        }
        if (!context_) {
            WARN("skipped on --gl auto: " << why_);
            tried_ = false;
            return nullptr;
        }
        return &context_->info();
    }
    // Gives the context back when destroyed while `last` is true.
    struct Release {
        CaseContext& c;
        bool last;
        ~Release() {
            if (last) {
                c.context_.reset();
                c.tried_ = false;
            }
        }
    };

private:
    std::unique_ptr<GlContext> context_;
    std::string why_;
    bool tried_ = false;
};

}  // namespace

TEST_CASE("render: transfer function files", "[render]") {
    TempDir t;
    std::ofstream(t / "ok.tf") << "# value r g b a\n1 0 0 1 1\n\n0 1 0 0 0.5   # first by value\n";
    const TransferFunction tf = read_transfer_function(t / "ok.tf");
    REQUIRE(tf.points.size() == 2);
    CHECK(tf.points[0].value == 0);
    CHECK(tf(0.5)[0] == Approx(0.5));
    CHECK(tf(-3)[3] == Approx(0.5));
    CHECK(tf(9)[2] == Approx(1));
    const std::vector<float> table = tf.table(3);
    CHECK(table.size() == 12);
    CHECK(table[4 + 3] == Approx(0.75));
    struct Bad {
        const char* text;
        const char* expect;
    } bad[] = {{"0 1 1 1\n1 0 0 0 0\n", "bad.tf:1: expected 'value r g b a'"},
               {"0 1 1 1 1\n1 0 2 0 0\n", "bad.tf:2: expected r, g, b, a in 0..1"},
               {"0 1 1 1 1\nzero 0 0 0 0\n", "bad.tf:2:"},
               {"0 1 1 1 1\n0 0 0 0 0\n", "bad.tf:2: expected one point per value"},
               {"0 1 1 1 1\n", "expected at least two points, given 1"}};
    for (const Bad& b : bad) {
        INFO(b.text);
        std::ofstream(t / "bad.tf") << b.text;
        CHECK_THROWS_WITH(read_transfer_function(t / "bad.tf"), Catch::Contains(b.expect));
    }
    CHECK_THROWS_WITH(read_transfer_function(t / "none.tf"), Catch::Contains("cannot read"));
}

TEST_CASE("render: step units and the iso range", "[render]") {
    const LatticeSpec cc = parse_lattice_size(LatticeKind::CC, "40", Box{}, 0);
    const LatticeSpec bcc = parse_lattice_size(LatticeKind::BCC, "28x28x56", Box{}, 0);
    CHECK(world_step(cc, 1) == Approx(2.0 / 39));
    CHECK(world_step(bcc, 1) == Approx(4.0 / 55));  // one coset spacing: 2 doubled-grid units
    Volume v = test::random_volume(LatticeKind::BCC, "4x4x8", 1, 3);
    v.coset[1][5] = 7;
    CHECK(value_range(v).with_pad.hi == 7);
    CHECK(framing_distance(Box{}, 60) == Approx(2 * std::sqrt(3.0)));
}

TEST_CASE("render gl: the sphere's depth and normals are the analytic ones, top rows up", "[gl][render]") {
    const Scene scene = sphere_scene(64);
    const int n = scene.width;
    static CaseContext gl;
    const GlInfo* info = gl.get();
    if (!info) return;
    INFO("--gl auto: " << info->renderer << " via " << info->path);
    const Kernel* last = nullptr;
    for (const Kernel& k : kernels())
        if (k.degree > 0) last = &k;  // nearest: no normals to speak of
    for (const Kernel& k : kernels()) {
        if (k.degree == 0) continue;
        DYNAMIC_SECTION(k.name) {
            const CaseContext::Release release{gl, &k == last};
            const Volume v = sphere_volume(k);
            const double half_step = 0.5 * world_step(v.spec, scene.step);
            // Smooth kernels (C2: tricubic, quintic) to 1 degree; the C0 ones have a gradient
            // constant per cell, which on this lattice is off by up to 6 degrees. The C0
            // cosine-weighted one is, near each coset's points (W = 1), that coset's trilinear
            // alone on a grid twice as coarse, plus grad W (T0 - T1): 6.3 measured, held to 7.
            const double max_angle = k.continuity >= 2 ? 1.0 : (test::polynomial_pieces(k) ? 6.0 : 7.0);
            for (const KernelVariant& kv : variants(k)) {
                INFO(to_string(kv) << " on " << v.spec.size_string());
                GlRayCaster rc(v, kv, scene, ShaderLibrary());
                const Image colour = rc.colour();
                const Image g = rc.geometry();
                const auto& depth = g.channel("depth");
                int hits = 0, hits_top = 0, checked = 0;
                double worst_depth = 0, worst_angle = 0;
                std::vector<double> row_nz(n, 0.0), row_hits(n, 0.0);
                for (int py = 0; py < n; ++py)
                    for (int px = 0; px < n; ++px) {
                        const std::size_t i = std::size_t(py) * n + px;
                        const Vec3 d = pixel_ray(scene.camera, n, n, px, py);
                        const SphereHit s = intersect_sphere(scene.camera.eye, d, 0.5);
                        const bool hit = std::isfinite(depth[i]);
                        CHECK((colour.channel("A")[i] == 1.0f) == hit);
                        if (hit) {
                            ++hits;
                            hits_top += py < n / 4;
                            // No surface where the sphere is not: the ray passes close to it.
                            CHECK(s.closest < 0.52);
                            const Vec3 x = {scene.camera.eye[0] + depth[i] * d[0], scene.camera.eye[1] + depth[i] * d[1],
                                            scene.camera.eye[2] + depth[i] * d[2]};
                            const Vec3 nrm = {g.channel("normal.x")[i], g.channel("normal.y")[i], g.channel("normal.z")[i]};
                            worst_angle = std::max(worst_angle, angle_deg(nrm, x));
                            row_nz[py] += nrm[2];
                            row_hits[py] += 1;
                        }
                        // Away from the silhouette, where a reconstruction error of the radius moves
                        // the hit by much more than itself: the hit, at the analytic depth.
                        if (s.cos_incidence >= 0.3) {
                            ++checked;
                            CHECK(hit);
                            if (hit) worst_depth = std::max(worst_depth, std::fabs(depth[i] - s.t));
                        }
                    }
                INFO("worst depth error " << worst_depth << " (half a step " << half_step << "), worst normal "
                                          << worst_angle << " degrees");
                CHECK(checked > n * n / 8);
                CHECK(worst_depth <= half_step);
                CHECK(worst_angle <= max_angle);
                // What is up in the scene is at the top of the image: no sphere in the top rows,
                // normals pointing up at its top edge and down at its bottom edge.
                CHECK(hits_top == 0);
                int top = 0, bottom = n - 1;
                while (top < n && row_hits[top] == 0) ++top;
                while (bottom > 0 && row_hits[bottom] == 0) --bottom;
                REQUIRE(top < bottom);
                CHECK(row_nz[top] / row_hits[top] > 0.5);
                CHECK(row_nz[bottom] / row_hits[bottom] < -0.5);
            }
        }
    }
}

TEST_CASE("render gl: fetches per reconstruction, counted in the shader, are Table 1's", "[gl][render]") {
    Scene scene;
    scene.camera = parse_lookat("0.3,0.2,0.1,1,1,1", 40);  // inside the box: every ray reconstructs
    scene.width = scene.height = 12;
    scene.iso = 1e9;  // no hit: every ray runs through the whole box
    scene.skip = false;  // and samples it all (skipping would step over every brick)
    static CaseContext gl;
    const GlInfo* info = gl.get();
    if (!info) return;
    INFO("--gl auto: " << info->renderer << " via " << info->path);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const CaseContext::Release release{gl, &k == &kernels().back()};
        const Volume v = k.lattice == LatticeKind::CC ? test::random_volume(LatticeKind::CC, "8", 1, 2)
                                                      : test::random_volume(LatticeKind::BCC, "5x5x10", 1, 2);
        for (const KernelVariant& kv : variants(k)) {
            INFO(to_string(kv));
            GlRayCaster rc(v, kv, scene, ShaderLibrary());
            const FetchCount c = rc.count_fetches();
            CHECK(c.pixels == 144u);
            CHECK(c.reconstructions >= 144 * 3);
            CHECK(c.min == c.max);
            CHECK(c.min == (kv.fetch == Fetch::LIN ? k.fetch_lin : k.fetch_nn));
        }
    }
}

TEST_CASE("render gl: an emission-absorption transfer function", "[gl][render]") {
    TempDir t;
    // Opaque red inside radius 0.5 of the sphere-distance function, clear outside.
    std::ofstream(t / "red.tf") << "0.49 1 0 0 1\n0.51 1 0 0 0\n";
    Scene scene = sphere_scene(32);
    scene.transfer = read_transfer_function(t / "red.tf");
    scene.background = {0, 0, 1};
    const Volume v = sphere_volume(find_kernel("cc-trilinear"));
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        GlRayCaster rc(v, {find_kernel("cc-trilinear"), Form::PP, Fetch::NN}, scene, ShaderLibrary());
        const Image img = rc.colour();
        for (int py = 0; py < 32; ++py)
            for (int px = 0; px < 32; ++px) {
                const std::size_t i = std::size_t(py) * 32 + px;
                const SphereHit s = intersect_sphere(scene.camera.eye, pixel_ray(scene.camera, 32, 32, px, py), 0.5);
                INFO(px << "," << py);
                if (s.closest < 0.4) {  // through the core: opaque red
                    CHECK(img.channel("A")[i] > 0.99f);
                    CHECK(img.channel("R")[i] > 0.98f);
                } else if (s.closest > 0.55) {  // outside: the background
                    CHECK(img.channel("A")[i] == 0.0f);
                    CHECK(img.channel("B")[i] == 1.0f);
                }
            }
        CHECK_THROWS_WITH(rc.geometry(), Catch::Contains("transfer function"));
    });
}

TEST_CASE("render gl: bccvol render writes EXR channels as documented, and benchmarks", "[gl][render][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function sphere --lattice bcc --size 12x12x24 --pad 2 -q -o " + t / "s.vdb").code == 0);
    with_context(GlBackend::Auto, [&](const GlInfo& info) {
        const Run r = bccvol(t, "render " + t / "s.vdb --kernel bcc-linear --iso 0.5 --size 24x20 --function sphere "
                                            "--lookat 0,-3,2,0,0,0.3 --bench 2 --json -o " + t / "s.exr");
        REQUIRE(r.code == 0);
        const Image img = read_exr(t / "s.exr");
        CHECK(img.width == 24);
        CHECK(img.height == 20);
        std::vector<std::string> names;
        for (const auto& c : img.channels) names.push_back(c.first);
        CHECK(names == std::vector<std::string>{"A", "B", "G", "R", "angle", "depth", "normal.x", "normal.y", "normal.z"});
        // A miss: depth +inf, normal 0, alpha 0, the background; the top-left corner is one.
        CHECK(std::isinf(img.channel("depth")[0]));
        CHECK(img.channel("normal.z")[0] == 0);
        CHECK(img.channel("A")[0] == 0);
        CHECK(json_number(r.out, "hits") > 0);
        CHECK(json_number(r.out, "frames") == 2);
        CHECK(json_number(r.out, "fps") > 0);
        CHECK(json_number(r.out, "ms_per_frame") == Approx(1e3 / json_number(r.out, "fps")));
        CHECK(json_number(r.out, "fetches_per_sample") == 4);
        // Empty-space skipping is on unless --no-skip, and says so.
        CHECK_THAT(r.out, Catch::Contains("\"skip\": true"));
        CHECK(json_number(r.out, "skip_bricks") >= 1);
        CHECK(json_number(r.out, "skip_bricks_skippable") <= json_number(r.out, "skip_bricks"));
        const Run plain = bccvol(t, "render " + t / "s.vdb --kernel bcc-linear --iso 0.5 --size 24x20 --lookat 0,-3,2,0,0,0.3 "
                                    "--no-skip --json -o " + t / "plain.exr");
        REQUIRE(plain.code == 0);
        CHECK_THAT(plain.out, Catch::Contains("\"skip\": false"));
        CHECK(std::isnan(json_number(plain.out, "skip_bricks")));
        const std::vector<float>& red = img.channel("R");
        const std::vector<float> plain_red = read_exr(t / "plain.exr").channel("R");
        REQUIRE(plain_red.size() == red.size());
        for (std::size_t i = 0; i < red.size(); ++i) CHECK(std::fabs(red[i] - plain_red[i]) <= 1.0f / 255);
        CHECK_THAT(r.out, Catch::Contains("\"variant\": \"bcc-linear pp nn\"") &&
                              Catch::Contains("\"gl_renderer\": \"" + info.renderer + "\""));
        const Run text = bccvol(t, "render " + t / "s.vdb --kernel bcc-linear --size 16 --bench 1 --count-fetches");
        CHECK(text.code == 0);
        CHECK_THAT(text.out, Catch::Contains("median") && Catch::Contains("fps") && Catch::Contains(info.renderer) &&
                                 Catch::Contains("4 to 4") && Catch::Contains("(registry 4)") &&
                                 Catch::Contains("empty-space skipping: "));
        const Run png = bccvol(t, "render " + t / "s.vdb --kernel bcc-linear --iso 0.5 --size 24x20 -q -o " + t / "s.png");
        CHECK(png.code == 0);
        CHECK(png.out.empty());
        int w = 0, h = 0, comps = 0;
        read_png(t / "s.png", &w, &h, &comps);
        CHECK((w == 24 && h == 20 && comps == 3));
    });
}

TEST_CASE("render gl: the angle-error image of Marschner-Lobb, in degrees, and its statistics", "[gl][render][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 40 --pad 2 -q -o " + t / "ml.vdb").code == 0);
    REQUIRE(bccvol(t, "prefilter " + t / "ml.vdb --kernel cc-tricubic -q -o " + t / "mlp.vdb").code == 0);
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        const std::string common = "render " + t / "mlp.vdb --kernel cc-tricubic --iso 0.5 --size 48 --function ml ";
        const Run r = bccvol(t, common + "--json --angle-error " + t / "err.exr -o " + t / "ml.exr");
        REQUIRE(r.code == 0);
        const Image img = read_exr(t / "ml.exr");
        const Image err = read_exr(t / "err.exr");
        REQUIRE(err.has("angle"));
        CHECK(err.channel("angle") == img.channel("angle"));
        // Recomputed from the image: the statistics printed are those of the hit pixels.
        std::vector<float> hit;
        for (float d : img.channel("depth")) hit.push_back(std::isfinite(d) ? 1.0f : 0.0f);
        const AngleStats s = angle_stats(err.channel("angle"), hit);
        CHECK(s.hits > 200);
        CHECK(json_number(r.out, "angle_hits") == s.hits);
        CHECK(json_number(r.out, "angle_mean") == Approx(s.mean));
        CHECK(json_number(r.out, "angle_median") == Approx(s.median));
        CHECK(json_number(r.out, "angle_p95") == Approx(s.p95));
        // Degrees, not radians: ML's normals on 40^3 are tens of degrees off at its outer rings.
        CHECK(s.max > 10);
        CHECK(s.max <= 180);
        CHECK(s.mean > 0.5);
        CHECK(s.mean < 30);
        // The PNG: 0 degrees black, 30 and more white, linear between.
        const Run p = bccvol(t, common + "--angle-error " + t / "err.png -o " + t / "ml.png");
        REQUIRE(p.code == 0);
        CHECK_THAT(p.out, Catch::Contains("mean") && Catch::Contains("median") && Catch::Contains("95th percentile"));
        int w = 0, h = 0, comps = 0;
        const std::vector<unsigned char> grey = read_png(t / "err.png", &w, &h, &comps);
        REQUIRE((w == 48 && h == 48 && comps == 1));
        const std::vector<float>& angle = err.channel("angle");
        for (std::size_t i = 0; i < grey.size(); ++i)
            CHECK(std::abs(int(grey[i]) - int(std::lround(std::min(angle[i] / 30.0f, 1.0f) * 255))) <= 1);
    });
}

TEST_CASE("render gl: bad input, one line each, exit codes, no output left", "[gl][render][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function sphere --lattice cc --size 8 -q -o " + t / "s.vdb").code == 0);
    const std::string s = t / "s.vdb", out = t / "out.png";
    struct Case {
        std::string args;
        int code;
        std::string expect;
    } cases[] = {
        {"render " + s + " --kernel cc-trilinear --size 0 -o " + out, 2, "--size: expected WxH"},
        {"render " + s + " --kernel cc-trilinear --size 16x0 -o " + out, 2, "1 <= W, H <= 65536, given '16x0'"},
        {"render " + s + " --kernel cc-tricubic --form b --fetch lin -o " + out, 2, "expected --form pp with --fetch lin"},
        {"render " + s + " --kernel cc-nearest --fetch lin -o " + out, 2, "n.a."},
        {"render " + s + " --kernel cc-trilinear -o " + t / "out.jpg", 2, "expected a .png or .exr"},
        {"render " + s + " --kernel cc-trilinear", 2, "expected -o OUT.png|exr"},
        {"render " + s + " --kernel cc-trilinear --iso 0.5 --tf x.tf -o " + out, 2, "either --iso or --tf"},
        {"render " + s + " --kernel cc-trilinear --angle-error " + t / "e.png -o " + out, 2, "expected --function"},
        {"render " + s + " --kernel cc-trilinear --lookat 3,0,0,0,0,0 --azimuth 5 -o " + out, 2, "--lookat"},
        {"render " + s + " --kernel cc-trilinear --step 0 -o " + out, 2, "--step"},
        {"render " + s + " --kernel cc-trilinear --background 1,2 -o " + out, 2, "--background"},
        {"render " + s + " --kernel bcc-linear -o " + out, 1, "expects a bcc lattice"},
        {"render " + s + " --kernel cc-trilinear -o " + t / "no/such/dir/x.png", 1, "cannot write"},
        {"render " + s + " --kernel cc-tricubic -o " + out, 1, "does not interpolate"},
        {"render " + t / "missing.vdb --kernel cc-trilinear -o " + out, 1, "cannot read"},
    };
    for (const Case& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, c.args);
        CHECK(r.code == c.code);
        CHECK_THAT(r.err, Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
    // No GL context: the context's own error (naming every way tried), exit 1. glvnd's EGL
    // finds no driver with an empty vendor list.
    const Run none = bccvol(t, "render " + s + " --kernel cc-trilinear --gl egl -o " + out,
                            "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json ");
    if (none.code == 0)
        WARN("this EGL is not glvnd's: could not take its driver away to test the no-context error");
    else {
        CHECK(none.code == 1);
        CHECK_THAT(none.err, Catch::Contains("no OpenGL context (--gl egl)") && Catch::Contains("egl-surfaceless"));
        CHECK(lines(none.err) == 1);
    }
    CHECK(!t.has("out.png"));
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        // Beyond GL_MAX_TEXTURE_SIZE (32768 at most on the drivers we know; --size itself
        // takes up to 65536): a usage error, found once there is a context.
        Run r = bccvol(t, "render " + s + " --kernel cc-trilinear --size 60000x16 -o " + out);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains("GL_MAX_TEXTURE_SIZE"));
        CHECK(lines(r.err) == 1);
        CHECK(!t.has("out.png"));
        // An iso-value outside the data: a warning, the background, exit 0.
        r = bccvol(t, "render " + s + " --kernel cc-trilinear --iso 7 --size 8 --background 0,1,0 -q -o " + out);
        CHECK(r.code == 0);
        CHECK_THAT(r.err, Catch::Contains("warning: iso 7 is outside the data range"));
        CHECK(lines(r.err) == 1);
        int w = 0, h = 0, comps = 0;
        const std::vector<unsigned char> px = read_png(out, &w, &h, &comps);
        REQUIRE(px.size() == 8u * 8 * 3);
        for (std::size_t i = 0; i < px.size(); i += 3) CHECK((px[i] == 0 && px[i + 1] == 255 && px[i + 2] == 0));
        // The samples of a non-interpolating kernel, asked for.
        CHECK(bccvol(t, "render " + s + " --kernel cc-tricubic --size 8 --force -q -o " + out).code == 0);
    });
}

TEST_CASE("plan times a rendered frame per candidate on the renderer at hand", "[gl][render][plan]") {
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        TempDir t;
        const Run r = bccvol(t, "plan --target-error 3e-3 --samples 2000 --max-samples 60000 --image 32x32 --no-least-squares --json -q");
        INFO(r.err);
        REQUIRE(r.code == 0);
        CHECK_THAT(r.out, Catch::Contains("\"ms_per_frame\"") && Catch::Contains("\"fastest_frame\": true"));
    });
}
