// The module's operations, each a thin call into the library (docs/DESIGN.md §python): the
// kernel and function registries, reconstruct (the block path, threaded, the GIL released),
// resample, prefilter and eval. Checks run in the CLI's order with the CLI's messages.
#include "py_volume.h"

#include <bccvol/eval/error_metric.h>
#include <bccvol/eval/error_stats.h>
#include <bccvol/eval/plan.h>
#include <bccvol/eval/plan_source.h>
#include <bccvol/eval/reference_error.h>
#include <bccvol/functions/function.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/coefficients.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/resample_volume.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

namespace bcc::py {

using namespace pybind11::literals;

namespace {

pyb::dict kernel_dict(const Kernel& k) {
    return pyb::dict("name"_a = k.name, "lattice"_a = to_string(k.lattice), "family"_a = to_string(k.family),
                     "description"_a = k.description, "support"_a = k.support_radius, "degree"_a = k.degree,
                     "continuity"_a = k.continuity, "interpolating"_a = k.interpolating, "points"_a = k.points,
                     "fetch_nn"_a = k.fetch_nn, "fetch_lin"_a = k.fetch_lin, "knots"_a = knots_string(k.knots),
                     "default_epsilon"_a = k.default_epsilon, "mirror_boundary"_a = k.mirror_boundary,
                     "prefilter_precision"_a = to_string(k.prefilter_precision), "quasi_filters"_a = k.quasi_filters,
                     "alternating"_a = to_string(k.alternating), "cc_counterpart"_a = k.cc_counterpart,
                     "glsl"_a = k.glsl ? k.glsl : "");
}

// open_volume's checks (cli/open_volume.cpp) for a volume already in memory.
void check_reconstruct(const PyVolume& p, const Kernel& k, bool force, bool allow_nonfinite) {
    check_lattice(k, p.v.spec, "'" + p.name + "'");
    if (!allow_nonfinite) check_finite(p.v, p.name);
    check_coefficients(p.v, k, p.name, force);
}

pyb::array_t<double> reconstruct(const PyVolume& p, const pyb::object& points, const std::string& kernel,
                                 const std::string& form, bool force, bool allow_nonfinite) {
    const Kernel& k = find_kernel(kernel);
    const Form f = parse_form(form);
    auto x = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(points);
    if (!x || x.ndim() != 2 || x.shape(1) != 3)
        throw UsageError("points: expected an (N, 3) array of world points, given " +
                         (x ? "shape " + shape_string(x) : std::string("something that is not an array of numbers")));
    check_reconstruct(p, k, force, allow_nonfinite);
    const std::size_t n = x.shape(0);
    pyb::array_t<double> out(n);
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "an (N, 3) row is a Vec3");
    const Vec3* xp = reinterpret_cast<const Vec3*>(x.data());
    double* op = out.mutable_data();
    {
        pyb::gil_scoped_release nogil;
        reconstruct_cpu(p.v, k, f, xp, n, op);
    }
    return out;
}

std::string num(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

// A size as the CLI takes it: "40x40x40", 40, or (31, 31, 62).
std::string size_text(const pyb::object& size) {
    if (pyb::isinstance<pyb::str>(size)) return size.cast<std::string>();
    if (pyb::isinstance<pyb::int_>(size)) return std::to_string(size.cast<long long>());
    std::string s;
    for (const pyb::handle& h : size) s += (s.empty() ? "" : "x") + std::to_string(h.cast<long long>());
    return s;
}

// A box as ((x0, y0, z0), (x1, y1, z1)) or six numbers, through Box::parse's checks.
Box box_of(const pyb::object& box) {
    std::string s;
    if (pyb::len(box) == 2) {
        for (const pyb::handle& corner : box)
            for (const pyb::handle& x : corner) s += num(x.cast<double>()) + " ";
    } else {
        for (const pyb::handle& x : box) s += num(x.cast<double>()) + " ";
    }
    return Box::parse(s);
}

VolumePtr resample(const pyb::object& source, const std::string& lattice, const pyb::object& size,
                   const std::optional<double>& total_samples, const std::optional<double>& samples_ratio,
                   const std::string& kernel, const std::string& filter, bool force, bool allow_nonfinite,
                   const pyb::object& box, int pad, double noise, unsigned long long seed) {
    const LatticeKind kind = parse_lattice(lattice);
    const bool is_volume = pyb::isinstance<PyVolume>(source);
    if (!is_volume && !pyb::isinstance<pyb::str>(source))
        throw UsageError("resample: expected a source: a bccvol.Volume or a function name (" + function_names() + ")");
    if (int(!size.is_none()) + int(bool(samples_ratio)) + int(bool(total_samples)) != 1)
        throw UsageError("resample: expected exactly one of --size, --samples-ratio or --total-samples");
    if (samples_ratio && !is_volume)
        throw UsageError("--samples-ratio is relative to a source volume; for --function or --pattern give --size or --total-samples");
    if (!filter.empty() && parse_filter(filter) == Filter::Lowpass && !is_volume)
        throw UsageError("--filter lowpass is for a volume source: a function or pattern is sampled at every target "
                         "position as it is (expected --filter point or none)");
    if (samples_ratio && !(*samples_ratio > 0 && *samples_ratio <= 64))
        throw UsageError("--samples-ratio: expected a number in (0, 64], given " + num(*samples_ratio));
    if (total_samples && !(*total_samples >= 8))
        throw UsageError("--total-samples: expected at least 8 samples, given " + num(*total_samples));
    if (pad < 0 || pad > 64) throw UsageError("--pad: expected 0 to 64 samples, given " + std::to_string(pad));
    if (!(noise >= 0 && noise <= 1e36)) throw UsageError("--noise: expected a number in [0, 1e36], given " + num(noise));
    auto target = [&](const Box& b, double source_samples) {
        if (!size.is_none()) return parse_lattice_size(kind, size_text(size), b, pad);
        return size_for_ratio(kind, b, total_samples ? *total_samples : *samples_ratio * source_samples, pad);
    };
    auto out = std::make_shared<PyVolume>();
    if (is_volume) {
        const PyVolume& src = source.cast<const PyVolume&>();
        const Kernel& k = find_kernel(kernel);
        check_lattice(k, src.v.spec, "'" + src.name + "'");
        if (!allow_nonfinite) check_finite(src.v, src.name);
        const LatticeSpec spec = target(box.is_none() ? src.v.spec.box : box_of(box), double(src.v.spec.sample_count()));
        ResampleOptions o;
        o.filter = filter.empty() ? Filter::Auto : parse_filter(filter);
        o.force = force;
        o.source_name = src.name;
        Volume copy = src.v;
        pyb::gil_scoped_release nogil;
        out->v = resample_volume(std::move(copy), k, spec, o);
    } else {
        const Function& f = find_function(source.cast<std::string>());
        const LatticeSpec spec = target(box.is_none() ? f.box : box_of(box), 0);
        pyb::gil_scoped_release nogil;
        out->v = resample_function(f, spec);
    }
    if (noise != 0) {
        add_white_noise(out->v, noise, seed);
        if (!allow_nonfinite) check_finite(out->v, "the resampled volume", "--noise " + num(noise) + " took samples past the float range");
    }
    out->v.holds = Holds::samples();
    out->name = "the resampled volume";
    stamp_provenance(out->v);
    return out;
}

// The library's warnings (FFTW wisdom it went on without, docs/DESIGN.md §errors-and-outputs), kept while
// the GIL is released and then given to Python's warnings module as RuntimeWarnings (an
// error where the caller's filter makes warnings errors).
class Warnings final : public ProgressSink {
public:
    void update(std::uint64_t, std::uint64_t, const std::string&) override {}
    void warning(const std::string& line) override {
        std::lock_guard<std::mutex> lock(mutex_);
        lines_.push_back(line);
    }
    void to_python() {
        for (const std::string& line : lines_)
            if (PyErr_WarnEx(PyExc_RuntimeWarning, line.c_str(), 1) < 0) throw pyb::error_already_set();
        lines_.clear();
    }

private:
    std::mutex mutex_;
    std::vector<std::string> lines_;
};

// cmd_prefilter.cpp's options(), less what concerns the output file.
PrefilterOptions prefilter_options(const Kernel& k, const std::string& method, const std::optional<double>& epsilon,
                                   const std::optional<double>& lambda, const std::optional<std::string>& boundary,
                                   const std::optional<std::string>& precision, const std::string& filter,
                                   const std::optional<std::string>& fft_plan) {
    PrefilterOptions o;
    o.method = parse_method(method);
    o.filter = filter.c_str();  // the caller's string outlives o
    if (o.method == Method::Quasi) {
        for (auto [given, name] : {std::pair{bool(epsilon), "--epsilon"}, std::pair{bool(lambda), "--lambda"},
                                   std::pair{bool(boundary), "--boundary"}, std::pair{bool(precision), "--precision"},
                                   std::pair{bool(fft_plan), "--fft-plan"}})
            if (given) throw UsageError(std::string(name) + " goes with --method fft; --method quasi is a fixed local filter");
    } else {
        for (auto [v, name] : {std::pair{epsilon, "--epsilon"}, std::pair{lambda, "--lambda"}})
            if (v && !(*v >= 0 && *v <= 1)) throw UsageError(std::string(name) + ": expected a number in [0, 1], given " + num(*v));
        o.epsilon = epsilon ? *epsilon : default_epsilon(k);
        o.lambda = lambda ? *lambda : 0;
        o.boundary = boundary ? parse_boundary(*boundary) : PrefilterOptions{}.boundary;  // the CLI's default, from one place
        o.precision = precision ? parse_precision(*precision) : default_precision(k);
        if (fft_plan && *fft_plan != "estimate" && *fft_plan != "measure")
            throw UsageError("--fft-plan: expected estimate or measure, given '" + *fft_plan + "'");
        o.measure_fft = fft_plan && *fft_plan == "measure";
        if (o.measure_fft && o.boundary == Boundary::Mirror)
            throw UsageError("--fft-plan goes with --boundary periodic; the mirror filter is recursive, not an FFT");
    }
    validate(k, o);
    return o;
}

// open_volume's checks for the prefilter: finite always (the DFT spreads a NaN everywhere), samples unless force.
void check_prefilter_input(const PyVolume& p, const Kernel& k, bool force) {
    check_lattice(k, p.v.spec, "'" + p.name + "'");
    check_finite(p.v, p.name, "the prefilter would spread a NaN or Inf over every coefficient");
    if (!p.v.holds.is_samples() && !force)
        throw Error("'" + p.name + "' holds coefficients for '" + p.v.holds.name() +
                    "', expected samples (use --force to prefilter them as samples)");
}

VolumePtr prefilter(const PyVolume& p, const std::string& kernel, const std::string& method,
                    const std::optional<double>& epsilon, const std::optional<double>& lambda,
                    const std::optional<std::string>& boundary, const std::optional<std::string>& precision,
                    const std::string& filter, const std::optional<std::string>& fft_plan, bool force) {
    const Kernel& k = find_kernel(kernel);
    const PrefilterOptions o = prefilter_options(k, method, epsilon, lambda, boundary, precision, filter, fft_plan);
    check_prefilter_input(p, k, force);
    auto out = std::make_shared<PyVolume>(p);
    out->name = "the prefiltered volume";
    Warnings warnings;
    {
        pyb::gil_scoped_release nogil;
        if (o.method == Method::Quasi) {
            quasi_prefilter(out->v, k, filter);
        } else if (k.interpolating) {  // as the CLI: the samples are the coefficients already
            out->v.holds = Holds::samples();
        } else {
            PrefilterOptions with_sink = o;
            with_sink.progress = &warnings;
            bcc::prefilter(out->v, k, with_sink);
        }
    }
    warnings.to_python();
    stamp_provenance(out->v);
    return out;
}

pyb::dict prefilter_report(const PyVolume& p, const std::string& kernel, const std::string& method,
                           const std::optional<double>& epsilon, const std::optional<double>& lambda,
                           const std::optional<std::string>& boundary, const std::optional<std::string>& precision,
                           const std::string& filter, bool force) {
    const Kernel& k = find_kernel(kernel);
    const PrefilterOptions o = prefilter_options(k, method, epsilon, lambda, boundary, precision, filter, std::nullopt);
    check_prefilter_input(p, k, force);
    pyb::dict r("kernel"_a = k.name, "lattice"_a = to_string(p.v.spec.kind), "size"_a = p.v.spec.size_string(),
                "pad"_a = p.v.spec.pad);
    if (o.method == Method::Quasi) {
        const QuasiFilter& f = quasi_filter_for(k, filter);
        r["method"] = method_string(f);
        r["filter"] = f.name;
        r["description"] = f.description;
        r["taps"] = int(f.taps.size());
        r["noise_gain"] = noise_gain(f);
        return r;
    }
    SpectrumStats s;
    {
        pyb::gil_scoped_release nogil;
        s = spectrum_stats(k, p.v.spec.stored_dims(), o);
    }
    r["method"] = to_string(Method::Fft);
    r["precision"] = to_string(o.precision);
    r["boundary"] = to_string(o.boundary);
    r["epsilon"] = o.epsilon;
    r["lambda"] = o.lambda;
    r["min_G"] = s.min_g;
    r["min_G_at"] = frequency_string(s.min_g_at);
    r["max_G"] = s.max_g;
    r["G0"] = s.g0;
    r["min_G_eff"] = s.min_eff;
    r["min_G_eff_at"] = frequency_string(s.min_eff_at);
    r["condition"] = s.condition;
    r["noise_gain"] = s.noise_gain;
    r["admissible"] = s.admissible;
    return r;
}

void add_stats(pyb::dict& d, const EvalResult& r) {
    d["l1_mean"] = r.l1_mean;
    d["l1_std"] = r.l1_std;
    d["l2_mean"] = r.l2_mean;
    d["l2_std"] = r.l2_std;
    d["max_error"] = r.max_error;
    d["seconds"] = r.seconds;
    d["evals_per_second"] = r.evals_per_second;
    pyb::list prof;
    for (const ProfileBin& b : r.profile)
        prof.append(pyb::dict("distance_lo"_a = b.distance_lo, "distance_hi"_a = b.distance_hi,
                              "points"_a = b.points, "l1_mean"_a = b.l1_mean, "l2_mean"_a = b.l2_mean));
    if (!r.profile.empty()) d["profile"] = prof;
}

pyb::dict eval(const PyVolume& p, const std::string& kernel, const std::optional<std::string>& function,
               const pyb::object& reference, const std::optional<unsigned long long>& samples, unsigned long long seed,
               const std::string& form, int profile, const std::optional<double>& margin,
               const std::optional<double>& mask_above, const std::optional<unsigned long long>& points, bool force,
               bool allow_nonfinite) {
    const Kernel& k = find_kernel(kernel);
    const bool has_ref = !reference.is_none();
    if (!has_ref) {
        if (margin || mask_above || points)
            throw UsageError(std::string(margin ? "--margin" : mask_above ? "--mask-above" : "--points") +
                             " is for --reference REF: expected --reference with it");
    } else {
        if (function) throw UsageError("--function and --reference are two truths: expected one of them, given both");
        if (samples)
            throw UsageError("--samples counts random points for --function; with --reference give --points N (a subset of "
                             "the reference's grid points)");
        if (points && *points == 0) throw UsageError("--points: expected at least 1, given 0");
    }
    if (profile < 0 || profile > 10000) throw UsageError("--profile: expected 0 to 10000 bins, given " + std::to_string(profile));
    const Form f = parse_form(form);
    pyb::dict d("kernel"_a = k.name, "lattice"_a = to_string(p.v.spec.kind), "size"_a = p.v.spec.size_string(),
                "pad"_a = p.v.spec.pad, "form"_a = to_string(f), "backend"_a = "cpu");
    if (has_ref) {
        VolumePtr ref = pyb::isinstance<PyVolume>(reference)
                            ? reference.cast<VolumePtr>()
                            : std::make_shared<PyVolume>(PyVolume{read_volume(reference.cast<std::string>()), reference.cast<std::string>()});
        check_reconstruct(p, k, force, allow_nonfinite);
        const Reference r = make_reference(ref->v, ref->name);
        ReferenceOptions o;
        o.margin = margin;
        o.mask_above = mask_above;
        o.points = points ? *points : 0;
        o.seed = seed;
        o.form = f;
        o.profile_bins = profile;
        std::optional<ReferenceResult> res;
        {
            pyb::gil_scoped_release nogil;
            res = eval_reference(p.v, k, r, o);
        }
        d["reference"] = ref->name;
        d["coefficients"] = p.v.holds.name();
        d["points"] = res->stats.samples;
        d["eligible_points"] = res->eligible;
        if (res->stats.samples < res->eligible) d["seed"] = seed;
        d["margin"] = res->margin;
        d["margin_default"] = res->default_margin;
        if (mask_above) d["mask_above"] = *mask_above;
        add_stats(d, res->stats);
        d["rmse"] = res->rmse;
        d["psnr"] = res->psnr;
        d["peak"] = res->peak;
        return d;
    }
    // No silent truth, as in the CLI: a statistic against a function nobody named measures nothing asked.
    if (!function)
        throw UsageError("eval: expected the truth to measure against, --function F (" + function_names() +
                         ") or --reference SCAN; given neither");
    const Function& fn = find_function(*function);
    EvalOptions o;
    o.form = f;
    o.samples = samples ? *samples : 100000;
    if (o.samples < 1 || o.samples > 1'000'000'000ULL)
        throw UsageError("--samples: expected 1 to 1000000000 points, given " + std::to_string(o.samples));
    o.seed = seed;
    o.profile_bins = profile;
    check_reconstruct(p, k, force, allow_nonfinite);
    EvalResult r;
    {
        pyb::gil_scoped_release nogil;
        r = eval_cpu(p.v, k, fn, o);
    }
    d["function"] = fn.name;
    d["coefficients"] = p.v.holds.name();
    d["samples"] = r.samples;
    d["seed"] = seed;
    add_stats(d, r);
    return d;
}

pyb::dict plan_row(const PlanResult& p, const PlanOptions& o, std::size_t i) {
    const PlanRow& r = p.rows[i];
    pyb::list trials;
    for (const PlanTrial& t : r.trials) trials.append(pyb::make_tuple(t.samples, t.error));
    pyb::dict d("kernel"_a = r.kernel->name, "prefiltered"_a = r.prefiltered, "method"_a = method_string(r),
                "reached"_a = r.reached, "lattice"_a = to_string(r.spec.kind), "size"_a = r.spec.size_string(),
                "samples"_a = r.spec.sample_count(), "metric"_a = to_string(o.metric), "error"_a = r.error,
                "target"_a = o.target, "ns_per_eval"_a = r.ns_per_eval, "fewest_samples"_a = p.fewest == int(i),
                "fastest"_a = p.fastest == int(i), "lattices_tried"_a = r.lattices_tried,
                "samples_at_target"_a = r.samples_at_target, "untouched"_a = r.untouched, "trials"_a = trials);
    if (r.least_squares) {
        d["least_squares"] = true;
        d["searched_up_to"] = r.searched_up_to;
    }
    for (const EqualError& e : p.pairs)
        if (e.bcc == int(i)) {
            d["compared_with"] = pyb::make_tuple(p.rows[e.cc].kernel->name, method_string(p.rows[e.cc]));
            d["bcc_over_cc"] = e.ratio;
        }
    if (p.best.bcc == int(i) || p.best.cc == int(i)) {
        d[p.best.bcc == int(i) ? "best_bcc" : "best_cc"] = true;
        d["best_bcc_over_cc"] = p.best.ratio;
    }
    return d;
}

// cmd_plan.cpp's run without the rendered frame: the candidates as dicts with the keys of `plan --json`.
pyb::list plan(const pyb::object& source, double target, const std::string& metric,
               const std::optional<unsigned long long>& samples, unsigned long long seed, int pad,
               const std::optional<double>& max_samples, const std::optional<std::string>& resample_kernel,
               const std::optional<unsigned long long>& points, const std::optional<double>& margin,
               const std::optional<double>& mask_above, bool least_squares, int least_squares_iterations, int dense) {
    const bool scan = pyb::isinstance<PyVolume>(source);
    if (!scan && !pyb::isinstance<pyb::str>(source))
        throw UsageError("plan: expected a source: a function name (" + function_names() + ") or a bccvol.Volume scan");
    if (!scan) {
        if (resample_kernel || points || margin || mask_above)
            throw UsageError(std::string(resample_kernel ? "--resample-kernel" : points ? "--points" : margin ? "--margin" : "--mask-above") +
                             " is for --reference SCAN: expected --reference with it");
    } else {
        if (samples) throw UsageError("--samples counts random points for --function; with --reference give --points N");
        if (points && *points == 0) throw UsageError("--points: expected at least 1, given 0");
    }
    if (!(target > 0)) throw UsageError("--target-error: expected a number > 0, given " + num(target));
    if (pad < 0 || pad > 64) throw UsageError("--pad: expected 0 to 64 samples, given " + std::to_string(pad));
    if (max_samples && !(*max_samples >= 4096)) throw UsageError("--max-samples: expected at least 4096 samples, given " + num(*max_samples));
    PlanOptions o;
    o.target = target;
    o.metric = parse_metric(metric);
    o.eval_samples = samples ? *samples : 20000;
    o.seed = seed;
    o.pad = pad;
    if (max_samples) o.max_samples = *max_samples;
    if (least_squares_iterations < 0) throw UsageError("--least-squares-iterations: expected >= 0, given " + std::to_string(least_squares_iterations));
    if (dense < 1 || dense > 16) throw UsageError("--dense: expected 1 to 16, given " + std::to_string(dense));
    o.least_squares = least_squares;
    o.least_squares_iterations = least_squares_iterations;
    o.least_squares_dense = dense;
    PlanResult p;
    if (!scan) {
        const FunctionSource src(find_function(source.cast<std::string>()), o.eval_samples, o.seed);
        pyb::gil_scoped_release nogil;
        p = bcc::plan(src, o);
    } else {
        const PyVolume& v = source.cast<const PyVolume&>();
        const Kernel& k = find_kernel(resample_kernel ? *resample_kernel : "cc-tricubic");
        ReferenceOptions ro;
        ro.margin = margin;
        ro.mask_above = mask_above;
        ro.points = points ? *points : 200000;
        ro.seed = seed;
        if (ro.margin && !(*ro.margin >= 0)) throw UsageError("--margin: expected a world distance >= 0");
        if (!max_samples) o.max_samples = std::max(4096.0, double(v.v.spec.sample_count()));
        const ScanSource src(v.v, v.name, k, ro);
        pyb::gil_scoped_release nogil;
        p = bcc::plan(src, o);
    }
    pyb::list rows;
    for (std::size_t i = 0; i < p.rows.size(); ++i) rows.append(plan_row(p, o, i));
    return rows;
}

}  // namespace

void add_operations(pyb::module_& m) {
    m.def("kernels", [] {
        pyb::list l;
        for (const Kernel& k : kernels()) l.append(kernel_dict(k));
        return l;
    }, "The kernel registry: one dict per kernel with every field `bccvol kernels --json` prints (name, lattice, "
       "family, support, degree, continuity, interpolating, default_epsilon, quasi_filters, ...).");
    m.def("functions", [] {
        pyb::list l;
        for (const Function& f : functions())
            l.append(pyb::dict("name"_a = f.name, "description"_a = f.description,
                               "box"_a = pyb::make_tuple(pyb::make_tuple(f.box.lo[0], f.box.lo[1], f.box.lo[2]),
                                                         pyb::make_tuple(f.box.hi[0], f.box.hi[1], f.box.hi[2]))));
        return l;
    }, "The analytic test functions (resample and eval take their names): name, description, box.");
    m.def("function_values", [](const std::string& name, const pyb::object& points) {
        const Function& f = find_function(name);
        auto x = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(points);
        if (!x || x.ndim() != 2 || x.shape(1) != 3)
            throw UsageError("points: expected an (N, 3) array of world points, given " +
                             (x ? "shape " + shape_string(x) : std::string("something that is not an array of numbers")));
        pyb::array_t<double> out(x.shape(0));
        auto xs = x.unchecked<2>();
        double* o = out.mutable_data();
        for (pyb::ssize_t j = 0; j < x.shape(0); ++j) o[j] = f.value({xs(j, 0), xs(j, 1), xs(j, 2)});
        return out;
    }, "name"_a, "points"_a, "The analytic function `name` at an (N, 3) array of world points.");

    pyb::class_<PyVolume, VolumePtr> cls = pyb::reinterpret_borrow<pyb::class_<PyVolume, VolumePtr>>(m.attr("Volume"));
    cls.def("reconstruct", &reconstruct, "points"_a, "kernel"_a, "form"_a = "pp", pyb::kw_only(), "force"_a = false,
            "allow_nonfinite"_a = false, R"doc(
The reconstruction with `kernel` at an (N, 3) array of world points: a float64 array (N,).

The same values as `bccvol eval VOL --kernel K --at FILE` (the library's block evaluators
through the Reconstructor, TBB threads, the GIL released). form: 'pp' or 'b'. The CLI's
coefficient rule: a kernel that does not interpolate needs its own prefilter's
coefficients (bccvol.Error otherwise), unless force=True reconstructs the samples as they
are; NaN/Inf samples are refused unless allow_nonfinite.
)doc");
    m.def("resample", &resample, "source"_a, pyb::kw_only(), "lattice"_a = "cc", "size"_a = pyb::none(),
          "total_samples"_a = pyb::none(), "samples_ratio"_a = pyb::none(), "kernel"_a = "cc-tricubic", "filter"_a = "",
          "force"_a = false, "allow_nonfinite"_a = false, "box"_a = pyb::none(), "pad"_a = 0, "noise"_a = 0.0,
          "seed"_a = 1, R"doc(
`bccvol resample` in process: a new Volume of samples on `lattice` ('cc' or 'bcc').

source: a Volume (reconstructed with `kernel` on its lattice; samples are prefiltered for
a kernel that does not interpolate, unless force) or a function name (bccvol.functions()).
Exactly one of size ('40x40x40', 40 or (31, 31, 62); BCC in paper notation, nz even),
total_samples (about N samples) or samples_ratio (a Volume source: target/source samples).
filter: 'point' or 'lowpass' (default: lowpass when downsampling). box: the target's world
box (default the source's); pad; noise (Gaussian sigma) with its seed.
)doc");
    m.def("prefilter", &prefilter, "volume"_a, "kernel"_a, pyb::kw_only(), "method"_a = "fft", "epsilon"_a = pyb::none(),
          "lambda_"_a = pyb::none(), "boundary"_a = pyb::none(), "precision"_a = pyb::none(), "filter"_a = "",
          "fft_plan"_a = pyb::none(), "force"_a = false, R"doc(
`bccvol prefilter` in process: a new Volume holding `kernel`'s coefficients for the samples.

method 'fft' (generalized interpolation; epsilon: lift G by epsilon G(0), default the
kernel's default_epsilon; lambda_: the Tikhonov term; boundary 'reflect' (default: the samples mirrored past the faces), 'clamp' (extended by the edge value), 'periodic' or 'mirror';
precision 'double' or 'single', default the kernel's prefilter_precision; fft_plan
'estimate' or 'measure') or 'quasi' (filter: one of the kernel's quasi_filters). The
statistics (min_G, condition, noise_gain, ...) are recorded in the result's meta;
prefilter_report gives them without the work. force: prefilter coefficients as samples.
)doc");
    m.def("prefilter_report", &prefilter_report, "volume"_a, "kernel"_a, pyb::kw_only(), "method"_a = "fft",
          "epsilon"_a = pyb::none(), "lambda_"_a = pyb::none(), "boundary"_a = pyb::none(), "precision"_a = pyb::none(),
          "filter"_a = "", "force"_a = false, R"doc(
`bccvol prefilter --report --json` in process: the dict of the spectrum's statistics
(min_G, max_G, G0, condition, noise_gain, admissible, ...), or for method 'quasi' the
filter's (filter, taps, noise_gain). Options as prefilter's.
)doc");
    m.def("plan", &plan, "source"_a, pyb::kw_only(), "target"_a, "metric"_a = "l2", "samples"_a = pyb::none(),
          "seed"_a = 1, "pad"_a = kDefaultPad, "max_samples"_a = pyb::none(), "resample_kernel"_a = pyb::none(),
          "points"_a = pyb::none(), "margin"_a = pyb::none(), "mask_above"_a = pyb::none(),
          "least_squares"_a = true, "least_squares_iterations"_a = PlanOptions{}.least_squares_iterations,
          "dense"_a = PlanOptions{}.least_squares_dense, R"doc(
`bccvol plan --no-frame --json` in process: for every kernel (on its samples, prefiltered,
quasi-interpolated, fitted by least squares unless least_squares is False: the CLI's
--no-least-squares, --least-squares-iterations and --dense), the smallest isotropic lattice whose error meets `target`, one dict a
candidate with the CLI's keys (kernel, method, reached, lattice, size, samples, error,
ns_per_eval, fewest_samples, fastest, samples_at_target, bcc_over_cc, ...) plus `trials`,
every (samples, error) measured.

source: a function name (samples random points per evaluation, default 20000, with seed)
or a CC Volume scan (each candidate resampled from it with resample_kernel, default
cc-tricubic, and measured against it at points of its grid points, default 200000, with
margin and mask_above; max_samples defaults to the scan's sample count). metric: l1, l2,
rmse, max or psnr (a scan only). pad: of every lattice tried.
)doc");
    m.def("eval", &eval, "volume"_a, "kernel"_a, pyb::kw_only(), "function"_a = pyb::none(), "reference"_a = pyb::none(),
          "samples"_a = pyb::none(), "seed"_a = 1, "form"_a = "pp", "profile"_a = 0, "margin"_a = pyb::none(),
          "mask_above"_a = pyb::none(), "points"_a = pyb::none(), "force"_a = false, "allow_nonfinite"_a = false,
          R"doc(
`bccvol eval --json` in process: the error of `volume` reconstructed with `kernel`, as a
dict with the CLI's keys (l1_mean, l1_std, l2_mean, l2_std, max_error, seconds, ...).

Against an analytic function (function: a name from bccvol.functions(), no default; samples random points, default
100000, with seed), or against a reference (a CC Volume of samples or a path: its own grid
points inside the box less margin, optionally mask_above and a random subset of points;
adds rmse, psnr, peak). profile: also the error in that many bins of distance from the
box's faces. The coefficient rule and force as reconstruct's.
)doc");
}

}  // namespace bcc::py
