// bccvol-bench: evaluations per second of every kernel and form, in one run, so that the
// ratios (pp-form vs B-form, block path vs one point at a time, box spline vs CC B-spline)
// compare like with like on a shared, noisy machine. Forms of a kernel are timed
// alternately, best of several rounds, in the thread's CPU time (a shared machine's other
// jobs stretch the wall clock, not this).
#include <bccvol/eval/error_stats.h>
#include <bccvol/functions/function.h>
#include <bccvol/kernels/reconstructor.h>
#include <bccvol/resample/resample.h>

#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace bcc;

namespace {

double cpu_seconds() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

// One point at a time: the scalar evaluator through its function pointer.
double time_evals(const Reconstructor& rec, const std::vector<Vec3>& pts, double* sink) {
    const double t0 = cpu_seconds();
    double s = 0;
    for (const Vec3& p : pts) s += rec(p);
    *sink += s;
    return cpu_seconds() - t0;
}

// The block path, as eval and resample call it (world points in, values out).
double time_block(const Reconstructor& rec, const std::vector<Vec3>& pts, std::vector<double>& out, double* sink) {
    const double t0 = cpu_seconds();
    rec(pts.data(), pts.size(), out.data());
    double s = 0;
    for (double v : out) s += v;
    *sink += s;
    return cpu_seconds() - t0;
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t n = 200000;
    int rounds = 5;
    bool json = false;
    const char* json_out = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--points") && i + 1 < argc)
            n = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc)
            rounds = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--json"))
            json = true;
        else if (!std::strcmp(argv[i], "--json-out") && i + 1 < argc)
            json_out = argv[++i];
        else {
            std::fprintf(stderr, "usage: bccvol-bench [--points N] [--rounds R] [--json] [--json-out FILE]\n");
            return 2;
        }
    }
    const Function& ml = find_function("ml");
    const Volume cc = resample_function(ml, parse_lattice_size(LatticeKind::CC, "40", Box{}, 4));
    const Volume bcc = resample_function(ml, parse_lattice_size(LatticeKind::BCC, "31x31x62", Box{}, 4));
    std::vector<Vec3> pts(n);
    for (std::size_t j = 0; j < n; ++j) pts[j] = eval_point(7, j, ml.box);

    std::map<std::string, double> eps;  // "kernel/form" -> evaluations per second (1 thread)
    double sink = 0;
    std::vector<double> out(n);
    if (!json)
        std::printf("single thread (CPU time), %zu points, best of %d rounds, ML on CC 40^3 / BCC 31x31x62\n", n,
                    rounds);
    for (const Kernel& k : kernels()) {
        const Volume& v = k.lattice == LatticeKind::CC ? cc : bcc;
        const Reconstructor pp(v, k, Form::PP), b(v, k, Form::B);
        double best_pp = 1e300, best_block = 1e300, best_b = 1e300;
        for (int r = 0; r < rounds; ++r) {
            best_pp = std::min(best_pp, time_evals(pp, pts, &sink));
            best_block = std::min(best_block, time_block(pp, pts, out, &sink));
            best_b = std::min(best_b, time_evals(b, pts, &sink));
        }
        eps[std::string(k.name) + "/pp"] = n / best_pp;
        eps[std::string(k.name) + "/pp-block"] = n / best_block;
        eps[std::string(k.name) + "/b"] = n / best_b;
        if (!json)
            std::printf("  %-14s pp %7.1f ns   pp block %7.1f ns (%s)   b %8.1f ns   block/pp %5.2fx   pp/b %5.2fx\n",
                        k.name, 1e9 * best_pp / n, 1e9 * best_block / n, k.pp_block ? "own " : "loop",
                        1e9 * best_b / n, best_pp / best_block, best_b / best_pp);
    }

    // The eval command itself: 1e5 points, the costliest pp-form per point, all threads.
    const Kernel* slowest = &kernels()[0];
    for (const Kernel& k : kernels())
        if (eps[std::string(k.name) + "/pp"] < eps[std::string(slowest->name) + "/pp"]) slowest = &k;
    const Volume& sv = slowest->lattice == LatticeKind::CC ? cc : bcc;
    EvalOptions o;
    o.samples = 100000;
    double eval_secs = 1e300;
    for (int r = 0; r < rounds; ++r) eval_secs = std::min(eval_secs, eval_cpu(sv, *slowest, ml, o).seconds);

    // Ratios within this run: pp/B per kernel, and each BCC kernel's pp-form against the
    // pp-form of the CC kernel the registry pairs it with.
    std::vector<std::pair<std::string, double>> ratios;
    for (const Kernel& k : kernels()) {
        const std::string n = k.name;
        ratios.push_back({n + " pp/b", eps[n + "/pp"] / eps[n + "/b"]});
        ratios.push_back({n + " pp block / pp", eps[n + "/pp-block"] / eps[n + "/pp"]});
        if (*k.cc_counterpart)
            ratios.push_back({n + " pp / " + k.cc_counterpart + " pp", eps[n + "/pp"] / eps[std::string(k.cc_counterpart) + "/pp"]});
    }
    auto write_json = [&](std::FILE* f) {
        std::fprintf(f, "{");
        for (const auto& [key, v] : eps) std::fprintf(f, "\"%s\": %.6g, ", key.c_str(), v);
        std::fprintf(f, "\"ratios\": {");
        for (std::size_t i = 0; i < ratios.size(); ++i)
            std::fprintf(f, "%s\"%s\": %.4g", i ? ", " : "", ratios[i].first.c_str(), ratios[i].second);
        std::fprintf(f, "}, \"eval_kernel\": \"%s\", \"eval_1e5_seconds\": %.4g}\n", slowest->name, eval_secs);
    };
    if (json_out) {
        std::FILE* f = std::fopen(json_out, "w");
        if (!f) {
            std::fprintf(stderr, "bccvol-bench: cannot write '%s'\n", json_out);
            return 1;
        }
        write_json(f);
        std::fclose(f);
    }
    if (json) {
        write_json(stdout);
    } else {
        std::printf("ratios (same run; speed, higher is faster):\n");
        for (const auto& [key, v] : ratios) std::printf("  %-36s %6.2fx\n", key.c_str(), v);
        std::printf("eval 1e5 points, %s pp, all threads: %.3f s\n", slowest->name, eval_secs);
    }
    return sink == 12345.678 ? 1 : 0;  // keep the sums alive
}
