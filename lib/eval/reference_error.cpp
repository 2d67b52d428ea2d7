#include <bccvol/eval/reference_error.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/error.h>
#include <bccvol/util/random.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace bcc {

namespace {

std::string box_string(const Vec3& lo, const Vec3& hi) {
    char b[200];
    std::snprintf(b, sizeof b, "[%g, %g] x [%g, %g] x [%g, %g]", lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    return b;
}

// The world extent of a CC lattice's stored samples, padding included.
Box stored_extent(const LatticeSpec& s) {
    const Vec3 h = s.step();
    Box b = s.box;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] -= s.pad * h[a];
        b.hi[a] += s.pad * h[a];
    }
    return b;
}

std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

bool is_empty(const Box& b) { return b.lo[0] > b.hi[0] || b.lo[1] > b.hi[1] || b.lo[2] > b.hi[2]; }

// Reference index range [first, last] on axis a whose points lie in [lo, hi]. Positions
// are lattice-exact in index space, so a face that falls on a point (margin 0) keeps it.
void index_range(const LatticeSpec& s, int a, double lo, double hi, int* first, int* last) {
    const double h = s.step()[a];
    const double t0 = (lo - s.box.lo[a]) / h, t1 = (hi - s.box.lo[a]) / h;
    *first = std::max(-s.pad, int(std::ceil(t0 - 1e-9)));
    *last = std::min(s.size[a] - 1 + s.pad, int(std::floor(t1 + 1e-9)));
}

}  // namespace

void check_reference(const Volume& ref, const std::string& name) {
    if (ref.spec.kind != LatticeKind::CC)
        throw Error("reference '" + name + "': expected a cc volume (a scan's grid), given " +
                    to_string(ref.spec.kind) + " " + ref.spec.size_string());
    if (!ref.holds.is_samples())
        throw Error("reference '" + name + "' holds coefficients for " + ref.holds.name() +
                    ", expected samples (the truth to compare with)");
    check_finite(ref, "reference '" + name + "'", "a reference must be finite: it is the truth every point is compared with");
}

void check_covers(const LatticeSpec& ref, const LatticeSpec& in, const std::string& ref_name) {
    const Box r = stored_extent(ref);
    for (int a = 0; a < 3; ++a) {
        const double tol = 1e-9 * std::max(1.0, std::fabs(in.box.hi[a] - in.box.lo[a]));
        if (r.lo[a] > in.box.lo[a] + tol || r.hi[a] < in.box.hi[a] - tol)
            throw Error("reference '" + ref_name + "' spans " + box_string(r.lo, r.hi) +
                        ", expected it to cover the volume's box " + box_string(in.box.lo, in.box.hi));
    }
}

double default_margin(const Kernel& k, const LatticeSpec& in, const LatticeSpec& ref) {
    const Vec3 h = in.step(), r = ref.step();
    return k.support_radius * std::max({h[0], h[1], h[2]}) + std::max({r[0], r[1], r[2]});
}

Box inner_box(const Box& box, double margin) {
    Box b = box;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] += margin;
        b.hi[a] -= margin;
    }
    return b;
}

EvalPoints reference_points(const Volume& ref, const Box& region, const ReferenceOptions& opt,
                            std::uint64_t* eligible) {
    const LatticeSpec& s = ref.spec;
    int first[3], last[3];
    for (int a = 0; a < 3; ++a) index_range(s, a, region.lo[a], region.hi[a], &first[a], &last[a]);
    auto for_each = [&](auto&& visit) {
        if (first[0] > last[0] || first[1] > last[1] || first[2] > last[2]) return;
        for (int k = first[2]; k <= last[2]; ++k)
            for (int j = first[1]; j <= last[1]; ++j)
                for (int i = first[0]; i <= last[0]; ++i) {
                    const float v = ref.at(0, i, j, k);
                    if (!opt.mask_above || v >= *opt.mask_above) visit(i, j, k, v);
                }
    };
    std::uint64_t n = 0;
    for_each([&](int, int, int, float) { ++n; });
    if (eligible) *eligible = n;
    const std::uint64_t want = opt.points > 0 && opt.points < n ? opt.points : n;
    EvalPoints pts;
    pts.x.reserve(want);
    pts.truth.reserve(want);
    // Selection sampling: the j-th eligible point is taken with probability
    // (still wanted) / (still left), which yields exactly `want` points, in order.
    const std::uint64_t base = splitmix64(opt.seed ^ 0x9b05688c2b3e6c1fULL);
    std::uint64_t seen = 0;
    for_each([&](int i, int j, int k, float v) {
        const std::uint64_t left = n - seen, still = want - pts.x.size();
        const bool take = want == n || double(left) * unit_double(splitmix64(base + seen)) < double(still);
        ++seen;
        if (!take) return;
        pts.x.push_back(s.sample_world(0, i, j, k));
        pts.truth.push_back(v);
    });
    return pts;
}

double psnr_db(double mse, double peak) {
    if (!(peak > 0)) return std::numeric_limits<double>::quiet_NaN();
    if (mse == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(peak * peak / mse);
}

Reference make_reference(const Volume& ref, const std::string& name) {
    check_reference(ref, name);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (float x : ref.coset[0]) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    return {&ref, name, double(hi) - double(lo)};
}

std::optional<ReferenceResult> try_eval_reference(const Volume& in, const Kernel& k, const Reference& ref,
                                                  const ReferenceOptions& opt) {
    if (opt.margin && !(*opt.margin >= 0 && std::isfinite(*opt.margin)))
        throw UsageError("--margin: expected a world distance >= 0, given " + number(*opt.margin));
    check_covers(ref.volume->spec, in.spec, ref.name);
    ReferenceResult r;
    r.default_margin = !opt.margin;
    r.margin = opt.margin ? *opt.margin : default_margin(k, in.spec, ref.volume->spec);
    r.region = inner_box(in.spec.box, r.margin);
    r.peak = ref.peak;
    if (is_empty(r.region)) return std::nullopt;
    const EvalPoints pts = reference_points(*ref.volume, r.region, opt, &r.eligible);
    if (pts.x.empty()) return std::nullopt;
    double secs = 0;
    const std::vector<double> recon = reconstruct_cpu(in, k, opt.form, pts.x, &secs);
    r.stats = error_statistics(pts.truth, recon, secs);
    if (opt.profile_bins > 0) r.stats.profile = error_profile(pts, recon, in.spec.box, opt.profile_bins);
    r.rmse = std::sqrt(r.stats.l2_mean);
    r.psnr = psnr_db(r.stats.l2_mean, r.peak);
    return r;
}

ReferenceResult eval_reference(const Volume& in, const Kernel& k, const Reference& ref, const ReferenceOptions& opt) {
    if (auto r = try_eval_reference(in, k, ref, opt)) return *r;
    const double m = opt.margin ? *opt.margin : default_margin(k, in.spec, ref.volume->spec);
    const Box b = inner_box(in.spec.box, m);
    throw Error("reference '" + ref.name + "': no grid point inside the volume's box less the margin " +
                number(m) + " (" + (is_empty(b) ? std::string("empty") : box_string(b.lo, b.hi)) + ")" +
                (opt.mask_above ? " with a value >= the mask" : "") + "; expected at least one (a smaller --margin?)");
}

}  // namespace bcc
