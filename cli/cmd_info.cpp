// bccvol info FILE [--json]: lattice, sizes, world box, value range, coefficients, provenance.
// bccvol info --gl[=auto|egl|osmesa]: the OpenGL context bccvol gets and how it got it.
#include "commands.h"
#include "gl_options.h"
#include "report.h"

#include <bccvol/io/format.h>
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/lattice/value_range.h>
#include <bccvol/util/echo.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

namespace bcc::cli {

namespace {

struct InfoArgs {
    std::string input;
    GlArgs gl;
    bool json = false;
};

Report gl_report(const InfoArgs& a) {
    std::string log;
    const GlContext c = open_gl(a.gl, &log);
    const GlInfo& g = c.info();
    Report r;
    r.add("gl_vendor", g.vendor).add("gl_renderer", g.renderer).add("gl_version", g.version);
    r.add("glsl_version", g.glsl).add("gl_path", g.path).add("gl_tried", log).text("gl", a.gl.backend);
    r.line("OpenGL (--gl {gl})");
    r.line("  vendor        {gl_vendor}");
    r.line("  renderer      {gl_renderer}");
    r.line("  version       {gl_version} (GLSL {glsl_version})");
    r.line("  path          {gl_path}");
    r.literal("  tried");
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) r.literal("    " + line);
    return r;
}

// The world frame: box coordinates -> the source's scanner space, with its provenance.
void frame_lines(Report& r, const WorldFrame& f) {
    r.add("frame", f.affine_string()).add("frame_identity", f.is_identity()).add("frame_oblique", f.oblique());
    r.add("frame_space", f.space).add("nifti_sform_code", f.sform_code).add("nifti_qform_code", f.qform_code);
    std::string prov = f.space.empty() ? "no space named" : "space " + f.space;
    if (f.sform_code || f.qform_code)
        prov += printf_string(", NIfTI sform_code %d qform_code %d", f.sform_code, f.qform_code);
    if (f.is_identity()) {
        r.literal("  world frame   identity: scanner = box (" + prov + ")");
        return;
    }
    r.literal(std::string("  world frame   scanner = M box + t") + (f.oblique() ? ", oblique" : "") + " (" + prov + ")");
    for (int i = 0; i < 3; ++i)
        r.literal(printf_string("                [%12.9g %12.9g %12.9g] + %.9g", f.matrix[i][0], f.matrix[i][1],
                                f.matrix[i][2], f.offset[i]));
}

Report volume_report(const std::string& file, const Volume& v) {
    const LatticeSpec& s = v.spec;
    const auto [inside, all] = value_range(v);
    const Vec3 h = s.step();
    const auto d = s.coset_dims(), sd = s.stored_dims();
    Report r;
    r.add("file", file).add("lattice", to_string(s.kind)).add("size", s.size_string());
    r.add("samples", (unsigned long long)s.sample_count()).add("stored", (unsigned long long)s.stored_count());
    r.add("pad", s.pad).add("box", s.box.to_string());
    r.add("step_x", h[0]).add("step_y", h[1]).add("step_z", h[2]);
    r.add("min", inside.lo).add("max", inside.hi).add("min_with_pad", all.lo).add("max_with_pad", all.hi);
    r.add("nonfinite", (unsigned long long)all.nonfinite).add("coefficients", v.holds.name());
    // The file's keys after bccvol's own fields, never over them (issue 17: a file's `lattice`
    // or `min` came after ours in the JSON, and a JSON reader took the file's).
    static const std::set<std::string> own{"file", "lattice", "size", "samples", "stored", "pad", "box", "step_x",
                                           "step_y", "step_z", "min", "max", "min_with_pad", "max_with_pad",
                                           "nonfinite", "coefficients"};
    // What the volume holds as the keys a file stores it under (docs/formats.md), so the JSON
    // says what the file says.
    std::map<std::string, std::string> keys = v.meta;
    put_holds_keys(v.holds, keys);
    for (const auto& [key, val] : keys)
        if (!own.count(key)) r.add(key, val);
    // Text lines quote metadata escaped: a newline in a file's value cannot forge a line.
    for (const char* key : {"source", "command", "version"}) {
        auto it = v.meta.find(std::string("bccvol:") + key);
        r.text(std::string("text_") + key, it == v.meta.end() ? std::string("(none)") : echo(it->second, 2000));
    }
    r.line("{file}");
    r.line("  lattice       {lattice} {size} ({samples} samples)");
    if (s.kind == LatticeKind::BCC)
        r.literal(printf_string("  cosets        2 x %dx%dx%d (primary at box.lo, secondary one doubled step further)",
                                d[0], d[1], d[2]));
    r.literal(printf_string("  stored        %d cosets of %dx%dx%d (pad %d), %llu samples", s.coset_count(), sd[0],
                            sd[1], sd[2], s.pad, (unsigned long long)s.stored_count()));
    r.literal(printf_string("  world box     [%g, %g] x [%g, %g] x [%g, %g]", s.box.lo[0], s.box.hi[0], s.box.lo[1],
                            s.box.hi[1], s.box.lo[2], s.box.hi[2]));
    r.line(std::string("  step          {step_x:%.9g} {step_y:%.9g} {step_z:%.9g}") +
           (s.kind == LatticeKind::BCC ? " (doubled grid)" : ""));
    frame_lines(r, v.frame);
    r.line("  value range   [{min:%.9g}, {max:%.9g}] inside, [{min_with_pad:%.9g}, {max_with_pad:%.9g}] with pad");
    if (all.nonfinite) r.line("  non-finite    {nonfinite} samples");
    // fft | quasi:<filter>, and the FFT's precision: "(fft, single precision)" (docs/DESIGN.md §files)
    const auto method = keys.find("bccvol:prefilter_method");
    const auto precision = keys.find("bccvol:prefilter_precision");
    if (method == keys.end()) r.line("  coefficients  {coefficients}");
    else
        r.text("text_method", echo(method->second, 200) +
                                  (precision == keys.end() ? "" : ", " + echo(precision->second, 200) + " precision"))
            .line("  coefficients  {coefficients} ({text_method})");
    r.line("  source        {text_source}");
    // How resample made the samples from a volume (absent for functions and older files).
    for (const char* key : {"filter", "reconstruction"}) {
        auto it = v.meta.find(std::string("bccvol:") + key);
        if (it != v.meta.end()) r.literal(printf_string("  %-13s %s", key, echo(it->second, 2000).c_str()));
    }
    r.line("  command       {text_command}");
    r.line("  version       {text_version}");
    return r;
}

void run(const InfoArgs& a) {
    if (a.gl.backend.empty() == a.input.empty()) throw UsageError("info: expected either a volume file or --gl");
    print(a.gl.backend.empty() ? volume_report(a.input, read_volume(a.input)) : gl_report(a), a.json);
}

}  // namespace

void add_info(CLI::App& app) {
    auto a = std::make_shared<InfoArgs>();
    auto* s = app.add_subcommand("info", "describe a volume file: lattice, sizes, box, value range, provenance");
    s->add_option("input", a->input, "volume (" + readable_formats(false) + ")");
    add_gl_options(*s, a->gl, GlUse::Query);
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
