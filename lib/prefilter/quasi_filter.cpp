#include <bccvol/prefilter/quasi_filter.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bcc {

namespace {

// centre weight, then `w` at every signed permutation of `o` (each offset once).
QuasiFilter symmetric(const char* name, const char* description, double centre, std::array<int, 3> o, double w) {
    QuasiFilter f{name, description, LatticeKind::BCC, {{{0, 0, 0}, centre}}};
    std::vector<std::array<int, 3>> seen;
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& p : perms)
        for (int s = 0; s < 8; ++s) {
            std::array<int, 3> q;
            for (int a = 0; a < 3; ++a) q[a] = (s >> a & 1 ? -1 : 1) * o[p[a]];
            bool dup = false;
            for (const auto& x : seen) dup |= x == q;
            if (dup) continue;
            seen.push_back(q);
            f.taps.push_back({q, w});
        }
    return f;
}

}  // namespace

// Both cancel the second moment (2/3) I that the quintic and the quartic box spline share
// (doubled-grid units): each has sum 1, no odd moments and second moments -(2/3) I.
const std::vector<QuasiFilter>& quasi_filters() {
    static const std::vector<QuasiFilter> table = {
        symmetric("n8", "5/3 c - 1/12 (sum of the 8 nearest neighbours, (+-1,+-1,+-1))", 5.0 / 3.0, {1, 1, 1},
                  -1.0 / 12.0),
        symmetric("n6", "3/2 c - 1/12 (sum of the 6 second-nearest neighbours, (+-2,0,0))", 1.5, {2, 0, 0},
                  -1.0 / 12.0),
    };
    return table;
}

std::vector<const QuasiFilter*> quasi_filters_of(const Kernel& k) {
    std::vector<const QuasiFilter*> out;
    std::stringstream names(k.quasi_filters);
    for (std::string n; std::getline(names, n, ',');) {
        const QuasiFilter* hit = nullptr;
        for (const QuasiFilter& f : quasi_filters())
            if (n == f.name) hit = &f;
        if (!hit) throw Error(std::string(k.name) + ": registry names quasi filter '" + n + "', which does not exist");
        out.push_back(hit);
    }
    return out;
}

std::string quasi_kernel_names() {
    std::string s;
    for (const Kernel& k : kernels())
        if (*k.quasi_filters) s += (s.empty() ? "" : ", ") + std::string(k.name);
    return s;
}

const QuasiFilter& quasi_filter_for(const Kernel& k, const std::string& name) {
    const std::vector<const QuasiFilter*> fs = quasi_filters_of(k);
    if (fs.empty())
        throw UsageError("--method quasi: " + std::string(k.name) + " has no quasi-interpolation filter; expected --kernel " +
                         quasi_kernel_names());
    if (name.empty()) return *fs[0];
    std::string offered;
    for (const QuasiFilter* f : fs) {
        if (name == f->name) return *f;
        offered += (offered.empty() ? "" : ", ") + std::string(f->name);
    }
    throw UsageError("--filter: " + std::string(k.name) + " has no quasi filter '" + name + "' (expected one of: " +
                     offered + ")");
}

double noise_gain(const QuasiFilter& f) {
    double s = 0;
    for (const QuasiTap& t : f.taps) s += t.weight * t.weight;
    return std::sqrt(s);
}

int z_reach(const QuasiFilter& f) {
    int r = 0;
    for (const QuasiTap& t : f.taps) r = std::max(r, std::abs(t.offset[2]));
    return r;
}

}  // namespace bcc
