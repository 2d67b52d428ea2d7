// Quartic box spline, pp-form: per coset, the linear box spline's masses beyond the faces of
// the coset's nearest-neighbour cells times tensor differences of the samples
// (box_spline_quartic_tails.h): 14 tails and 14 differences a coset instead of 15 kernel
// evaluations.
//
// The tetrahedron's symmetry (x,y,z) -> (1-z,1-y,1-x) exchanges the cosets (kQuarticStencil:
// slot 2k+1 is slot 2k's image), so both are one formula, in two lanes: the origin's coset
// at (x,y,z) and the other at (1-z,1-y,1-x).
#include <bccvol/kernels/box_spline_detail.h>
#include <bccvol/kernels/box_spline_quartic_tails.h>

namespace bcc {

namespace {

using namespace quartic;
using Lanes = double __attribute__((vector_size(16)));

// The slot of even cell (I,J,K) (doubled-grid offsets in the sorted frame); its image is the next.
template <int I, int J, int K>
constexpr int cell() {
    constexpr int s = [] {
        for (int k = 0; k < 15; ++k)
            if (kQuarticEven[k][0] == I && kQuarticEven[k][1] == J && kQuarticEven[k][2] == K) return 2 * k;
        return -1;
    }();
    static_assert(s >= 0, "cell outside the quartic stencil");
    return s;
}

// 8 f_c at x >= y >= z (per lane); at(s) is the lane's sample of the even cell at slot s
// (the scalar form: both lanes of a vector; the block form: one lane over the block's points).
template <class T, class At>
[[gnu::always_inline]] inline T coset_sum(const At& at, T x, T y, T z) {
    const T c0 = at(cell<0, 0, 0>());
    const T cx = at(cell<2, 0, 0>()), cy = at(cell<0, 2, 0>()), cz = at(cell<0, 0, 2>());
    // One face: the cell beyond it minus the centre.
    const T px = cx - c0, py = cy - c0, pz = cz - c0;
    const T mx = at(cell<-2, 0, 0>()) - c0, my = at(cell<0, -2, 0>()) - c0, mz = at(cell<0, 0, -2>()) - c0;
    // Two faces, + on the larger coordinate: mixed second differences.
    const T cxy = at(cell<2, 2, 0>()), cxz = at(cell<2, 0, 2>()), cyz = at(cell<0, 2, 2>());
    const T ppxy = cxy - cx - py, ppxz = cxz - cx - pz, ppyz = cyz - cy - pz;
    const T pmxy = at(cell<2, -2, 0>()) - cx - my;
    const T cxmz = at(cell<2, 0, -2>()), cymz = at(cell<0, 2, -2>());
    const T pmxz = cxmz - cx - mz, pmyz = cymz - cy - mz;
    // Three faces: mixed third differences (the xy-difference at z = +- minus ppxy at z = 0).
    const T ppp = at(cell<2, 2, 2>()) - cyz - (cxz - cz) - ppxy;
    const T ppm = at(cell<2, 2, -2>()) - cymz - (cxmz - at(cell<0, 0, -2>())) - ppxy;

    return 4.0 * c0 + px * tail1_near(x) + py * tail1_near(y) + pz * tail1_near(z) + mx * tail1_far(x) +
           my * tail1_far(y) + mz * tail1_far(z) + ppxy * tail2_same(x, y) + ppxz * tail2_same(x, z) +
           ppyz * tail2_same(y, z) + pmxy * tail2_opposite(x, y) + pmxz * tail2_opposite(x, z) +
           pmyz * tail2_opposite(y, z) + ppp * tail3_same(x, y, z) + ppm * tail3_opposite(x, y, z);
}

// The transpose of coset_sum: each even cell's weight (add(slot, weight)), from the same tails.
template <class Add>
[[gnu::always_inline]] inline void coset_sum_t(const Add& add, double x, double y, double z) {
    const double t1x = tail1_near(x), t1y = tail1_near(y), t1z = tail1_near(z);
    const double f1x = tail1_far(x), f1y = tail1_far(y), f1z = tail1_far(z);
    const double A = tail2_same(x, y), B = tail2_same(x, z), C = tail2_same(y, z);
    const double D = tail2_opposite(x, y), E = tail2_opposite(x, z), F = tail2_opposite(y, z);
    const double G = tail3_same(x, y, z), H = tail3_opposite(x, y, z);
    add(cell<0, 0, 0>(), 4.0 - t1x - t1y - t1z - f1x - f1y - f1z + A + B + C + D + E + F - G - H);
    add(cell<2, 0, 0>(), t1x - A - B - D - E + G + H);
    add(cell<0, 2, 0>(), t1y - A - C - F + G + H);
    add(cell<0, 0, 2>(), t1z - B - C + G);
    add(cell<-2, 0, 0>(), f1x);
    add(cell<0, -2, 0>(), f1y - D);
    add(cell<0, 0, -2>(), f1z - E - F + H);
    add(cell<2, 2, 0>(), A - G - H);
    add(cell<2, 0, 2>(), B - G);
    add(cell<0, 2, 2>(), C - G);
    add(cell<2, -2, 0>(), D);
    add(cell<2, 0, -2>(), E - H);
    add(cell<0, 2, -2>(), F - H);
    add(cell<2, 2, 2>(), G);
    add(cell<2, 2, -2>(), H);
}

}  // namespace

double bcc_quartic_pp(const CosetView* cs, const Vec3& p) {
    const CubeFocus fo = cube_focus(p);
    float v[30];
    quartic_gather(cs, fo, v);
    const Lanes r = coset_sum([&v](int s) { return Lanes{double(v[s]), double(v[s + 1])}; }, Lanes{fo.x, 1.0 - fo.z},
                              Lanes{fo.y, 1.0 - fo.y}, Lanes{fo.z, 1.0 - fo.x});
    return 0.125 * (r[0] + r[1]);
}

// One build for baseline x86-64 and one for AVX2, chosen at load time: four points a vector
// instead of two. Without FMA, so both give the scalar form's doubles.
BCC_BLOCK_CLONES
void bcc_quartic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          double* out) {
    CubeFocusBlock fb;
    alignas(64) float v[30 * kBoxBlock];
    for (std::size_t j0 = 0; j0 < n; j0 += kBoxBlock) {
        const std::size_t m = std::min(kBoxBlock, n - j0);
        cube_focus_block(x + j0, y + j0, z + j0, m, fb);
        quartic_gather_block(cs, fb.origin, fb.key, m, v);
        for (std::size_t j = 0; j < m; ++j) {
            const float* w = v + j;  // slot s of point j at w[s * kBoxBlock]
            const double u = fb.x[j], t = fb.y[j], r = fb.z[j];
            const double r0 = coset_sum([w](int s) { return double(w[s * kBoxBlock]); }, u, t, r);
            const double r1 = coset_sum([w](int s) { return double(w[(s + 1) * kBoxBlock]); }, 1.0 - r, 1.0 - t, 1.0 - u);
            out[j0 + j] = 0.125 * (r0 + r1);
        }
    }
}

// The transpose of the block form: the gathers' indices, both lanes' weights (1/8 of coset_sum's).
BCC_BLOCK_CLONES
void bcc_quartic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         std::ptrdiff_t* tap, double* weight) {
    static_assert(kBoxBlock == kTapBlock, "the taps' layout is the gathers'");
    CubeFocusBlock fb{};  // value-initialised: n may be 0
    cube_focus_block(x, y, z, n, fb);
    quartic_taps_block(cs, fb.origin, fb.key, n, tap);
    for (std::size_t j = 0; j < n; ++j) {
        double* w = weight + j;
        const double u = fb.x[j], t = fb.y[j], r = fb.z[j];
        coset_sum_t([w](int s, double v) { w[s * kTapBlock] = 0.125 * v; }, u, t, r);
        coset_sum_t([w](int s, double v) { w[(s + 1) * kTapBlock] = 0.125 * v; }, 1.0 - r, 1.0 - t, 1.0 - u);
    }
}

}  // namespace bcc
