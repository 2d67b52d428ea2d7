// bccvol-bench-quasi: quasi-interpolation (prefilter --method quasi) against the exact FFT
// prefilter, for every kernel whose registry row names a quasi filter: the white-noise gain
// (sqrt of the sum of squared taps, and measured on Gaussian noise; the FFT's from its
// spectrum and measured the same way), wall time (best of R, the methods alternating, on
// copies of one ML volume) and peak memory (each case in a forked process: its VmHWM over
// the float input's size). One JSON object a line on stdout. Used by scripts/stability.sh;
// by hand:
//   build/bccvol-bench-quasi [--bcc NXxNYxNZ] [--noise-size NXxNYxNZ] [--rounds R]
#include <bccvol/util/json.h>

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace bcc;

namespace {

using Clock = std::chrono::steady_clock;

// One way of making coefficients: the FFT prefilter at the kernel's default epsilon, or
// a quasi filter.
struct Way {
    const Kernel* kernel;
    const QuasiFilter* quasi;  // nullptr: FFT
    std::string name() const { return quasi ? method_string(*quasi) : std::string("fft"); }
    void apply(Volume& v) const {
        if (quasi) {
            quasi_prefilter(v, *kernel, quasi->name);
            return;
        }
        PrefilterOptions o;
        o.epsilon = default_epsilon(*kernel);
        o.boundary = Boundary::Periodic;  // the paper's, whose gain analytic_gain states
        prefilter(v, *kernel, o);
    }
    double analytic_gain(const LatticeSpec& s) const {
        if (quasi) return noise_gain(*quasi);
        PrefilterOptions o;
        o.epsilon = default_epsilon(*kernel);
        o.boundary = Boundary::Periodic;
        return spectrum_stats(*kernel, s.stored_dims(), o).noise_gain;
    }
};

double status_bytes(const char* key) {  // VmRSS, VmHWM from /proc/self/status
    std::ifstream in("/proc/self/status");
    std::string k, rest;
    while (in >> k) {
        if (k == std::string(key) + ":") {
            double kb = 0;
            in >> kb;
            return kb * 1024;
        }
        std::getline(in, rest);
    }
    return 0;
}

// ||c|| / ||f|| over all stored samples, and over those at least `margin` coset indices from
// the stored edge (where no clamped neighbour is read).
std::pair<double, double> gains(const Volume& f, const Volume& c, int margin) {
    const auto n = f.spec.stored_dims();
    double ff = 0, cc = 0, fi = 0, ci = 0;
    for (int s = 0; s < f.spec.coset_count(); ++s)
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    const std::size_t x = (std::size_t(k) * n[1] + j) * n[0] + i;
                    const double a = f.coset[s][x], b = c.coset[s][x];
                    ff += a * a;
                    cc += b * b;
                    if (std::min({i, j, k, n[0] - 1 - i, n[1] - 1 - j, n[2] - 1 - k}) >= margin) fi += a * a, ci += b * b;
                }
    return {std::sqrt(cc / ff), std::sqrt(ci / fi)};
}

// The peak resident set of resampling ML onto `spec` and applying m once, in a fresh process.
double peak_in_child(const LatticeSpec& spec, const Way& m) {
    int fd[2];
    if (pipe(fd) != 0) std::abort();
    const pid_t pid = fork();
    if (pid == 0) {
        const double rss0 = status_bytes("VmRSS");
        Volume v = resample_function(find_function("ml"), spec);
        m.apply(v);
        const double peak = status_bytes("VmHWM") - rss0;
        _exit(write(fd[1], &peak, sizeof peak) == ssize_t(sizeof peak) ? 0 : 1);
    }
    double peak = 0;
    const bool ok = read(fd[0], &peak, sizeof peak) == ssize_t(sizeof peak);
    int status = 0;
    waitpid(pid, &status, 0);
    close(fd[0]);
    close(fd[1]);
    if (!ok || status != 0) {
        std::fprintf(stderr, "bccvol-bench-quasi: the %s peak-memory case failed\n", m.name().c_str());
        std::exit(1);
    }
    return peak;
}

}  // namespace

int main(int argc, char** argv) {
    std::string size = "203x203x406", noise_size = "31x31x62";
    int rounds = 5;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--bcc") && i + 1 < argc)
            size = argv[++i];
        else if (!std::strcmp(argv[i], "--noise-size") && i + 1 < argc)
            noise_size = argv[++i];
        else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
            rounds = std::max(1, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: bccvol-bench-quasi [--bcc NXxNYxNZ] [--noise-size NXxNYxNZ] [--rounds R]\n");
            return 2;
        }
    }
    const LatticeSpec spec = parse_lattice_size(LatticeKind::BCC, size, Box{}, 0);
    const LatticeSpec nspec = parse_lattice_size(LatticeKind::BCC, noise_size, Box{}, 0);
    const Function& ml = find_function("ml");
    std::vector<std::vector<Way>> cases;  // per kernel: the FFT, then its quasi filters
    for (const Kernel& k : kernels()) {
        const auto filters = quasi_filters_of(k);
        if (filters.empty()) continue;
        cases.push_back({{&k, nullptr}});
        for (const QuasiFilter* f : filters) cases.back().push_back({&k, f});
    }
    // The forked peak-memory cases first: a child forked after the parent has run TBB work
    // inherits a thread pool without its threads and hangs.
    std::vector<std::vector<double>> peaks;
    for (const auto& ways : cases) {
        peaks.emplace_back();
        for (const Way& w : ways) peaks.back().push_back(peak_in_child(spec, w));
    }
    for (std::size_t kc = 0; kc < cases.size(); ++kc) {
        const std::vector<Way>& ways = cases[kc];
        const Kernel& k = *ways[0].kernel;

        // White noise, sigma 1, through each method.
        Volume noise(nspec);
        add_white_noise(noise, 1.0, 7);
        for (const Way& m : ways) {
            Volume c = noise;
            m.apply(c);
            const auto [all, interior] = gains(noise, c, 1);
            JsonObject o;
            o.add("case", "noise").add("kernel", k.name).add("method", m.name()).add("size", nspec.size_string());
            o.add("analytic", m.analytic_gain(nspec)).add("measured", all).add("measured_interior", interior);
            std::printf("%s\n", o.str().c_str());
        }

        // Time: best of `rounds`, the methods alternating, each on a fresh copy of the samples.
        const Volume src = resample_function(ml, spec);
        std::vector<double> best(ways.size(), 1e300);
        for (int r = 0; r < rounds; ++r)
            for (std::size_t i = 0; i < ways.size(); ++i) {
                Volume v = src;
                const auto t0 = Clock::now();
                ways[i].apply(v);
                best[i] = std::min(best[i], std::chrono::duration<double>(Clock::now() - t0).count());
            }
        const double input = double(spec.stored_count()) * sizeof(float);
        for (std::size_t i = 0; i < ways.size(); ++i) {
            const double peak = peaks[kc][i];
            JsonObject o;
            o.add("case", "time").add("kernel", k.name).add("method", ways[i].name()).add("size", spec.size_string());
            o.add("samples", (unsigned long long)spec.sample_count()).add("rounds", rounds);
            o.add("threads", int(std::thread::hardware_concurrency())).add("seconds", best[i]);
            o.add("fft_seconds", best[0]).add("ratio_to_fft", best[i] / best[0]);
            o.add("peak_bytes", peak).add("input_bytes", input).add("peak_over_input", peak / input);
            std::printf("%s\n", o.str().c_str());
        }
    }
    return 0;
}
