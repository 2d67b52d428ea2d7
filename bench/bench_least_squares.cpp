// bccvol-bench-least-squares: the exact separable least-squares solve
// (lib/resample/least_squares_separable.h) of a tensor kernel's coefficients on a CC target
// fitted to a CC scan over eval --reference's region (the target's box less eval's default
// margin for the kernel, the scan's grid points inside it), written with the kernel's
// coefficient label so that `bccvol eval OUT --kernel K --reference SCAN` measures it. The
// peer bench (scripts/bench_splineops.py) drives it until resample has --filter least-squares.
//   build/bccvol-bench-least-squares SCAN --kernel K --samples-ratio R [--lambda L] -o OUT
//   build/bccvol-bench-least-squares --applies K   (prints true or false: whether the exact
//   separable solve serves kernel K onto a CC target, decided by the registry's tensor profile)
// One JSON object on stdout: the target, the region's points, the solve's residual and its
// wall and CPU seconds (the solve only; reading and writing excluded).
#include <bccvol/util/json.h>

#include <bccvol/eval/reference_error.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/resample/least_squares_separable.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

using namespace bcc;

int main(int argc, char** argv) {
    std::string scan_path, kernel = "cc-tricubic", out_path;
    double ratio = 0.5, lambda = 0;
    if (argc == 3 && std::strcmp(argv[1], "--applies") == 0) {
        try {
            const Kernel& k = find_kernel(argv[2]);
            Volume probe(parse_lattice_size(LatticeKind::CC, "2", Box{}, 0));
            std::printf("%s\n", separable_least_squares_applies(probe, k, probe.spec, false) ? "true" : "false");
            return 0;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "bccvol-bench-least-squares: %s\n", e.what());
            return 1;
        }
    }
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s: expected a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--kernel") kernel = next();
        else if (a == "--samples-ratio") ratio = std::atof(next().c_str());
        else if (a == "--lambda") lambda = std::atof(next().c_str());
        else if (a == "-o") out_path = next();
        else if (scan_path.empty() && a[0] != '-') scan_path = a;
        else {
            std::fprintf(stderr, "unexpected argument '%s'; expected SCAN --kernel K --samples-ratio R [--lambda L] -o OUT\n",
                         a.c_str());
            return 2;
        }
    }
    if (scan_path.empty() || out_path.empty()) {
        std::fprintf(stderr, "usage: bccvol-bench-least-squares SCAN --kernel K --samples-ratio R [--lambda L] -o OUT\n");
        return 2;
    }
    try {
        const Volume scan = read_volume(scan_path);
        const Kernel& k = find_kernel(kernel);
        const LatticeSpec target = size_for_ratio(LatticeKind::CC, scan.spec.box, ratio * double(scan.spec.sample_count()), 0);
        // eval --reference's region: its default margin, then the scan's points inside,
        // faces included, with the tolerance of reference_error.cpp's index_range.
        const double margin = default_margin(k, target, scan.spec);
        const Box region = inner_box(target.box, margin);
        std::array<int, 3> lo, hi;
        std::uint64_t points = 1;
        for (int a = 0; a < 3; ++a) {
            const double h = scan.spec.step()[a];
            lo[a] = std::max(-scan.spec.pad, int(std::ceil((region.lo[a] - scan.spec.box.lo[a]) / h - 1e-9)));
            hi[a] = std::min(scan.spec.size[a] - 1 + scan.spec.pad,
                             int(std::floor((region.hi[a] - scan.spec.box.lo[a]) / h + 1e-9)));
            points *= std::uint64_t(std::max(0, hi[a] - lo[a] + 1));
        }
        const auto wall0 = std::chrono::steady_clock::now();
        const std::clock_t cpu0 = std::clock();
        SeparableLeastSquaresReport report;
        Volume out = least_squares_separable(scan, k, target, lo, hi, nullptr, lambda, &report);
        const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        out.holds = Holds::coefficients(k.name, UnknownMethod{});
        out.meta["bccvol:source"] = "least squares for " + std::string(k.name) + " (exact separable solve) of " + scan_path;
        write_volume(out, out_path);
        JsonObject j;
        j.add("kernel", k.name)
            .add("size", target.size_string())
            .add("margin", margin)
            .add("points", (unsigned long long)points)
            .add("lambda", lambda)
            .add("residual_rms", report.residual_rms)
            .add("relative_normal_residual", report.relative_normal_residual)
            .add("solve_seconds", wall)
            .add("solve_cpu_seconds", cpu);
        std::printf("%s\n", j.str().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bccvol-bench-least-squares: %s\n", e.what());
        return 1;
    }
    return 0;
}
