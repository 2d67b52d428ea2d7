// bccvol-bench-reconstruct VOL KERNEL POINTS REPEATS: the C++ block path (reconstruct_cpu:
// the Reconstructor's block evaluators, TBB) over the world points in POINTS (float64
// x y z triples, native byte order), the fastest of REPEATS runs; the baseline that
// scripts/bench_python.py compares the Python module's Volume.reconstruct with.
// Prints one JSON object: points, seconds (the fastest run), ns_per_point, sum (of the values).
#include <bccvol/eval/error_stats.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace bcc;
    if (argc != 5) {
        std::fprintf(stderr, "usage: bccvol-bench-reconstruct VOL KERNEL POINTS.f64 REPEATS\n");
        return 2;
    }
    try {
        const Volume v = read_volume(argv[1]);
        const Kernel& k = find_kernel(argv[2]);
        std::ifstream in(argv[3], std::ios::binary);
        if (!in) throw Error(std::string("cannot read points from '") + argv[3] + "'");
        std::vector<Vec3> x;
        Vec3 p;
        while (in.read(reinterpret_cast<char*>(p.data()), sizeof p)) x.push_back(p);
        const int repeats = std::max(1, std::stoi(argv[4]));
        std::vector<double> out(x.size());
        double best = 1e300;
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            reconstruct_cpu(v, k, Form::PP, x.data(), x.size(), out.data());
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        double sum = 0;
        for (double d : out) sum += d;
        std::printf("{\"points\": %zu, \"seconds\": %.9g, \"ns_per_point\": %.6g, \"sum\": %.17g}\n", x.size(), best,
                    best / double(x.size()) * 1e9, sum);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bccvol-bench-reconstruct: %s\n", e.what());
        return 1;
    }
}
