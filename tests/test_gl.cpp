// The GLSL library against the CPU evaluators, on each way this machine can make a context
// (EGL, OSMesa; Mesa llvmpipe where there is no GPU). Contexts are made inside the test
// cases: test discovery runs this binary at build time, where no GL may be needed. Where
// no context can be made, the case WARNs with the reason and checks nothing.
#include "test_helpers.h"

#include <bccvol/eval/error_stats.h>
#include <bccvol/functions/function.h>
#include <bccvol/gl/context.h>
#include <bccvol/gl/context_platform.h>
#include <bccvol/gl/eval_gl.h>
#include <bccvol/gl/point_evaluator.h>
#include <bccvol/gl/shader_library.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include "cli_helpers.h"
#include "gl_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace bcc;
using namespace bcc::test;

namespace {

const GlBackend kBackends[] = {GlBackend::Egl, GlBackend::OSMesa};

// Every variant a kernel has: both forms with NN fetches, and LIN (pp-form) where Table 1
// has it.
std::vector<KernelVariant> variants(const Kernel& k) {
    std::vector<KernelVariant> v = {{k, Form::PP, Fetch::NN}, {k, Form::B, Fetch::NN}};
    if (k.fetch_lin > 0) v.push_back({k, Form::PP, Fetch::LIN});
    return v;
}

// Points in lattice coordinates over the stored data and 2 units beyond on every side, so
// that the clamp-to-edge of every layout is exercised; float, as the GLSL sees them.
std::vector<std::array<float, 3>> random_lattice_points(const LatticeSpec& s, int n, unsigned seed) {
    std::mt19937 rng(seed);
    const Vec3 top = s.to_lattice(s.box.hi);
    const double margin = 2.0 + (s.kind == LatticeKind::BCC ? 2 : 1) * s.pad;
    std::vector<std::array<float, 3>> pts(static_cast<std::size_t>(n));
    for (auto& p : pts)
        for (int a = 0; a < 3; ++a) p[a] = float(std::uniform_real_distribution<double>(-margin, top[a] + margin)(rng));
    return pts;
}

std::vector<double> cpu_values(const Volume& v, const KernelVariant& kv, const std::vector<std::array<float, 3>>& pts) {
    const EvalFn fn = evaluator(kv.kernel, kv.form);
    const CosetView cs[2] = {v.view(0), v.view(v.spec.coset_count() - 1)};
    std::vector<double> out;
    for (const auto& p : pts) out.push_back(fn(cs, {p[0], p[1], p[2]}));
    return out;
}

// max |a - b| over the points, relative to the range of the reference values b.
double relative_max_difference(const std::vector<float>& a, const std::vector<double>& b) {
    const auto [lo, hi] = std::minmax_element(b.begin(), b.end());
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(double(a[i]) - b[i]));
    return d / (*hi - *lo);
}

Volume test_volume(const Kernel& k, int pad, unsigned seed) {
    return k.lattice == LatticeKind::CC ? random_volume(LatticeKind::CC, "14", pad, seed)
                                        : random_volume(LatticeKind::BCC, "7x7x14", pad, seed);
}

// The embedded shaders written to a folder, with line `line` (1-based) of `file` replaced.
void write_library(const std::string& dir, const std::string& file, int line, const std::string& text) {
    const ShaderLibrary embedded;
    for (const std::string& name : ShaderLibrary::embedded_names()) {
        std::istringstream in(embedded.text(name));
        std::ofstream out(dir + "/" + name);
        int n = 0;
        for (std::string l; std::getline(in, l);) out << (name == file && ++n == line ? text : l) << "\n";
    }
}

