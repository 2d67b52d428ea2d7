// bccvol-bench-prefilter: prefilter wall time, in double and in single precision, as a ratio
// to one double FFTW r2c + c2r round trip of the same number of samples; peak memory as a
// multiple of the input's float size; the single result's relative difference from the
// double one; on a CC and a BCC volume of (nearly) the same sample count. Then what single
// precision changes in Table 4 per kernel (the prefilter_precision trait). Run by
// scripts/bench.sh (make bench); notes in docs/results/2026-12-19-prefilter.md.
#include <bccvol/eval/precision_loss.h>
#include <bccvol/functions/function.h>
#include <bccvol/prefilter/bcc_shear.h>
#include <bccvol/prefilter/real_grid.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace bcc;

namespace {

using Clock = std::chrono::steady_clock;

bool g_measure = false;  // --measure: every plan, the round trip's too, measured (wisdom)

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Bytes from /proc/self/status ("VmRSS", "VmHWM": current and peak resident set).
double status_bytes(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string k;
    double kb = 0;
    std::string unit;
    while (in >> k) {
        if (k == std::string(key) + ":") {
            in >> kb;
            return kb * 1024;
        }
        std::getline(in, unit);
    }
    return 0;
}

struct Result {
    double prefilter_s = 1e300, stats_s = 1e300, fft_s = 1e300, peak_bytes = 0, input_bytes = 0;
    std::uint64_t stored = 0;
    double max_rel = 0, rms_rel = 0;  // difference(): single vs double coefficients
    double transforms_s = 1e300;      // the prefilter's own FFTs alone, in its precision
};

// The transforms a periodic prefilter runs, alone, in precision T: forward and inverse of
// its one grid (CC: the volume's; BCC: the sheared grid, or where no shear fits, each of
// the two cosets: bcc_shear.h). What the prefilter cannot beat.
template <class T>
double time_transforms(const LatticeSpec& spec, std::vector<RealGridT<T>>& g) {
    if (g.empty()) {
        const std::optional<BccShear> sh =
            spec.kind == LatticeKind::BCC ? bcc_shear(spec.stored_dims()) : std::nullopt;
        for (int c = 0; c < (sh ? 1 : spec.coset_count()); ++c) g.emplace_back(sh ? sh->grid() : spec.stored_dims());
        for (auto& x : g) {
            x.forward();  // plans
            x.inverse();
        }
    }
    const auto t0 = Clock::now();
    for (auto& x : g) x.forward();
    for (auto& x : g) x.inverse();
    return seconds_since(t0);
}

// Prefilter and the round trip are timed alternately, best of `rounds`, which keeps the
// ratio fair on a shared machine. The round trip is double, whatever o.precision: the
// one yardstick for both.
Result bench(const LatticeSpec& spec, const Kernel& k, const PrefilterOptions& o, int rounds) {
    const double rss0 = status_bytes("VmRSS");
    Volume v = resample_function(find_function("ml"), spec);
    Result r;
    r.stored = spec.stored_count();
    r.input_bytes = double(r.stored) * sizeof(float);
    auto t0 = Clock::now();
    PrefilterOptions first = o;
    first.measure_fft = g_measure;
    prefilter(v, k, first);  // also plans (--measure: measured, the wisdom kept)
    r.peak_bytes = status_bytes("VmHWM") - rss0;
    // One CC grid of the same sample count (BCC: the paper-notation size as CC dims).
    const std::array<int, 3> rt = spec.kind == LatticeKind::CC ? spec.stored_dims() : spec.size;
    if (g_measure) measure_fft<double>(rt, nullptr, nullptr);
    RealGrid g(rt);
    g.forward();  // plans
    g.inverse();
    std::vector<RealGrid> own_d;
    std::vector<RealGridF> own_s;
    const bool fft = o.boundary == Boundary::Periodic;
    for (int i = 0; i < rounds; ++i) {
        if (fft)
            r.transforms_s = std::min(r.transforms_s, o.precision == Precision::Single ? time_transforms(spec, own_s)
                                                                                       : time_transforms(spec, own_d));
        t0 = Clock::now();
        prefilter(v, k, o);
        r.prefilter_s = std::min(r.prefilter_s, seconds_since(t0));
        t0 = Clock::now();
        g.forward();
        g.inverse();
        r.fft_s = std::min(r.fft_s, seconds_since(t0));
        t0 = Clock::now();
        spectrum_stats(k, spec.stored_dims(), o);
        r.stats_s = std::min(r.stats_s, seconds_since(t0));
    }
    return r;
}

// The single coefficients against the double ones on the same volume: max |c_s - c_d| and
// the RMS of c_s - c_d, relative to the double coefficients' max |c| and RMS.
Result difference(const LatticeSpec& spec, const Kernel& k, PrefilterOptions o) {
    const Volume f = resample_function(find_function("ml"), spec);
    Volume d = f, s = f;
    o.precision = Precision::Double;
    prefilter(d, k, o);
    o.precision = Precision::Single;
    prefilter(s, k, o);
    double max_diff = 0, max_c = 0, sum_diff2 = 0, sum_c2 = 0;
    for (int c = 0; c < spec.coset_count(); ++c)
        for (std::size_t i = 0; i < d.coset[c].size(); ++i) {
            const double cd = d.coset[c][i], e = double(s.coset[c][i]) - cd;
            max_diff = std::max(max_diff, std::fabs(e));
            max_c = std::max(max_c, std::fabs(cd));
            sum_diff2 += e * e;
            sum_c2 += cd * cd;
        }
    Result r;
    r.max_rel = max_diff / max_c;
    r.rms_rel = std::sqrt(sum_diff2 / sum_c2);
    return r;
}

// In a fresh process (fork), so that the peak is this case's alone.
template <class Fn>
Result in_child(const char* what, Fn&& fn) {
    int fd[2];
    if (pipe(fd) != 0) std::abort();
    const pid_t pid = fork();
    if (pid == 0) {
        const Result r = fn();
        const bool ok = write(fd[1], &r, sizeof r) == ssize_t(sizeof r);
        _exit(ok ? 0 : 1);
    }
    Result r;
    const bool ok = read(fd[0], &r, sizeof r) == ssize_t(sizeof r);
    int status = 0;
    waitpid(pid, &status, 0);
    close(fd[0]);
    close(fd[1]);
    if (!ok || status != 0) {
        std::fprintf(stderr, "bccvol-bench-prefilter: %s case failed\n", what);
        std::exit(1);
    }
    return r;
}

void print(const std::string& what, const Kernel& k, const PrefilterOptions& o, const Result& r) {
    std::printf("%-22s %-13s %-6s eps %-4g %6.3f s (stats %5.3f s), round trip %6.3f s: %4.2fx;"
                " peak %4.0f MiB = %4.2fx the float input (%.1f B/sample)\n",
                what.c_str(), k.name, to_string(o.precision), o.epsilon, r.prefilter_s, r.stats_s, r.fft_s,
                r.prefilter_s / r.fft_s, r.peak_bytes / 1048576, r.peak_bytes / r.input_bytes,
                r.peak_bytes / double(r.stored));
    if (r.transforms_s < 1e300)
        std::printf("%-22s %-13s %-6s its own transforms alone %6.3f s: %4.2fx the round trip\n", "", k.name,
                    to_string(o.precision), r.transforms_s, r.transforms_s / r.fft_s);
}

}  // namespace

