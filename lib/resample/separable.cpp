#include <bccvol/kernels/tensor_profile.h>
#include <bccvol/resample/separable.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <vector>

namespace bcc {

namespace {

std::atomic<std::uint64_t> separable_runs{0};

// One axis of one target coset: for every target sample along it (padding included) the
// storage offsets of its taps in the source axis, clamped to the source's stored range as
// CosetView clamps, and their weights. Sample s's taps are [s * taps, (s + 1) * taps).
// `start` is the same clamping for a source line with taps - 1 copies of each edge sample
// on either side: sample s weights that line's elements start[s] .. start[s] + taps - 1,
// so the x pass reads taps consecutive elements and no index per tap.
struct AxisFilter {
    int taps = 0;
    int n = 0;                   // target samples (stored) on this axis
    std::vector<int> index;      // source storage offsets
    std::vector<int> start;      // first tap in the edge-extended line
    std::vector<double> weight;
    std::vector<int> used;       // the distinct source offsets referenced, ascending
};

// The coordinate arithmetic is LatticeSpec::sample_world's and Reconstructor's, operation
// for operation, so the taps and weights are the 3-D evaluator's bit for bit.
AxisFilter axis_filter(const TensorProfile& p, const LatticeSpec& src, const LatticeSpec& dst, int coset, int a) {
    AxisFilter f;
    f.taps = p.taps;
    f.n = dst.stored_dims()[a];
    f.index.resize(std::size_t(f.n) * p.taps);
    f.start.resize(std::size_t(f.n));
    f.weight.resize(std::size_t(f.n) * p.taps);
    const double h = dst.step()[a], lo = dst.box.lo[a];
    const double src_lo = src.box.lo[a], inv_step = 1.0 / src.step()[a];
    const int first = -src.pad, last = src.coset_dims()[a] - 1 + src.pad;
    std::vector<char> referenced(std::size_t(last - first + 1), 0);
    for (int s = 0; s < f.n; ++s) {
        const int i = s - dst.pad;
        const double lat = dst.kind == LatticeKind::CC ? double(i) : double(2 * i + coset);
        const double q = ((lo + lat * h) - src_lo) * inv_step;
        const int i0 = p.taps_at(q, &f.weight[std::size_t(s) * p.taps]);
        // Taps wholly beyond an edge all read that edge sample, extended line or not.
        f.start[std::size_t(s)] = std::clamp(i0, first - (p.taps - 1), last) - first + (p.taps - 1);
        for (int t = 0; t < p.taps; ++t) {
            const int offset = std::clamp(i0 + t, first, last) - first;
            f.index[std::size_t(s) * p.taps + t] = offset;
            referenced[std::size_t(offset)] = 1;
        }
    }
    for (int o = 0; o < int(referenced.size()); ++o)
        if (referenced[std::size_t(o)]) f.used.push_back(o);
    return f;
}

// d[i] = sum over t of w[t] p[t][i], accumulated from t = 0 upward as the 3-D evaluators
// accumulate. TAPS > 0 fixes the tap count at compile time, so GCC unrolls the taps and
// vectorises over i; TAPS == 0 is the same sum for any count.
template <int TAPS, class Out>
void weighted_rows(Out* __restrict d, const double* const* p, const double* w, int taps, int n) {
    if constexpr (TAPS > 0) {
        const double* q[TAPS];
        double wt[TAPS];
        for (int t = 0; t < TAPS; ++t) {
            q[t] = p[t];
            wt[t] = w[t];
        }
        for (int i = 0; i < n; ++i) {
            double acc = wt[0] * q[0][i];
            for (int t = 1; t < TAPS; ++t) acc += wt[t] * q[t][i];
            d[i] = Out(acc);
        }
    } else {
        for (int i = 0; i < n; ++i) {
            double acc = w[0] * p[0][i];
            for (int t = 1; t < taps; ++t) acc += w[t] * p[t][i];
            d[i] = Out(acc);
        }
    }
}

// A thread's buffers: one edge-extended source row, the source rows filtered along x, and
// the ring of x-y filtered source slices.
struct Scratch {
    std::vector<double> line, rows, ring;
};

// One target coset. Work goes in chunks of output z slices; a chunk keeps the x-then-y
// filtered source slices it needs in a ring of `taps` slices (the taps of consecutive
// outputs move forward, and `taps` consecutive source slices never share a ring slot).
struct CosetJob {
    const float* src;
    std::array<int, 3> ns;  // source stored dims
    AxisFilter x, y, z;
    float* out;

    std::size_t out_slice() const { return std::size_t(x.n) * y.n; }

