#include <bccvol/eval/error_stats.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/random.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace bcc {

namespace {

void check_bins(int bins) {
    if (bins < 1 || bins > 10000) throw UsageError("profile: expected 1..10000 bins, given " + std::to_string(bins));
}

}  // namespace

Vec3 eval_point(std::uint64_t seed, std::uint64_t j, const Box& box) {
    const std::uint64_t base = splitmix64(seed ^ 0x5bd1e995ULL) + 3 * j;
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = box.lo[a] + (box.hi[a] - box.lo[a]) * unit_double(splitmix64(base + a));
    return p;
}

EvalPoints eval_points(const Function& f, const EvalOptions& opt) {
    if (opt.samples < 2 || opt.samples > 100000000ULL)
        throw UsageError("samples: expected 2..100000000, given " + std::to_string(opt.samples));
    // The points, their truths and the reconstructions (3 + 1 + 1 doubles), before any is
    // made (issue 17: -n 1e8 took 3.94 GB past --max-memory).
    require_memory(40.0 * double(opt.samples), "eval -n " + std::to_string(opt.samples),
                   "40 B a point: the point, its truth and its reconstruction");
    const std::size_t n = opt.samples;
    EvalPoints pts{std::vector<Vec3>(n), std::vector<double>(n)};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t j = r.begin(); j != r.end(); ++j) {
            pts.x[j] = eval_point(opt.seed, j, f.box);
            pts.truth[j] = f.value(pts.x[j]);
        }
    });
    return pts;
}

EvalResult error_statistics(const std::vector<double>& truth, const std::vector<double>& recon, double seconds) {
    const std::size_t n = truth.size();
    double s1 = 0, s1sq = 0, s2 = 0, s2sq = 0, mx = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const double e = std::fabs(truth[j] - recon[j]);
        if (!std::isfinite(e)) throw Error("eval: non-finite reconstruction at point " + std::to_string(j));
        const double e2 = e * e;
        s1 += e;
        s1sq += e2;
        s2 += e2;
        s2sq += e2 * e2;
        mx = std::max(mx, e);
    }
    EvalResult res;
    res.samples = n;
    res.l1_mean = s1 / n;
    res.l2_mean = s2 / n;
    // Population standard deviation, as the paper's sqrt(sigma_i) = sqrt(E[e_i^2] - mu_i^2).
    res.l1_std = std::sqrt(std::max(0.0, s1sq / n - res.l1_mean * res.l1_mean));
    res.l2_std = std::sqrt(std::max(0.0, s2sq / n - res.l2_mean * res.l2_mean));
    res.max_error = mx;
    res.seconds = seconds;
    res.evals_per_second = seconds > 0 ? n / seconds : 0;
    return res;
}

void reconstruct_cpu(const Volume& v, const Kernel& k, Form form, const Vec3* x, std::size_t n, double* out,
                     double* seconds) {
    const Reconstructor rec(v, k, form);
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        rec(x + r.begin(), r.size(), out + r.begin());  // the block path
    });
    if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<double> reconstruct_cpu(const Volume& v, const Kernel& k, Form form, const std::vector<Vec3>& x,
                                    double* seconds) {
    std::vector<double> recon(x.size());
    reconstruct_cpu(v, k, form, x.data(), x.size(), recon.data(), seconds);
    return recon;
}

EvalResult eval_cpu(const Volume& v, const Kernel& k, const Function& f, const EvalOptions& opt) {
    if (opt.profile_bins != 0) check_bins(opt.profile_bins);  // before any work
    const EvalPoints pts = eval_points(f, opt);
    double secs = 0;
    const std::vector<double> recon = reconstruct_cpu(v, k, opt.form, pts.x, &secs);
    EvalResult res = error_statistics(pts.truth, recon, secs);
    if (opt.profile_bins > 0) res.profile = error_profile(pts, recon, f.box, opt.profile_bins);
    return res;
}

std::vector<ProfileBin> error_profile(const EvalPoints& pts, const std::vector<double>& recon, const Box& box,
                                      int bins) {
    check_bins(bins);
    double half = 0.5 * (box.hi[0] - box.lo[0]);
    for (int a = 1; a < 3; ++a) half = std::min(half, 0.5 * (box.hi[a] - box.lo[a]));
    std::vector<ProfileBin> out(bins);
    std::vector<double> s1(bins, 0.0), s2(bins, 0.0);
    for (std::size_t j = 0; j < pts.x.size(); ++j) {
        double d = half;
        for (int a = 0; a < 3; ++a) d = std::min({d, pts.x[j][a] - box.lo[a], box.hi[a] - pts.x[j][a]});
        // Points outside the box (d < 0) count in the first bin, the centre in the last.
        const int b = std::clamp(int(std::floor(d / half * bins)), 0, bins - 1);
        const double e = std::fabs(pts.truth[j] - recon[j]);
        s1[b] += e;
        s2[b] += e * e;
        ++out[b].points;
    }
    for (int b = 0; b < bins; ++b) {
        out[b].distance_lo = half * b / bins;
        out[b].distance_hi = half * (b + 1) / bins;
        if (out[b].points) {
            out[b].l1_mean = s1[b] / out[b].points;
            out[b].l2_mean = s2[b] / out[b].points;
        }
    }
    return out;
}

}  // namespace bcc