int main(int argc, char** argv) {
    std::string cc = "256", bcc = "203x203x406";
    int rounds = 3;
    bool table4 = true;
    std::string only;  // --kernel: that kernel alone
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--cc") && i + 1 < argc)
            cc = argv[++i];
        else if (!std::strcmp(argv[i], "--bcc") && i + 1 < argc)
            bcc = argv[++i];
        else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
            rounds = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--no-table4"))
            table4 = false;
        else if (!std::strcmp(argv[i], "--measure"))
            g_measure = true;
        else if (!std::strcmp(argv[i], "--kernel") && i + 1 < argc)
            only = find_kernel(argv[++i]).name;
        else {
            std::fprintf(stderr, "usage: bccvol-bench-prefilter [--cc N] [--bcc NXxNYxNZ] [--rounds R] [--kernel K] [--no-table4] [--measure]\n");
            return 2;
        }
    }
    const LatticeSpec cs = parse_lattice_size(LatticeKind::CC, cc, Box{}, 0);
    const LatticeSpec bs = parse_lattice_size(LatticeKind::BCC, bcc, Box{}, 0);
    std::printf("prefilter: ML, CC %s (%llu samples, %.0f MiB as float) and BCC %s (%llu samples, %.0f MiB), best of "
                "%d, %u hardware threads; round trip = one double FFTW r2c + c2r of the same sample count; plans: %s\n",
                cs.size_string().c_str(), (unsigned long long)cs.sample_count(), cs.stored_count() * 4.0 / 1048576,
                bs.size_string().c_str(), (unsigned long long)bs.sample_count(), bs.stored_count() * 4.0 / 1048576,
                rounds, std::thread::hardware_concurrency(),
                g_measure ? "FFTW_MEASURE for both (wisdom kept in $XDG_CACHE_HOME/bccvol)"
                          : "FFTW_ESTIMATE (with any wisdom in $XDG_CACHE_HOME/bccvol)");

    // Every kernel a prefilter serves, on its lattice, in both precisions; mirror too where
    // the kernel has it. Each case in its own process.
    double per_sample[2] = {0, 0};  // BCC, by precision
    for (const Kernel& k : kernels()) {
        if (k.interpolating || (!only.empty() && only != k.name)) continue;
        const bool on_bcc = k.lattice == LatticeKind::BCC;
        const LatticeSpec& spec = on_bcc ? bs : cs;
        for (Boundary b : {Boundary::Periodic, Boundary::Mirror}) {
            if (b == Boundary::Mirror && !k.mirror_boundary) continue;
            PrefilterOptions o;
            o.epsilon = b == Boundary::Mirror ? 0.0 : default_epsilon(k);
            o.boundary = b;
            const std::string what =
                std::string(on_bcc ? "BCC " : "CC ") + spec.size_string() + (on_bcc ? "" : std::string(" ") + to_string(b));
            double time[2] = {0, 0};
            for (Precision p : {Precision::Double, Precision::Single}) {
                o.precision = p;
                const Result r = in_child(k.name, [&] { return bench(spec, k, o, rounds); });
                print(what, k, o, r);
                time[int(p)] = r.prefilter_s;
                if (on_bcc) per_sample[int(p)] = std::max(per_sample[int(p)], r.peak_bytes / double(r.stored));
            }
            const Result d = in_child(k.name, [&] { return difference(spec, k, o); });
            std::printf("%-22s %-13s single / double time %.2fx; coefficients differ by %.2e (max) %.2e (RMS), "
                        "relative to max |c|, RMS c\n",
                        "", k.name, time[1] / time[0], d.max_rel, d.rms_rel);
        }
    }
    // Largest nx x nx x 2nx BCC volume whose measured per-sample peak fits in 24 GiB.
    const double budget = 24.0 * 1024 * 1024 * 1024;
    for (Precision p : {Precision::Double, Precision::Single}) {
        if (per_sample[int(p)] == 0) continue;  // no BCC case ran
        const double samples = budget / per_sample[int(p)];
        const int n = int(std::cbrt(samples / 2));
        std::printf("24 GiB at %.1f B/sample (%s): %.3g BCC samples, e.g. %dx%dx%d (%.3g samples)\n",
                    per_sample[int(p)], to_string(p), samples, n, n, 2 * n, 2.0 * n * n * n);
    }
    if (!table4) return 0;
    // What single precision changes in the paper's Table 4: the registry's trait.
    std::printf("Table 4 (ML, CC 40^3 / BCC 31x31x62, 100000 points), single vs double prefilter, max relative "
                "difference over mu_1, sqrt(sigma_1), mu_2, sqrt(sigma_2) (bound %g):\n",
                kTable4PrecisionBound);
    for (const Kernel& k : kernels()) {
        if (k.interpolating || (!only.empty() && only != k.name)) continue;
        double worst = 0;
        std::printf("  %-13s", k.name);
        for (const PrecisionLoss& l : table4_precision_loss(k)) {
            std::printf("  pad %d: %.2e", l.pad, l.max_relative);
            worst = std::max(worst, l.max_relative);
        }
        std::printf("  -> %s (registry: %s)\n", worst <= kTable4PrecisionBound ? "single" : "double",
                    to_string(k.prefilter_precision));
    }
    return 0;
}
