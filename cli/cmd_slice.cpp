// bccvol slice VOL --kernel K -o OUT.png [--axis x|y|z] [--position P | --index I] [--size WxH]
//   [--reference SCAN] [--window LO,HI] [--error-range E] [--form pp|b] [--json] [--force] [--allow-nonfinite]
// An orthogonal slice of VOL's reconstruction with K as a grey PNG, or, with --reference,
// reference | reconstruction | error side by side (docs/commands.md).
#include "commands.h"
#include "numeric_options.h"
#include "open_volume.h"
#include "report.h"

#include <bccvol/eval/reference_error.h>
#include <bccvol/eval/slice.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/format.h>
#include <bccvol/io/image_file.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/render/slice_image.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace bcc::cli {

namespace {

// The default window: these percentiles of the slice (the reference's, when given), so a few
// extreme voxels (metal in a CT, a hot spot) do not wash the rest out.
constexpr double kWindowLow = 1, kWindowHigh = 99;

struct SliceArgs {
    VolumeInput input{VolumeUse::Reconstruct};
    std::string kernel, form = "pp", axis = "z", size, reference, window, output;
    double position = 0, index = 0, error_range = 0;
    bool json = false;
    const CLI::Option *position_opt = nullptr, *index_opt = nullptr, *error_opt = nullptr;
};

Window parse_window(const std::string& s) {
    std::istringstream in(s);
    Window w;
    char comma = 0;
    std::string rest;
    if (!(in >> w.lo >> comma >> w.hi) || comma != ',' || (in >> rest) || !std::isfinite(w.lo) ||
        !std::isfinite(w.hi) || !(w.lo < w.hi))
        throw UsageError("--window: expected LO,HI with finite LO < HI, given '" + s + "'");
    return w;
}

void check_args(const SliceArgs& a) {
    parse_axis(a.axis);
    parse_form(a.form);
    if (!a.window.empty()) parse_window(a.window);
    if (!a.reference.empty() && !a.size.empty())
        throw UsageError("--size: with --reference the slice is drawn on the reference's own points; expected no --size");
    if (a.reference.empty() && a.error_opt->count())
        throw UsageError("--error-range is for --reference SCAN: expected --reference with it");
    const std::string& o = a.output;
    check_image_name(o, "--output", {ImageKind::Png});
    check_writable(o);
}

void run(const SliceArgs& a) {
    const Kernel& k = find_kernel(a.kernel);
    check_args(a);
    const int axis = parse_axis(a.axis);
    const Form form = parse_form(a.form);
    SlicePosition at;
    if (a.position_opt->count()) at.world = a.position;
    if (a.index_opt->count()) at.index = a.index;
    std::array<int, 2> size{0, 0};
    if (!a.size.empty()) {
        const auto [w, h] = parse_image_size(a.size, "--size", 16384);
        size = {w, h};
    }
    const Volume v = open_volume(a.input, k);
    Volume ref;
    SliceGrid g;
    if (a.reference.empty()) {
        g = volume_slice_grid(v.spec, axis, at, size);
    } else {
        ref = read_volume(a.reference);
        check_reference(ref, a.reference);
        g = reference_slice_grid(ref.spec, v.spec.box, axis, at);
    }
    const std::vector<double> recon = reconstruct_cpu(v, k, form, g.points());
    const std::vector<double> truth = a.reference.empty() ? std::vector<double>() : reference_slice(ref, g);
    const std::vector<double>& shown = a.reference.empty() ? recon : truth;
    Window w;
    if (!a.window.empty()) {
        w = parse_window(a.window);
    } else {
        w = {percentile(shown, kWindowLow), percentile(shown, kWindowHigh)};
        if (!(w.hi > w.lo)) w.hi = w.lo + 1;  // a flat slice: one grey, not a division by zero
    }

    Report o;
    o.add("kernel", k.name).add("lattice", to_string(v.spec.kind)).add("size", v.spec.size_string());
    o.add("form", to_string(form)).add("axis", axis_name(axis)).add("position", g.position);
    o.add("columns", g.cols).add("rows", g.rows).add("window_lo", w.lo).add("window_hi", w.hi);
    o.text("window_how", a.window.empty() ? printf_string(" (percentiles %g and %g)", kWindowLow, kWindowHigh)
                                          : std::string());
    o.line("{kernel} on {lattice} {size}, {form}-form: slice {axis} = {position:%g}, {columns}x{rows} points");
    o.line("  window [{window_lo:%g}, {window_hi:%g}]{window_how}");
    if (a.reference.empty()) {
        const SliceGreyImage img = grey_slice_image(recon, g.cols, g.rows, w);
        write_png_8bit(img.grey, img.width, img.height, 1, a.output);
        o.add("zoom", img.zoom);
    } else {
        const SliceStats s = slice_error(truth, recon);
        // The 99th percentile of |error| by default: a few edge voxels (bone in a CT) would
        // otherwise take the whole scale and leave the rest of the map white.
        std::vector<double> abs_error(truth.size());
        for (std::size_t j = 0; j < truth.size(); ++j) abs_error[j] = std::abs(recon[j] - truth[j]);
        double range = a.error_opt->count() ? a.error_range : percentile(abs_error, kWindowHigh);
        if (!(range > 0)) range = s.max_abs;
        ComparisonText t;
        t.title[0] = "reference";
        // 9b and 9c of the paper differ only here: say which coefficients are reconstructed.
        t.title[1] = std::string(k.name) + (v.holds.is_samples() ? ", samples" : ", prefiltered");
        t.title[2] = "error: recon - ref";
        t.caption = std::string(axis_name(axis)) + " = " + short_number(g.position) + "   RMSE " +
                    short_number(s.rmse) + "   max " + short_number(s.max_abs);
        PanelLayout layout;
        const Rgb8 img = comparison_image(truth, recon, g.cols, g.rows, w, range, t, &layout);
        write_png_8bit(img.rgb, img.width, img.height, 3, a.output);
        o.add("zoom", layout.zoom).add("reference", a.reference).add("rmse", s.rmse).add("max_error", s.max_abs);
        o.add("error_range", range);
        o.line("  reference {reference}: RMSE {rmse:%.6g}, max |error| {max_error:%.6g}; error scale +-{error_range:%g}");
    }
    o.add("output", a.output);
    o.line("  wrote {output} (each point {zoom}x{zoom} pixels)");
    print(o, a.json);
}

}  // namespace