// Relative 1e-5 of the value range: the GLSL runs in float. Mesa's software renderers blend
// LIN fetches in float too; GPU texture units blend with 8-bit fractions (CUDA C
// Programming Guide, "Linear Filtering"), so LIN on hardware is held to 2^-8 instead.
double tolerance(const GlInfo& info, const KernelVariant& kv) {
    const bool software = info.renderer.find("llvmpipe") != std::string::npos ||
                          info.renderer.find("softpipe") != std::string::npos;
    return kv.fetch == Fetch::LIN && !software ? 1.0 / 256 : 1e-5;
}

}  // namespace

TEST_CASE("gl: each backend gives a GL 3.3+ core context and says how it got it", "[gl]") {
    for (GlBackend b : kBackends)
        with_context(b, [&](const GlInfo& info) {
            CHECK(info.major * 10 + info.minor >= 33);
            CHECK(!info.renderer.empty());
            CHECK(!info.version.empty());
            CHECK(info.path.rfind(b == GlBackend::Egl ? "egl-" : "osmesa", 0) == 0);
        });
    std::string log;
    try {
        const GlContext c = create_context(GlBackend::Auto, -1, &log);
        CHECK(log.find(": ok") != std::string::npos);
    } catch (const Error& e) {
        // No context at all: the message names every way tried.
        CHECK_THAT(e.what(), Catch::Contains("egl-device") && Catch::Contains("osmesa"));
        WARN("no GL context here: " << e.what());
    }
}

TEST_CASE("gl: each way of making a context works here or says why not", "[gl]") {
    struct Way {
        const char* path;
        std::unique_ptr<GlContext::Platform> (*open)(std::vector<std::string>&);
    };
    const Way ways[] = {{"egl-device", [](std::vector<std::string>& l) { return open_egl_device(-1, l); }},
                        {"egl-surfaceless", open_egl_surfaceless},
                        {"osmesa", open_osmesa}};
    for (const Way& w : ways) {
        INFO(w.path);
        std::vector<std::string> log;
        std::unique_ptr<GlContext::Platform> p = w.open(log);
        REQUIRE(!log.empty());
        CHECK(log.back().rfind(w.path, 0) == 0);
        if (!p) {
            WARN("no " << w.path << " context here: " << log.back());
            continue;
        }
        CHECK_THAT(log.back(), Catch::EndsWith(": ok"));
        const GlContext c(std::move(p));
        CHECK(c.info().path.rfind(w.path, 0) == 0);
        CHECK(c.info().major * 10 + c.info().minor >= 33);
    }
}

TEST_CASE("gl: backend and fetch names, and variants that do not exist are usage errors", "[gl]") {
    CHECK(parse_gl_backend("osmesa") == GlBackend::OSMesa);
    CHECK_THROWS_WITH(parse_gl_backend("glx"), Catch::Contains("expected auto, egl or osmesa"));
    CHECK(parse_fetch("lin") == Fetch::LIN);
    CHECK_THROWS_WITH(parse_fetch("cubic"), Catch::Contains("expected nn or lin"));
    CHECK_THROWS_WITH(check_variant({find_kernel("bcc-nearest"), Form::PP, Fetch::LIN}), Catch::Contains("n.a."));
    CHECK_THROWS_AS(check_variant({find_kernel("cc-tricubic"), Form::B, Fetch::LIN}), UsageError);
    CHECK_NOTHROW(check_variant({find_kernel("bcc-tricubic"), Form::PP, Fetch::LIN}));
    CHECK(texture_layout(find_kernel("cc-tricubic"), Fetch::LIN) == TextureLayout::Cc);
    CHECK(texture_layout(find_kernel("bcc-tricubic"), Fetch::NN) == TextureLayout::BccCosets);
    CHECK(texture_layout(find_kernel("bcc-tricubic"), Fetch::LIN) == TextureLayout::BccCosets);
    // The box splines read the paper's interleaved texture with NN fetches, the coset
    // textures with LIN fetches.
    CHECK(texture_layout(find_kernel("bcc-quintic"), Fetch::NN) == TextureLayout::BccInterleaved);
    CHECK(texture_layout(find_kernel("bcc-quintic"), Fetch::LIN) == TextureLayout::BccCosets);
    CHECK(texture_layout(find_kernel("bcc-nearest"), Fetch::NN) == TextureLayout::BccInterleaved);
}