    // Source slice `s` filtered along x (only the rows y references), then along y.
    template <int TAPS>
    void xy_slice(int s, double* line, double* rows, double* dst) const {
        const int taps = TAPS > 0 ? TAPS : x.taps;
        const float* slice = src + std::size_t(s) * ns[1] * ns[0];
        for (int j : y.used) {
            const float* row = slice + std::size_t(j) * ns[0];
            double* __restrict e = line;  // the row, edge-extended, in double once
            for (int t = 0; t < taps - 1; ++t) {
                e[t] = row[0];
                e[taps - 1 + ns[0] + t] = row[ns[0] - 1];
            }
            for (int i = 0; i < ns[0]; ++i) e[taps - 1 + i] = row[i];
            double* __restrict r = rows + std::size_t(j) * x.n;
            const double* wx = x.weight.data();
            for (int i = 0; i < x.n; ++i, wx += taps) {
                const double* v = e + x.start[std::size_t(i)];
                double acc = wx[0] * v[0];
                for (int t = 1; t < taps; ++t) acc += wx[t] * v[t];
                r[i] = acc;
            }
        }
        const double* p[64];
        for (int jt = 0; jt < y.n; ++jt) {
            for (int t = 0; t < taps; ++t) p[t] = rows + std::size_t(y.index[std::size_t(jt) * taps + t]) * x.n;
            weighted_rows<TAPS>(dst + std::size_t(jt) * x.n, p, &y.weight[std::size_t(jt) * taps], taps, x.n);
        }
    }

    template <int TAPS>
    void chunk(int k0, int k1, Scratch& scratch, Progress& progress) const {
        const int taps = TAPS > 0 ? TAPS : x.taps;
        // Grown once per thread and reused: fresh pages would cost a fault each.
        std::vector<double>& rows = scratch.rows;
        std::vector<double>& ring = scratch.ring;
        std::vector<double>& line = scratch.line;
        if (line.size() < std::size_t(ns[0] + 2 * (taps - 1))) line.resize(std::size_t(ns[0] + 2 * (taps - 1)));
        if (rows.size() < std::size_t(ns[1]) * x.n) rows.resize(std::size_t(ns[1]) * x.n);
        if (ring.size() < std::size_t(taps) * out_slice()) ring.resize(std::size_t(taps) * out_slice());
        std::vector<int> held(std::size_t(taps), -1);  // source slice in each ring slot
        const double* p[64];
        for (int kt = k0; kt < k1; ++kt) {
            for (int t = 0; t < taps; ++t) {
                const int s = z.index[std::size_t(kt) * taps + t];
                double* slot = ring.data() + std::size_t(s % taps) * out_slice();
                if (held[std::size_t(s % taps)] != s) {
                    xy_slice<TAPS>(s, line.data(), rows.data(), slot);
                    held[std::size_t(s % taps)] = s;
                }
                p[t] = slot;
            }
            float* o = out + std::size_t(kt) * out_slice();
            const double* w = &z.weight[std::size_t(kt) * taps];
            for (int jt = 0; jt < y.n; ++jt) {
                const double* q[64];
                for (int t = 0; t < taps; ++t) q[t] = p[t] + std::size_t(jt) * x.n;
                weighted_rows<TAPS>(o + std::size_t(jt) * x.n, q, w, taps, x.n);
            }
            progress.add(1);
        }
    }

    void chunk(int k0, int k1, Scratch& scratch, Progress& progress) const {
        switch (x.taps) {
            case 1: return chunk<1>(k0, k1, scratch, progress);
            case 2: return chunk<2>(k0, k1, scratch, progress);
            case 4: return chunk<4>(k0, k1, scratch, progress);
            default: return chunk<0>(k0, k1, scratch, progress);
        }
    }
};

}  // namespace

bool separable_applies(const Volume& src, const Kernel& k) {
    return src.spec.kind == LatticeKind::CC && k.lattice == LatticeKind::CC && k.tensor != nullptr;
}

void resample_separable(const Volume& src, const Kernel& k, Volume& out, Progress& progress) {
    if (!separable_applies(src, k))
        throw Error("separable resampling: expected a CC volume and a tensor-product CC kernel, given " +
                    std::string(to_string(src.spec.kind)) + " and " + k.name);
    const TensorProfile& p = *k.tensor;
    if (p.taps < 1 || p.taps > 64) throw Error(std::string(k.name) + ": tensor profile taps must be 1..64");
    const int cosets = out.spec.coset_count();
    std::vector<CosetJob> jobs;
    for (int c = 0; c < cosets; ++c)
        jobs.push_back({src.coset[0].data(), src.spec.stored_dims(), axis_filter(p, src.spec, out.spec, c, 0),
                        axis_filter(p, src.spec, out.spec, c, 1), axis_filter(p, src.spec, out.spec, c, 2),
                        out.coset[c].data()});
    // A chunk re-filters up to taps - 1 source slices its predecessor already had: a few
    // chunks per thread balance the load without much of that repeated work.
    const int nz = jobs[0].z.n;
    const int threads = std::max(1, tbb::this_task_arena::max_concurrency());
    const int per_coset = std::max(1, (4 * threads + cosets - 1) / cosets);
    const int length = std::max(std::min(nz, 4), (nz + per_coset - 1) / per_coset);
    const int chunks = (nz + length - 1) / length;
    tbb::enumerable_thread_specific<Scratch> scratch;
    tbb::parallel_for(tbb::blocked_range<int>(0, cosets * chunks, 1), [&](const tbb::blocked_range<int>& r) {
        for (int task = r.begin(); task != r.end(); ++task) {
            const int c = task / chunks, k0 = (task % chunks) * length;
            jobs[std::size_t(c)].chunk(k0, std::min(nz, k0 + length), scratch.local(), progress);
        }
    });
    ++separable_runs;
}

std::uint64_t separable_resample_count() { return separable_runs.load(); }

}  // namespace bcc