void add_slice(CLI::App& app) {
    auto a = std::make_shared<SliceArgs>();
    auto* s = app.add_subcommand("slice", "an orthogonal slice of a reconstruction as PNG, beside a reference with the error");
    add_volume_input(*s, a->input, "volume", true);
    s->add_option("-k,--kernel", a->kernel, "kernel that reconstructs the volume: " + kernel_names())->required();
    s->add_option("-o,--output", a->output, "PNG to write")->required();
    s->add_option("--axis", a->axis, "the axis the slice is orthogonal to: x, y or z")->capture_default_str();
    a->position_opt = s->add_option("--position", a->position, "where along the axis, in world units (default: the box's middle)")
                          ->check(finite_real("world units"));
    a->index_opt = s->add_option("--index", a->index,
                                 "where along the axis, as a lattice coordinate of the grid drawn on (the reference's "
                                 "index with --reference; else CC index or BCC doubled-grid units)")
                       ->check(finite_real());
    s->add_option("--size", a->size, "points of the slice, WxH (default: the volume's lattice spacing)");
    s->add_option("-r,--reference", a->reference,
                  "a cc scan: three panels (reference, reconstruction, error) on its own points inside the box");
    s->add_option("--window", a->window, "grey window LO,HI in the data's units (default: the 1st and 99th percentiles)");
    a->error_opt = s->add_option("--error-range", a->error_range,
                                 "--reference: the error scale's end, +-E (default: the 99th percentile of the slice's |error|)")
                       ->check(real_in(0, Bound::Open, 0, Bound::None, "data units"));
    s->add_option("--form", a->form, "pp or b")->capture_default_str();
    s->add_flag("--json", a->json, "one JSON object on stdout");
    s->callback([a] { run(*a); });
}

}  // namespace bcc::cli
