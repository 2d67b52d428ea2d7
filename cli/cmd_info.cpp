// bccvol info FILE [--json]: lattice, sizes, world box, value range, coefficients, provenance.
// bccvol info --gl[=auto|egl|osmesa]: the OpenGL context bccvol gets and how it got it.
#include "commands.h"
#include <util/json.h>

#include <gl/context.h>
#include <io/volume_file.h>
#include <util/error.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

namespace bcc::cli {

namespace {

struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    unsigned long long nonfinite = 0;
    void add(float v) {
        if (!std::isfinite(v)) {
            ++nonfinite;
            return;
        }
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
    }
};

struct InfoArgs {
    std::string input, gl;
    int gl_device = -1;
    bool json = false;
};

void print_gl(const InfoArgs& a) {
    std::string log;
    const GlContext c = create_context(parse_gl_backend(a.gl), a.gl_device, &log);
    const GlInfo& g = c.info();
    if (a.json) {
        JsonObject o;
        o.add("gl_vendor", g.vendor).add("gl_renderer", g.renderer).add("gl_version", g.version);
        o.add("glsl_version", g.glsl).add("gl_path", g.path).add("gl_tried", log);
        std::printf("%s\n", o.str().c_str());
        return;
    }
    std::printf("OpenGL (--gl %s)\n", a.gl.c_str());
    std::printf("  vendor        %s\n", g.vendor.c_str());
    std::printf("  renderer      %s\n", g.renderer.c_str());
    std::printf("  version       %s (GLSL %s)\n", g.version.c_str(), g.glsl.c_str());
    std::printf("  path          %s\n", g.path.c_str());
    std::printf("  tried\n");
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) std::printf("    %s\n", line.c_str());
}

void run(const InfoArgs& a) {
    if (a.gl.empty() == a.input.empty()) throw UsageError("info: expected either a volume file or --gl");
    if (!a.gl.empty()) return print_gl(a);
    const Volume v = read_volume(a.input);
    const LatticeSpec& s = v.spec;
    Range inside, all;
    const auto d = s.coset_dims();
    for (int c = 0; c < s.coset_count(); ++c)
        for (int k = -s.pad; k < d[2] + s.pad; ++k)
            for (int j = -s.pad; j < d[1] + s.pad; ++j)
                for (int i = -s.pad; i < d[0] + s.pad; ++i) {
                    const float x = v.at(c, i, j, k);
                    all.add(x);
                    if (i >= 0 && j >= 0 && k >= 0 && i < d[0] && j < d[1] && k < d[2]) inside.add(x);
                }
    auto meta = [&](const char* key) {
        auto it = v.meta.find(key);
        return it == v.meta.end() ? std::string("(none)") : it->second;
    };
    const Vec3 h = s.step();
    const auto sd = s.stored_dims();
    if (a.json) {
        JsonObject o;
        o.add("file", a.input).add("lattice", to_string(s.kind)).add("size", s.size_string());
        o.add("samples", (unsigned long long)s.sample_count()).add("stored", (unsigned long long)s.stored_count());
        o.add("pad", s.pad).add("box", s.box.to_string());
        o.add("step_x", h[0]).add("step_y", h[1]).add("step_z", h[2]);
        o.add("min", inside.lo).add("max", inside.hi).add("min_with_pad", all.lo).add("max_with_pad", all.hi);
        o.add("nonfinite", all.nonfinite).add("coefficients", v.coefficients());
        for (const auto& [key, val] : v.meta) o.add(key, val);
        std::printf("%s\n", o.str().c_str());
        return;
    }
    std::printf("%s\n", a.input.c_str());
    std::printf("  lattice       %s %s (%llu samples)\n", to_string(s.kind), s.size_string().c_str(),
                (unsigned long long)s.sample_count());
    if (s.kind == LatticeKind::BCC)
        std::printf("  cosets        2 x %dx%dx%d (primary at box.lo, secondary one doubled step further)\n", d[0],
                    d[1], d[2]);
    std::printf("  stored        %d cosets of %dx%dx%d (pad %d), %llu samples\n", s.coset_count(), sd[0], sd[1],
                sd[2], s.pad, (unsigned long long)s.stored_count());
    std::printf("  world box     [%g, %g] x [%g, %g] x [%g, %g]\n", s.box.lo[0], s.box.hi[0], s.box.lo[1],
                s.box.hi[1], s.box.lo[2], s.box.hi[2]);
    std::printf("  step          %.9g %.9g %.9g%s\n", h[0], h[1], h[2], s.kind == LatticeKind::BCC ? " (doubled grid)" : "");
    std::printf("  value range   [%.9g, %.9g] inside, [%.9g, %.9g] with pad\n", inside.lo, inside.hi, all.lo, all.hi);
    if (all.nonfinite) std::printf("  non-finite    %llu samples\n", all.nonfinite);
    std::printf("  coefficients  %s\n", v.coefficients().c_str());
    std::printf("  source        %s\n", meta("bccvol:source").c_str());
    std::printf("  command       %s\n", meta("bccvol:command").c_str());
    std::printf("  version       %s\n", meta("bccvol:version").c_str());
}

}  // namespace

void add_info(CLI::App& app) {
    auto a = std::make_shared<InfoArgs>();
    auto* s = app.add_subcommand("info", "describe a volume file: lattice, sizes, box, value range, provenance");
    s->add_option("input", a->input, "volume (.vdb, .nrrd, .nhdr)");
    s->add_flag("--gl{auto}", a->gl, "the OpenGL context: vendor, renderer, version, path (--gl=egl, --gl=osmesa)");
    s->add_option("--gl-device", a->gl_device, "with --gl: EGL device index (-1: hardware first)");
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
