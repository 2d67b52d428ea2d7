// bccvol-float32-loss: what storing prefilter coefficients as float32 costs, per kernel.
// The prefilter computes in double, but the .vdb FloatGrid and the GPU's R32F texture
// hold float32, so every reconstruction the project reports reads fl(c). Here both are
// reconstructed from the same double coefficients c on the same points. Reconstruction is
// linear in the coefficients, so f_double = R(fl(c)) + R(c - fl(c)): the rounding residual
// c - fl(c) is stored as float too (to 2^-24 of itself, far below what is measured) and
// reconstructed by the ordinary float CosetView evaluators, so no double path is needed.
// Used by scripts/stability.sh; by hand:
//   build/bccvol-float32-loss [--cc N] [--bcc NXxNYxNZ] [--pad P] [--samples N] [--seed S] [--json]
#include <bccvol/util/json.h>

#include <bccvol/eval/error_stats.h>
#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace bcc;

namespace {

struct Loss {
    const Kernel* kernel = nullptr;
    LatticeSpec spec;
    double epsilon = 0;
    EvalResult from_double, from_float;
    double max_diff = 0;      // max |f_double - f_float| over the points
    double max_coef = 0;      // max |c|
    double max_rounding = 0;  // max |c - fl(c)|
};

Loss measure(const Kernel& k, const LatticeSpec& spec, const Function& f, const EvalOptions& opt) {
    Loss r;
    r.kernel = &k;
    r.spec = spec;
    // The samples are float, as a volume file holds them; only the coefficients' storage
    // is under test.
    const Volume samples = resample_function(f, spec);
    PrefilterOptions o;
    o.epsilon = r.epsilon = default_epsilon(k);
    o.boundary = Boundary::Periodic;  // the grid core: over the stored array as it is
    std::vector<RealGrid> c = load_cosets(samples);
    prefilter(k, c, o);
    Volume rounded(spec), residual(spec);
    const auto d = spec.stored_dims();
    for (int q = 0; q < spec.coset_count(); ++q)
        for (int s = 0; s < d[1] * d[2]; ++s) {
            const double* row = c[q].row(s % d[1], s / d[1]);
            for (int i = 0; i < d[0]; ++i) {
                const std::size_t at = std::size_t(s) * d[0] + i;
                const float fl = float(row[i]);
                rounded.coset[q][at] = fl;
                residual.coset[q][at] = float(row[i] - double(fl));
                r.max_coef = std::max(r.max_coef, std::fabs(row[i]));
                r.max_rounding = std::max(r.max_rounding, std::fabs(row[i] - double(fl)));
            }
        }
    const EvalPoints pts = eval_points(f, opt);
    const std::vector<double> rf = reconstruct_cpu(rounded, k, opt.form, pts.x);
    std::vector<double> rd = reconstruct_cpu(residual, k, opt.form, pts.x);
    for (std::size_t j = 0; j < rd.size(); ++j) {
        r.max_diff = std::max(r.max_diff, std::fabs(rd[j]));
        rd[j] += rf[j];
    }
    r.from_double = error_statistics(pts.truth, rd, 0);
    r.from_float = error_statistics(pts.truth, rf, 0);
    return r;
}

void print_json(const Loss& r, const EvalOptions& opt) {
    JsonObject j;
    j.add("kernel", r.kernel->name).add("lattice", to_string(r.spec.kind)).add("size", r.spec.size_string());
    j.add("pad", r.spec.pad).add("epsilon", r.epsilon).add("samples", (unsigned long long)opt.samples);
    j.add("seed", (unsigned long long)opt.seed);
    j.add("l2_double", r.from_double.l2_mean).add("l2_float", r.from_float.l2_mean);
    j.add("l2_difference", r.from_float.l2_mean - r.from_double.l2_mean);
    j.add("l1_double", r.from_double.l1_mean).add("l1_float", r.from_float.l1_mean);
    j.add("max_diff", r.max_diff).add("max_coefficient", r.max_coef).add("max_rounding", r.max_rounding);
    std::printf("%s\n", j.str().c_str());
}

void print_row(const Loss& r) {
    std::printf("%-14s %-4s %-9s %5g  %.9e  %.9e  %+.3e  %.3e  %8.4g  %.3e\n", r.kernel->name, to_string(r.spec.kind),
                r.spec.size_string().c_str(), r.epsilon, r.from_double.l2_mean, r.from_float.l2_mean,
                r.from_float.l2_mean - r.from_double.l2_mean, r.max_diff, r.max_coef, r.max_rounding);
}

int usage() {
    std::fprintf(stderr, "usage: bccvol-float32-loss [--cc N] [--bcc NXxNYxNZ] [--pad P] [--samples N] [--seed S] [--json]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string cc = "40", bcc = "31x31x62";
    int pad = 4;
    bool json = false;
    EvalOptions opt;
    for (int i = 1; i < argc; ++i) {
        const bool has = i + 1 < argc;
        if (!std::strcmp(argv[i], "--cc") && has)
            cc = argv[++i];
        else if (!std::strcmp(argv[i], "--bcc") && has)
            bcc = argv[++i];
        else if (!std::strcmp(argv[i], "--pad") && has)
            pad = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--samples") && has)
            opt.samples = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--seed") && has)
            opt.seed = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--json"))
            json = true;
        else
            return usage();
    }
    try {
        const Function& ml = find_function("ml");
        const LatticeSpec cs = parse_lattice_size(LatticeKind::CC, cc, ml.box, pad);
        const LatticeSpec bs = parse_lattice_size(LatticeKind::BCC, bcc, ml.box, pad);
        if (!json)
            std::printf("ML, %llu points (seed %llu), pad %d; L2 = mu_2 from double coefficients and from their float32 "
                        "rounding\n%-14s %-4s %-9s %5s  %-15s  %-15s  %-10s  %-9s  %8s  %s\n",
                        (unsigned long long)opt.samples, (unsigned long long)opt.seed, pad, "kernel", "lat", "size",
                        "eps", "L2 double", "L2 float32", "float-dbl", "max|df|", "max|c|", "max|c-fl(c)|");
        for (const Kernel& k : kernels()) {
            if (k.interpolating) continue;  // only a prefilter makes coefficients to round
            const Loss r = measure(k, k.lattice == LatticeKind::CC ? cs : bs, ml, opt);
            json ? print_json(r, opt) : print_row(r);
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "bccvol-float32-loss: %s\n", e.what());
        return 1;
    }
    return 0;
}
