#include <bccvol/prefilter/quasi.h>
#include <bccvol/util/error.h>
#include <bccvol/util/progress.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace bcc {

namespace {

// A tap as seen from coset c: the coset it reads and the offset in that coset's indices.
struct Step {
    int coset;
    std::array<int, 3> o;
    double w;
};

std::vector<Step> steps_from(const QuasiFilter& f, int cosets, int c) {
    std::vector<Step> out;
    for (const QuasiTap& t : f.taps) {
        const int c2 = ((c + t.offset[0]) % cosets + cosets) % cosets;
        Step s{c2, {0, 0, 0}, t.weight};
        for (int a = 0; a < 3; ++a) {
            const int d = c + t.offset[a] - c2;
            if (d % cosets) throw Error(std::string("quasi filter ") + f.name + ": a tap is not a lattice vector");
            s.o[a] = d / cosets;
        }
        out.push_back(s);
    }
    return out;
}

// acc[i] += w r[clamp(i + o, 0, n-1)], the interior without the clamp (so that it vectorizes).
template <class T>
void add_row(double* acc, const T* r, int n, int o, double w) {
    const int lo = std::min(n, std::max(0, -o)), hi = std::max(lo, std::min(n, n - o));
    for (int i = 0; i < lo; ++i) acc[i] += w * r[0];
    for (int i = lo; i < hi; ++i) acc[i] += w * r[i + o];
    for (int i = hi; i < n; ++i) acc[i] += w * r[n - 1];
}

}  // namespace

template <class T>
void quasi_filter(const QuasiFilter& f, LatticeKind kind, const std::array<int, 3>& n, T* const* cosets, ProgressSink* sink) {
    if (f.lattice != kind)
        throw Error(std::string("quasi filter ") + f.name + " is for the " + to_string(f.lattice) + " lattice, given " +
                    to_string(kind));
    const int ncos = kind == LatticeKind::BCC ? 2 : 1;
    const std::size_t slice = std::size_t(n[0]) * n[1];
    // Slice D = ncos s + c (coset c's slice s) is the D-th along z: a tap reaches at most
    // z_reach slices either way, so the ones before D are kept, as they were, in a ring.
    const int reach = z_reach(f), ring_n = reach + 1;
    std::vector<T> ring(std::size_t(ring_n) * slice);
    const std::vector<Step> steps[2] = {steps_from(f, ncos, 0), steps_from(f, ncos, ncos - 1)};
    const int slices = ncos * n[2];
    Progress progress(sink, "quasi-interpolation", slices);
    std::vector<const T*> src(f.taps.size());
    for (int d = 0; d < slices; ++d) {
        const int c = d % ncos, s = d / ncos;
        T* cur = cosets[c] + std::size_t(s) * slice;
        std::copy(cur, cur + slice, ring.data() + std::size_t(d % ring_n) * slice);
        const std::vector<Step>& st = steps[c];
        for (std::size_t t = 0; t < st.size(); ++t) {
            const int s2 = std::clamp(s + st[t].o[2], 0, n[2] - 1), d2 = ncos * s2 + st[t].coset;
            if (d2 < d - reach) throw Error("quasi filter: slice outside the ring");  // cannot happen: clamping moves inward
            src[t] = d2 <= d ? ring.data() + std::size_t(d2 % ring_n) * slice
                             : cosets[st[t].coset] + std::size_t(s2) * slice;
        }
        tbb::parallel_for(tbb::blocked_range<int>(0, n[1]), [&](const tbb::blocked_range<int>& r) {
            std::vector<double> acc(n[0]);
            for (int j = r.begin(); j != r.end(); ++j) {
                std::fill(acc.begin(), acc.end(), 0.0);
                for (std::size_t t = 0; t < st.size(); ++t) {
                    const int j2 = std::clamp(j + st[t].o[1], 0, n[1] - 1);
                    add_row(acc.data(), src[t] + std::size_t(j2) * n[0], n[0], st[t].o[0], st[t].w);
                }
                T* out = cur + std::size_t(j) * n[0];
                for (int i = 0; i < n[0]; ++i) out[i] = T(acc[i]);
            }
        });
        progress.add(1);
    }
}

template void quasi_filter<float>(const QuasiFilter&, LatticeKind, const std::array<int, 3>&, float* const*, ProgressSink*);
template void quasi_filter<double>(const QuasiFilter&, LatticeKind, const std::array<int, 3>&, double* const*, ProgressSink*);

std::string method_string(const QuasiFilter& f) { return std::string("quasi:") + f.name; }

const QuasiFilter& quasi_prefilter(Volume& v, const Kernel& k, const std::string& filter, ProgressSink* progress) {
    check_lattice(k, v.spec, "the volume");
    const QuasiFilter& f = quasi_filter_for(k, filter);
    float* const cs[2] = {v.coset[0].data(), v.coset[1].data()};
    quasi_filter(f, v.spec.kind, v.spec.stored_dims(), cs, progress);
    v.holds = Holds::coefficients(k.name, QuasiPrefilter{f.name, noise_gain(f)});
    return f;
}

}  // namespace bcc