TEST_CASE("gl: every kernel file is embedded and named as the registry says", "[gl]") {
    const std::vector<std::string> names = ShaderLibrary::embedded_names();
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        CHECK(std::count(names.begin(), names.end(), kernel_shader_file(k)) == 1);
        CHECK(ShaderLibrary().text(kernel_shader_file(k)).find("float " + std::string(k.glsl) + "(vec3 p)") !=
              std::string::npos);
    }
    CHECK_THROWS_WITH(ShaderLibrary().text("nope.glsl"), Catch::Contains("nope.glsl"));
    CHECK_THROWS_WITH(ShaderLibrary("/nonexistent").text("bcc_linear.glsl"),
                      Catch::Contains("/nonexistent/bcc_linear.glsl"));
}

TEST_CASE("gl: compiler messages are mapped to file and line in Mesa, NVIDIA and AMD forms", "[gl]") {
    ShaderSource s;
    s.files = {"(preamble)", "shaders/a.glsl", "shaders/b.glsl"};
    CHECK(map_shader_log(s, "2:17(5): error: syntax error") == "shaders/b.glsl:17: error: syntax error");
    CHECK(map_shader_log(s, "1(4) : error C0000: syntax error") == "shaders/a.glsl:4: error C0000: syntax error");
    CHECK(map_shader_log(s, "ERROR: 2:9: 'x' : undeclared") == "shaders/b.glsl:9: ERROR: 'x' : undeclared");
    CHECK(map_shader_log(s, "warning: something else") == "warning: something else");
}

// At 1e4 random points, against the CPU at the same float coordinates (tolerance above).
TEST_CASE("gl: GLSL equals the CPU double evaluator for every kernel and variant", "[gl]") {
    const ShaderLibrary lib;
    // One section per backend and, in it, per kernel (the kernels' sections under one
    // parent for both backends would be one section, run on the first backend only).
    for (GlBackend b : kBackends) DYNAMIC_SECTION("--gl " << to_string(b))
        with_context(b, [&](const GlInfo& info) {
            for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name)
                for (int pad : {0, 2}) {
                    const Volume v = test_volume(k, pad, 11 + pad);
                    const auto pts = random_lattice_points(v.spec, 10000, 5 + pad);
                    std::vector<float> pp;
                    for (const KernelVariant& kv : variants(k)) {
                        INFO(to_string(kv) << ", pad " << pad);
                        GlPointEvaluator gl(v, kv, lib);
                        const std::vector<float> got = gl(pts);
                        CHECK(relative_max_difference(got, cpu_values(v, kv, pts)) < tolerance(info, kv));
                        if (kv.form == Form::PP && kv.fetch == Fetch::NN) pp = got;
                        // pp-form and B-form of the GLSL agree with each other too.
                        if (kv.form == Form::B)
                            CHECK(relative_max_difference(got, std::vector<double>(pp.begin(), pp.end())) < 1e-5);
                    }
                }
        });
}

TEST_CASE("gl: eval_gl gives eval_cpu's statistics", "[gl]") {
    const Function& ml = find_function("ml");
    const Volume v = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "16x16x32", Box{}, 2));
    EvalOptions o;
    o.samples = 50000;
    const EvalResult cpu = eval_cpu(v, find_kernel("bcc-quintic"), ml, o);
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        const EvalResult gl = eval_gl(v, find_kernel("bcc-quintic"), ml, o, Fetch::NN, ShaderLibrary());
        CHECK(gl.samples == cpu.samples);
        CHECK(gl.l1_mean == Approx(cpu.l1_mean).epsilon(1e-4));
        CHECK(gl.l2_std == Approx(cpu.l2_std).epsilon(1e-4));
        CHECK(gl.max_error == Approx(cpu.max_error).epsilon(1e-4));
        CHECK(gl.evals_per_second > 0);
        CHECK_THROWS_WITH(eval_gl(v, find_kernel("cc-trilinear"), ml, o, Fetch::NN, ShaderLibrary()),
                          Catch::Contains("expects a cc lattice"));
    });
}

