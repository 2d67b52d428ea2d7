#include <bccvol/lattice/value_range.h>

#include <algorithm>
#include <cmath>

namespace bcc {

namespace {

void add(ValueRange& r, float x) {
    if (!std::isfinite(x)) {
        ++r.nonfinite;
        return;
    }
    r.lo = std::min(r.lo, double(x));
    r.hi = std::max(r.hi, double(x));
}

}  // namespace

VolumeRange value_range(const Volume& v) {
    const LatticeSpec& s = v.spec;
    VolumeRange r;
    const auto d = s.coset_dims();
    for (int c = 0; c < s.coset_count(); ++c)
        for (int k = -s.pad; k < d[2] + s.pad; ++k)
            for (int j = -s.pad; j < d[1] + s.pad; ++j) {
                const bool row_inside = j >= 0 && k >= 0 && j < d[1] && k < d[2];
                for (int i = -s.pad; i < d[0] + s.pad; ++i) {
                    const float x = v.at(c, i, j, k);
                    add(r.with_pad, x);
                    if (row_inside && i >= 0 && i < d[0]) add(r.inside, x);
                }
            }
    return r;
}

}  // namespace bcc
