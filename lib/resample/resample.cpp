#include <bccvol/kernels/reconstructor.h>
#include <bccvol/resample/resample.h>
#include <bccvol/resample/separable.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/progress.h>
#include <bccvol/util/random.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace bcc {

namespace {

// Fills every stored sample of `out` (all cosets, padding included) with the values that
// values(world, n, v) gives along each row of samples, slices in parallel: a row at a time so
// that a reconstruction takes the block path (docs/DESIGN.md §kernels).
template <class F>
void fill_rows(Volume& out, const char* label, ProgressSink* sink, const F& values) {
    const auto d = out.spec.stored_dims();
    const int p = out.spec.pad;
    const int cosets = out.spec.coset_count();
    Progress progress(sink, label, std::uint64_t(cosets) * d[2]);
    tbb::parallel_for(tbb::blocked_range<int>(0, cosets * d[2]), [&](const tbb::blocked_range<int>& r) {
        std::vector<Vec3> world(d[0]);
        std::vector<double> v(d[0]);
        for (int s = r.begin(); s != r.end(); ++s) {
            const int c = s / d[2];
            const int k = s % d[2] - p;
            for (int j = -p; j < d[1] - p; ++j) {
                for (int i = -p; i < d[0] - p; ++i) world[i + p] = out.spec.sample_world(c, i, j, k);
                values(world.data(), world.size(), v.data());
                for (int i = -p; i < d[0] - p; ++i) out.at(c, i, j, k) = float(v[i + p]);
            }
            progress.add(1);
        }
    });
}

}  // namespace

Volume resample_function(const Function& f, const LatticeSpec& target, ProgressSink* sink) {
    Volume out(target);
    fill_rows(out, "resample", sink, [&](const Vec3* w, std::size_t n, double* v) {
        for (std::size_t i = 0; i < n; ++i) v[i] = f.value(w[i]);
    });
    out.meta["bccvol:source"] = std::string("function:") + f.name;
    return out;
}

namespace {

void describe(Volume& out, const Volume& src, const Kernel& k) {
    out.frame = src.frame;  // the same box coordinates, so the same scanner map
    auto it = src.meta.find("bccvol:source");
    out.meta["bccvol:source"] = (it != src.meta.end() ? it->second : std::string("volume")) +
                                " reconstructed with " + k.name + " on " + to_string(src.spec.kind) + " " +
                                src.spec.size_string();
}

}  // namespace

Volume resample_volume(const Volume& src, const Kernel& k, const LatticeSpec& target, ProgressSink* sink) {
    if (!separable_applies(src, k)) return resample_volume_pointwise(src, k, target, sink);
    check_lattice(k, src.spec, "the volume");
    Volume out(target);
    Progress progress(sink, "resample", std::uint64_t(target.coset_count()) * target.stored_dims()[2]);
    resample_separable(src, k, out, progress);
    describe(out, src, k);
    return out;
}

Volume resample_volume_pointwise(const Volume& src, const Kernel& k, const LatticeSpec& target, ProgressSink* sink) {
    const Reconstructor rec(src, k, Form::PP);
    Volume out(target);
    fill_rows(out, "resample", sink, rec);
    describe(out, src, k);
    return out;
}

void add_white_noise(Volume& v, double sigma, std::uint64_t seed) {
    if (!(sigma >= 0) || !std::isfinite(sigma))
        throw UsageError("noise sigma: expected a finite number >= 0, given " + std::to_string(sigma));
    const std::size_t n = v.coset[0].size();
    for (int c = 0; c < v.spec.coset_count(); ++c)
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t j = r.begin(); j != r.end(); ++j)
                v.coset[c][j] = float(v.coset[c][j] + sigma * normal_at(seed, c * n + j));
        });
    v.meta["bccvol:noise"] = "gaussian sigma=" + std::to_string(sigma) + " seed=" + std::to_string(seed);
}

Volume coset_alternating(const LatticeSpec& bcc) {
    if (bcc.kind != LatticeKind::BCC)
        throw UsageError("pattern coset-alternating: expected --lattice bcc, given " + std::string(to_string(bcc.kind)));
    Volume out(bcc);
    std::fill(out.coset[0].begin(), out.coset[0].end(), 1.0f);
    out.meta["bccvol:source"] = "pattern:coset-alternating";
    return out;
}

LatticeSpec size_for_ratio(LatticeKind kind, const Box& box, double target_samples, int pad) {
    if (!(target_samples >= 8)) {
        char given[32];
        std::snprintf(given, sizeof given, "%g", target_samples);
        throw UsageError(std::string("lattice size: expected at least 8 target samples, given ") + given);
    }
    if (target_samples > double(max_samples_in_memory())) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "lattice size: %.4g target samples, but at most %.4g fit: ", target_samples,
                      double(max_samples_in_memory()));
        throw UsageError(msg + memory_budget_text());
    }
    const Vec3 L{box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]};
    // Count as a function of the common step h (doubled-grid step for BCC), then bisect.
    auto size_for = [&](double h) {
        std::array<int, 3> n;
        for (int a = 0; a < 3; ++a) {
            const double intervals = std::max(1.0, std::round(L[a] / h));
            if (kind == LatticeKind::CC)
                n[a] = int(intervals) + 1;
            else if (a < 2)
                n[a] = std::max(2, int(std::round((intervals + 1) / 2)));
            else
                n[a] = std::max(2, 2 * int(std::round((intervals + 1) / 2)));
        }
        return n;
    };
    auto count = [](const std::array<int, 3>& n) { return double(n[0]) * n[1] * n[2]; };
    double lo = 1e-9 * std::max({L[0], L[1], L[2]}), hi = std::max({L[0], L[1], L[2]});
    for (int it = 0; it < 200; ++it) {
        const double mid = std::sqrt(lo * hi);
        if (count(size_for(mid)) > target_samples)
            lo = mid;
        else
            hi = mid;
    }
    // Pick whichever neighbour is closer to the target count.
    auto a = size_for(lo), b = size_for(hi);
    LatticeSpec s;
    s.kind = kind;
    s.box = box;
    s.pad = pad;
    s.size = std::fabs(count(a) - target_samples) < std::fabs(count(b) - target_samples) ? a : b;
    try {
        validate_spec(s);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw UsageError(e.what());  // a requested size (the padding may tip it over), not a bad file
    }
    return s;
}

}  // namespace bcc
