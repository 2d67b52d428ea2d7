// bccvol render VOL --kernel K [--form pp|b] [--fetch nn|lin] [--iso V | --tf FILE]
//   [--azimuth A --elevation E --distance D | --lookat E,T[,U]] [--fov F] [--step S]
//   [--gradient-step G] [--size WxH] [--background r,g,b] [--color r,g,b]
//   [--function F [--angle-error OUT.png|exr]] [--bench N] [--count-fetches] [--no-skip] [--json]
//   [--gl auto|egl|osmesa] [--gl-device N] [--shader-dir D] [--force] [--allow-nonfinite] [--quiet]
//   -o OUT.png|exr
#include "commands.h"
#include "gl_options.h"
#include "numeric_options.h"
#include "open_volume.h"
#include "report.h"

#include <bccvol/io/atomic_file.h>
#include <bccvol/io/format.h>
#include <bccvol/io/image_file.h>
#include <bccvol/lattice/value_range.h>
#include <bccvol/render/angle_error.h>
#include <bccvol/render/ray_caster_gl.h>
#include <bccvol/util/error.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

namespace bcc::cli {

namespace {

struct RenderArgs {
    VolumeInput input{VolumeUse::Reconstruct};
    std::string kernel, form = "pp", fetch = "nn", tf, lookat, size = "512x512";
    std::string background = "0,0,0", color = "0.9,0.8,0.6", function, angle_error, output;
    GlArgs gl;
    double iso = 0, azimuth = kDefaultOrbit.azimuth, elevation = kDefaultOrbit.elevation, distance = 0,
           fov = kDefaultOrbit.fov, step = 0.5, gradient_step = 0.1;
    int bench = 0;
    bool count_fetches = false, json = false, quiet = false, no_skip = false;
    // Which of the options with a default were given.
    const CLI::Option *iso_opt = nullptr, *orbit_opts[3] = {nullptr, nullptr, nullptr};
};

// --distance beyond this many framing distances (the box filling the view) is refused.
constexpr double kMaxDistanceInFramings = 1e4;

ImageKind image_format(const std::string& path, const char* option) { return check_image_name(path, option); }

void write_image(const Image& img, ImageKind f, const std::string& path) {
    if (f == ImageKind::Exr) return write_exr(img, path);
    Image rgb(img.width, img.height);  // the PNG is the image over the background: no alpha
    for (const char* c : {"R", "G", "B"}) rgb.channel(c) = img.channel(c);
    write_png_rgb(rgb, path);
}

Vec3 parse_rgb(const std::string& s, const char* option) {
    std::string t = s;
    for (char& c : t)
        if (c == ',') c = ' ';
    std::istringstream in(t);
    Vec3 v;
    std::string rest;
    if (!(in >> v[0] >> v[1] >> v[2]) || (in >> rest) || !(v[0] >= 0 && v[1] >= 0 && v[2] >= 0) ||
        !std::isfinite(v[0] + v[1] + v[2]))
        throw UsageError(std::string(option) + ": expected 'r,g,b' (linear, >= 0), given '" + s + "'");
    return v;
}

// Everything but the camera, which needs the volume's box.
Scene parse_scene(const RenderArgs& a) {
    Scene s;
    // The GL limits (GL_MAX_VIEWPORT_DIMS) are checked once there is a context; this bound
    // is above every driver's and keeps W x H in range of the int arithmetic that follows.
    std::tie(s.width, s.height) = parse_image_size(a.size, "--size", kMaxImageSide);
    s.step = a.step;
    s.gradient_step = a.gradient_step;
    s.background = parse_rgb(a.background, "--background");
    s.color = parse_rgb(a.color, "--color");
    s.skip = !a.no_skip;
    return s;
}

// The orbit circles the box's centre, by default at the distance where the box fills the view.
Camera place_camera(const RenderArgs& a, const Box& box) {
    if (!a.lookat.empty()) return parse_lookat(a.lookat, a.fov);
    const double d = a.orbit_opts[2]->count() ? a.distance : framing_distance(box, a.fov);
    // The shader marches in float from the eye: far beyond the box the rays' positions
    // would carry no digits of the box.
    const double far = kMaxDistanceInFramings * framing_distance(box, a.fov);
    if (d > far)
        throw UsageError("--distance: expected at most " + number_text(far) + " (" + number_text(kMaxDistanceInFramings) +
                         " times the framing distance of this box), given " + number_text(d));
    return orbit_camera(a.azimuth, a.elevation, d, a.fov, box_center(box));
}

void check_options(const RenderArgs& a) {
    if (a.output.empty() && a.bench == 0 && !a.count_fetches)
        throw UsageError("render: expected -o OUT.png|exr (it may be left out with --bench or --count-fetches)");
    if (!a.tf.empty() && a.iso_opt->count()) throw UsageError("expected either --iso or --tf, given both");
    if (!a.tf.empty() && !a.function.empty())
        throw UsageError("--function compares iso-surface normals: expected --iso (or none) with it, not --tf");
    if (!a.angle_error.empty() && a.function.empty())
        throw UsageError("--angle-error: expected --function F, the analytic truth");
    bool orbit_given = false;
    for (const CLI::Option* o : a.orbit_opts) orbit_given = orbit_given || o->count() > 0;
    if (!a.lookat.empty() && orbit_given)
        throw UsageError("--lookat places the camera itself: expected no --azimuth, --elevation or --distance with it");
}

// The iso-value (default: mid-range of the data), which needs the volume; a transfer
// function (read before the volume, so that a bad one fails first) needs nothing more.
void set_surface(const RenderArgs& a, const Volume& v, Scene& s) {
    if (s.transfer) return;
    // Every stored value, padding included: every kernel here has non-negative weights that sum
    // to one (tests/test_brick_grid.cpp checks it over the registry), so a reconstruction never
    // leaves this range and an iso-value outside it has no surface.
    const ValueRange range = value_range(v).with_pad;
    s.iso = a.iso_opt->count() ? a.iso : 0.5 * (range.lo + range.hi);
    if (!(s.iso > range.lo && s.iso < range.hi))
        std::fprintf(stderr, "bccvol: warning: iso %g is outside the data range (%g, %g) of '%s': no surface, the image is background\n",
                     s.iso, range.lo, range.hi, a.input.path.c_str());
}

struct Rendered {
    Image img;  // colour, plus the geometry channels for an EXR or the angle error
    std::size_t hits = 0;
    double first_frame = 0, frame = 0;  // seconds; frame: the --bench median
    std::optional<AngleStats> angles;
    std::optional<FetchCount> count;
    SkipStats skip;
};

Rendered render(const RenderArgs& a, GlRayCaster& caster, const Scene& s, const Function* f, bool exr) {
    Rendered r;
    const auto t0 = std::chrono::steady_clock::now();
    r.img = caster.colour();
    r.first_frame = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (float alpha : r.img.channel("A")) r.hits += alpha > 0;
    if (!s.transfer && (exr || f)) {
        Image g = caster.geometry();
        if (f) r.angles = add_angle_error(g, s.camera, *f);
        for (auto& [name, c] : g.channels) r.img.channels[name] = std::move(c);
    }
    if (a.bench) r.frame = caster.median_frame_seconds(a.bench);
    if (a.count_fetches) r.count = caster.count_fetches();
    r.skip = caster.skip_stats();
    return r;
}

void write_angle_error(const Image& img, ImageKind f, const std::string& path) {
    if (f == ImageKind::Png) return write_png_gray(img, "angle", 0.0f, 30.0f, path);  // the paper's scale: 0 black, >= 30 white
    Image e(img.width, img.height);
    e.channel("angle") = img.channel("angle");
    write_exr(e, path);
}

Report render_report(const RenderArgs& a, const Volume& v, const KernelVariant& kv, const Scene& s, const Function* f,
                     const Rendered& r, const GlInfo& gl) {
    Report o;
    o.add("kernel", kv.kernel.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    o.add("pad", v.spec.pad).add("coefficients", v.holds.name()).add("form", to_string(kv.form));
    o.add("fetch", to_string(kv.fetch)).add("variant", to_string(kv)).add("width", s.width).add("height", s.height);
    s.transfer ? o.add("tf", a.tf) : o.add("iso", s.iso);
    o.add("step", s.step).add("step_world", world_step(v.spec, s.step)).add("gradient_step", s.gradient_step);
    o.add("hits", (unsigned long long)r.hits).add("first_frame_seconds", r.first_frame);
    o.add("fetches_per_sample", kv.fetch == Fetch::LIN ? kv.kernel.fetch_lin : kv.kernel.fetch_nn);
    o.add("gl_renderer", gl.renderer).add("gl_path", gl.path).text("pixels", s.width * s.height);
    o.line("{variant} on {lattice} {size} (pad {pad}, {coefficients}), {width}x{height}, step {step} voxels "
           "({step_world:%.5g} world), " + std::string(s.transfer ? "transfer function {tf}" : "iso {iso}, gradient step {gradient_step}"));
    o.line("  {gl_renderer} via {gl_path}");
    o.line("  {hits} of {pixels} pixels hit, first frame {first_frame_seconds:%.3f} s (shader compile included)");
    o.add("skip", r.skip.on);
    if (r.skip.on) {
        o.add("skip_brick_voxels", r.skip.brick_voxels).add("skip_bricks", (unsigned long long)r.skip.bricks);
        o.add("skip_bricks_skippable", (unsigned long long)r.skip.skippable).add("skip_build_seconds", r.skip.build_seconds);
        o.line("  empty-space skipping: {skip_bricks_skippable} of {skip_bricks} bricks ({skip_brick_voxels}^3 voxels) "
               "skippable, built in {skip_build_seconds:%.3f} s");
    } else {
        o.line("  empty-space skipping off (--no-skip)");
    }
    if (!a.output.empty()) o.add("output", a.output);
    if (a.bench) o.add("frames", a.bench).add("ms_per_frame", 1e3 * r.frame).add("fps", 1 / r.frame);
    if (r.angles) {
        o.add("function", f->name).add("angle_hits", (unsigned long long)r.angles->hits);
        o.add("angle_mean", r.angles->mean).add("angle_median", r.angles->median).add("angle_p95", r.angles->p95);
        o.add("angle_max", r.angles->max);
        o.line("  angle error vs {function} over {angle_hits} hit pixels: mean {angle_mean:%.3f}, median "
               "{angle_median:%.3f}, 95th percentile {angle_p95:%.3f}, max {angle_max:%.3f} degrees");
    }
    if (a.bench)
        o.line("  bench: {frames} frames, median {ms_per_frame:%.2f} ms/frame, {fps:%.3g} fps; {fetches_per_sample} "
               "fetches per sample (Table 1)");
    if (r.count) {
        o.add("fetches_measured_min", r.count->min).add("fetches_measured_max", r.count->max);
        o.add("reconstructions", r.count->reconstructions).add("count_pixels", (unsigned long long)r.count->pixels);
        o.line("  fetches per reconstruction, measured in the shader: {fetches_measured_min} to {fetches_measured_max} "
               "over {count_pixels} pixels (registry {fetches_per_sample})");
    }
    if (!a.output.empty()) o.line("  wrote {output}");
    if (!a.angle_error.empty()) o.text("angle_error", a.angle_error).line("  wrote {angle_error}");
    return o;
}

void run(const RenderArgs& a) {
    check_options(a);
    const Kernel& k = find_kernel(a.kernel);
    const KernelVariant kv{k, parse_form(a.form), parse_fetch(a.fetch)};
    check_variant(kv);
    parse_gl_backend(a.gl.backend);
    Scene s = parse_scene(a);
    const Function* f = a.function.empty() ? nullptr : &find_function(a.function);
    std::optional<ImageKind> format, angle_format;
    if (!a.output.empty()) format = image_format(a.output, "-o");
    if (!a.angle_error.empty()) angle_format = image_format(a.angle_error, "--angle-error");
    // Fail before the work, not after.
    if (format) check_writable(a.output);
    if (angle_format) check_writable(a.angle_error);
    check_distinct_outputs({{"-o", a.output}, {"--angle-error", a.angle_error}});
    if (!a.lookat.empty()) parse_lookat(a.lookat, a.fov);
    if (!a.tf.empty()) s.transfer = read_transfer_function(a.tf);

    const Volume v = open_volume(a.input, k);
    check_step(v.spec, s.step);
    s.camera = place_camera(a, v.spec.box);
    set_surface(a, v, s);
    const GlContext context = open_gl(a.gl);
    GlRayCaster caster(v, kv, s, shader_library(a.gl));
    const Rendered r = render(a, caster, s, f, format == ImageKind::Exr);
    if (format) write_image(r.img, *format, a.output);
    if (angle_format) write_angle_error(r.img, *angle_format, a.angle_error);
    if (a.json || !a.quiet) print(render_report(a, v, kv, s, f, r, context.info()), a.json);
}

}  // namespace

void add_render(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    auto* s = app.add_subcommand("render", "headless GLSL ray casting of an iso-surface or a transfer function");
    add_volume_input(*s, a->input, "volume", true);
    s->add_option("-k,--kernel", a->kernel, "kernel: " + kernel_names())->required();
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_option("--fetch", a->fetch, "nn or lin texture fetches (Table 1)")->capture_default_str();
    a->iso_opt = s->add_option("--iso", a->iso, "iso-value: the first crossing along each ray (default: mid-range of the data)")
                     ->check(finite_real());
    s->add_option("--tf", a->tf, "transfer function file, lines 'value r g b a' (a: opacity per voxel) instead of --iso");
    a->orbit_opts[0] = s->add_option("--azimuth", a->azimuth, "orbit camera: degrees around +z from +x")
                           ->capture_default_str()
                           ->check(real_in(-360, Bound::Closed, 360, Bound::Closed, "degrees"));
    a->orbit_opts[1] = s->add_option("--elevation", a->elevation, "orbit camera: degrees above the xy-plane")
                           ->capture_default_str()
                           ->check(real_in(-90, Bound::Open, 90, Bound::Open, "degrees"));
    a->orbit_opts[2] = s->add_option("--distance", a->distance, "orbit camera: from the box centre (default: the box fills the view)")
                           ->check(real_in(0, Bound::Open, 0, Bound::None, "world units"));
    s->add_option("--lookat", a->lookat, "camera 'ex,ey,ez,tx,ty,tz[,ux,uy,uz]' instead of the orbit");
    s->add_option("--fov", a->fov, "vertical field of view, degrees")
        ->capture_default_str()
        ->check(real_in(0, Bound::Open, 180, Bound::Open, "degrees"));
    s->add_option("--step", a->step,
                  "ray step in voxels (CC spacing; BCC coset spacing); at most " + std::to_string(kMaxStepsPerRay) +
                      " steps across the box")
        ->capture_default_str()
        ->check(real_in(0, Bound::Open, 100, Bound::Closed, "voxels"));
    s->add_option("--gradient-step", a->gradient_step, "central differences, lattice units (CC index; BCC doubled grid)")
        ->capture_default_str()
        // The floor is float32's cube-root epsilon, where a central difference's rounding error
        // overtakes its truncation error (issue 17: 1e-7 doubled the angle error silently).
        ->check(real_in(0.005, Bound::Closed, 2, Bound::Closed, "lattice units"));
    s->add_option("--size", a->size, "image WxH")->capture_default_str();
    s->add_option("--background", a->background, "linear RGB")->capture_default_str();
    s->add_option("--color", a->color, "iso-surface colour, linear RGB")->capture_default_str();
    s->add_option("-f,--function", a->function, "analytic truth for normals: " + function_names());
    s->add_option("--angle-error", a->angle_error, "with --function: angle error image (.png: 0 black, >= 30 degrees white; .exr: degrees)");
    s->add_option("--bench", a->bench, "time N frames after a warm-up: median ms/frame and fps")
        ->check(integer_in(1, 100000, "frames"));
    s->add_flag("--count-fetches", a->count_fetches, "count texture fetches per reconstruction in the shader (Table 1)");
    s->add_flag("--no-skip", a->no_skip,
                "sample every step: no empty-space skipping (the image is the same; the paper's tables time this)");
    s->add_flag("--json", a->json, "one JSON object on stdout");
    add_gl_options(*s, a->gl, GlUse::Shaders);
    s->add_flag("-q,--quiet", a->quiet, "print nothing but warnings, errors and --json");
    s->add_option("-o,--output", a->output, "image: .png (8-bit sRGB) or .exr (float RGBA; iso-surface: depth, normal.x/y/z; --function: angle)");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
