// bccvol-bench-prefilter: prefilter wall time as a ratio to one FFTW r2c + c2r round trip
// of the same number of samples, and peak memory as a multiple of the input's float size,
// on a CC and a BCC volume of (nearly) the same sample count. Run by hand; results in
// bench/bench_prefilter.md.
#include <functions/function.h>
#include <prefilter/prefilter.h>
#include <resample/resample.h>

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
};

// In a fresh process (fork), so that the peak is this case's alone. Prefilter and the
// round trip are timed alternately, best of `rounds`, which keeps the ratio fair on a
// shared machine.
Result bench(const LatticeSpec& spec, const Kernel& k, const PrefilterOptions& o, int rounds) {
    const double rss0 = status_bytes("VmRSS");
    Volume v = resample_function(find_function("ml"), spec, true);
    Result r;
    r.stored = spec.stored_count();
    r.input_bytes = double(r.stored) * sizeof(float);
    auto t0 = Clock::now();
    prefilter(v, k, o);  // also plans
    r.peak_bytes = status_bytes("VmHWM") - rss0;
    // One CC grid of the same sample count (BCC: the paper-notation size as CC dims).
    RealGrid g(spec.kind == LatticeKind::CC ? spec.stored_dims() : spec.size);
    g.forward();  // plans
    g.inverse();
    for (int i = 0; i < rounds; ++i) {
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

Result bench_in_child(const LatticeSpec& spec, const Kernel& k, const PrefilterOptions& o, int rounds) {
    int fd[2];
    if (pipe(fd) != 0) std::abort();
    const pid_t pid = fork();
    if (pid == 0) {
        const Result r = bench(spec, k, o, rounds);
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
        std::fprintf(stderr, "bccvol-bench-prefilter: %s case failed\n", k.name);
        std::exit(1);
    }
    return r;
}

void print(const std::string& what, const Kernel& k, const PrefilterOptions& o, const Result& r) {
    std::printf("%-24s %-12s eps %-4g %7.3f s  (stats pass %5.3f s)  FFT round trip %6.3f s  ratio %4.2fx\n",
                what.c_str(), k.name, o.epsilon, r.prefilter_s, r.stats_s, r.fft_s, r.prefilter_s / r.fft_s);
    std::printf("%-24s peak %4.0f MiB = %4.2fx the input's %3.0f MiB as float (%.1f B/sample)\n", "",
                r.peak_bytes / 1048576, r.peak_bytes / r.input_bytes, r.input_bytes / 1048576,
                r.peak_bytes / double(r.stored));
}

}  // namespace

int main(int argc, char** argv) {
    std::string cc = "256", bcc = "203x203x406";
    int rounds = 3;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--cc") && i + 1 < argc)
            cc = argv[++i];
        else if (!std::strcmp(argv[i], "--bcc") && i + 1 < argc)
            bcc = argv[++i];
        else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
            rounds = std::max(1, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: bccvol-bench-prefilter [--cc N] [--bcc NXxNYxNZ] [--rounds R]\n");
            return 2;
        }
    }
    const LatticeSpec cs = parse_lattice_size(LatticeKind::CC, cc, Box{}, 0);
    const LatticeSpec bs = parse_lattice_size(LatticeKind::BCC, bcc, Box{}, 0);
    std::printf("ML, CC %s (%llu samples) and BCC %s (%llu samples), best of %d, %u hardware threads\n",
                cs.size_string().c_str(), (unsigned long long)cs.sample_count(), bs.size_string().c_str(),
                (unsigned long long)bs.sample_count(), rounds, std::thread::hardware_concurrency());

    // Every kernel a prefilter serves, on its lattice; mirror too where the kernel has it.
    double per_sample = 0;
    for (const Kernel& k : kernels()) {
        if (k.interpolating) continue;
        const bool bcc = k.lattice == LatticeKind::BCC;
        const LatticeSpec& spec = bcc ? bs : cs;
        for (Boundary b : {Boundary::Periodic, Boundary::Mirror}) {
            if (b == Boundary::Mirror && !k.mirror_boundary) continue;
            PrefilterOptions o;
            o.epsilon = b == Boundary::Mirror ? 0.0 : default_epsilon(k);
            o.boundary = b;
            const Result r = bench_in_child(spec, k, o, rounds);
            print(std::string(bcc ? "BCC " : "CC ") + spec.size_string() + (bcc ? "" : std::string(" ") + to_string(b)),
                  k, o, r);
            if (bcc) per_sample = std::max(per_sample, r.peak_bytes / double(r.stored));
        }
    }
    // Largest nx x nx x 2nx BCC volume whose measured per-sample peak fits in 24 GiB.
    const double budget = 24.0 * 1024 * 1024 * 1024;
    const double samples = budget / per_sample;
    int n = int(std::cbrt(samples / 2));
    std::printf("24 GiB at %.1f B/sample: %.3g BCC samples, e.g. %dx%dx%d (%.3g samples)\n", per_sample, samples, n, n,
                2 * n, 2.0 * n * n * n);
    return 0;
}
