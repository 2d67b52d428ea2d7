#include <bccvol/eval/error_stats.h>
#include <bccvol/eval/precision_loss.h>
#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>

#include <algorithm>
#include <cmath>

namespace bcc {

std::vector<PrecisionLoss> table4_precision_loss(const Kernel& k, std::uint64_t samples) {
    const Function& ml = find_function("ml");
    const Box box = Box::parse("-1 -1 -1 1 1 1");
    const char* size = k.lattice == LatticeKind::CC ? "40" : "31x31x62";
    EvalOptions eo;
    eo.samples = samples;
    std::vector<PrecisionLoss> out;
    for (int pad : {0, 4}) {
        const Volume samples_vol = resample_function(ml, parse_lattice_size(k.lattice, size, box, pad));
        PrecisionLoss r;
        r.pad = pad;
        for (Precision p : {Precision::Double, Precision::Single}) {
            Volume v = samples_vol;
            PrefilterOptions o;
            o.epsilon = default_epsilon(k);
            o.boundary = Boundary::Periodic;  // Table 4's filter, as scripts/table4.sh pins it
            o.precision = p;
            prefilter(v, k, o);
            const EvalResult e = eval_cpu(v, k, ml, eo);
            double* m = p == Precision::Double ? r.doubled : r.single;
            m[0] = e.l1_mean, m[1] = e.l1_std, m[2] = e.l2_mean, m[3] = e.l2_std;
        }
        for (int i = 0; i < 4; ++i)
            r.max_relative = std::max(r.max_relative, std::fabs(r.single[i] - r.doubled[i]) / std::fabs(r.doubled[i]));
        out.push_back(r);
    }
    return out;
}

}  // namespace bcc