TEST_CASE("gl: shader compile errors name the file and the line", "[gl]") {
    const Volume v = test_volume(find_kernel("bcc-linear"), 0, 1);
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        TempDir t;
        // In the kernel's own file, and in a file it includes.
        for (const char* file : {"bcc_linear.glsl", "box_spline.glsl"}) {
            INFO(file);
            const int line = 9;
            write_library(t.path, file, line, "this is not glsl;");
            const std::string where = t.path + "/" + file + ":" + std::to_string(line) + ":";
            CHECK_THROWS_WITH(GlPointEvaluator(v, {find_kernel("bcc-linear"), Form::PP, Fetch::NN}, ShaderLibrary(t.path)),
                              Catch::Contains(where) && Catch::Contains("compile error"));
        }
    });
}

TEST_CASE("gl: bccvol eval --backend gl and bccvol info --gl", "[gl][cli]") {
    TempDir t;
    // stdout and stderr together, and the exit code.
    auto bccvol = [&](const std::string& args, std::string& out) {
        const std::string cmd = std::string(BCCVOL_BINARY) + " " + args + " 2>&1 </dev/null";
        FILE* p = popen(cmd.c_str(), "r");
        REQUIRE(p);
        out.clear();
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        const int st = pclose(p);
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    };
    std::string out;
    const std::string vol = t.path + "/b.vdb";
    REQUIRE(bccvol("resample --function ml --lattice bcc --size 8x8x16 --pad 2 -o " + vol + " -q", out) == 0);
    // Usage errors come before any context is made.
    CHECK(bccvol("eval " + vol + " --function ml --kernel bcc-nearest --backend gl --fetch lin", out) == 2);
    CHECK_THAT(out, Catch::Contains("n.a."));
    CHECK(bccvol("eval " + vol + " --function ml --kernel bcc-linear --fetch lin", out) == 2);
    CHECK_THAT(out, Catch::Contains("expected --backend gl"));
    CHECK(bccvol("eval " + vol + " --function ml --kernel bcc-linear --backend gl --gl glx", out) == 2);
    CHECK(bccvol("info", out) == 2);
    CHECK_THAT(out, Catch::Contains("expected either a volume file or --gl"));
    with_context(GlBackend::Auto, [&](const GlInfo& info) {
        CHECK(bccvol("info --gl", out) == 0);
        CHECK_THAT(out, Catch::Contains(info.renderer) && Catch::Contains("path") && Catch::Contains(": ok"));
        CHECK(bccvol("info --gl=osmesa --json", out) == 0);
        CHECK_THAT(out, Catch::Contains("\"gl_path\": \"osmesa\""));
        for (const char* fetch : {"nn", "lin"}) {
            CHECK(bccvol("eval " + vol + " --function ml --kernel bcc-tricubic --backend gl --fetch " + fetch + " --json --force", out) ==
                  0);
            CHECK_THAT(out, Catch::Contains(std::string("\"fetch\": \"") + fetch + "\""));
            // A box spline too: LIN on the coset textures, NN on the interleaved one.
            CHECK(bccvol("eval " + vol + " --function ml --kernel bcc-linear --backend gl --fetch " + fetch + " --json --force", out) ==
                  0);
            CHECK_THAT(out, Catch::Contains("\"backend\": \"gl\"") && Catch::Contains("\"l1_mean\"") &&
                                Catch::Contains(std::string("\"fetch\": \"") + fetch + "\"") &&
                                Catch::Contains("\"gl_path\""));
        }
    });
}
