// Quartic box spline, pp-form: per coset, the linear box spline's masses beyond the faces of
// the coset's nearest-neighbour cells times tensor differences of the samples
// (box_spline_quartic_tails.h): 14 tails and 14 differences a coset instead of 15 kernel
// evaluations.
//
// The tetrahedron's symmetry (x,y,z) -> (1-z,1-y,1-x) exchanges the cosets (kQuarticStencil:
// slot 2k+1 is slot 2k's image), so both are one formula, in two lanes: the origin's coset
// at (x,y,z) and the other at (1-z,1-y,1-x).
#include <kernels/box_spline.h>
#include <kernels/box_spline_quartic_tails.h>

namespace bcc {

namespace {

using namespace quartic;
using Lanes = double __attribute__((vector_size(16)));

// The sample of even cell (I,J,K) (doubled-grid offsets in the sorted frame) and its image.
template <int I, int J, int K>
Lanes cell(const float* v) {
    constexpr int s = [] {
        for (int k = 0; k < 15; ++k)
            if (kQuarticEven[k][0] == I && kQuarticEven[k][1] == J && kQuarticEven[k][2] == K) return 2 * k;
        return -1;
    }();
    static_assert(s >= 0, "cell outside the quartic stencil");
    return Lanes{double(v[s]), double(v[s + 1])};
}

// 8 f_c at x >= y >= z (per lane), v in kQuarticStencil order.
Lanes coset_sum(const float* v, Lanes x, Lanes y, Lanes z) {
    const Lanes c0 = cell<0, 0, 0>(v);
    const Lanes cx = cell<2, 0, 0>(v), cy = cell<0, 2, 0>(v), cz = cell<0, 0, 2>(v);
    // One face: the cell beyond it minus the centre.
    const Lanes px = cx - c0, py = cy - c0, pz = cz - c0;
    const Lanes mx = cell<-2, 0, 0>(v) - c0, my = cell<0, -2, 0>(v) - c0, mz = cell<0, 0, -2>(v) - c0;
    // Two faces, + on the larger coordinate: mixed second differences.
    const Lanes cxy = cell<2, 2, 0>(v), cxz = cell<2, 0, 2>(v), cyz = cell<0, 2, 2>(v);
    const Lanes ppxy = cxy - cx - py, ppxz = cxz - cx - pz, ppyz = cyz - cy - pz;
    const Lanes pmxy = cell<2, -2, 0>(v) - cx - my;
    const Lanes cxmz = cell<2, 0, -2>(v), cymz = cell<0, 2, -2>(v);
    const Lanes pmxz = cxmz - cx - mz, pmyz = cymz - cy - mz;
    // Three faces: mixed third differences (the xy-difference at z = +- minus ppxy at z = 0).
    const Lanes ppp = cell<2, 2, 2>(v) - cyz - (cxz - cz) - ppxy;
    const Lanes ppm = cell<2, 2, -2>(v) - cymz - (cxmz - cell<0, 0, -2>(v)) - ppxy;

    return 4.0 * c0 + px * tail1_near(x) + py * tail1_near(y) + pz * tail1_near(z) + mx * tail1_far(x) +
           my * tail1_far(y) + mz * tail1_far(z) + ppxy * tail2_same(x, y) + ppxz * tail2_same(x, z) +
           ppyz * tail2_same(y, z) + pmxy * tail2_opposite(x, y) + pmxz * tail2_opposite(x, z) +
           pmyz * tail2_opposite(y, z) + ppp * tail3_same(x, y, z) + ppm * tail3_opposite(x, y, z);
}

}  // namespace

double bcc_quartic_pp(const CosetView* cs, const Vec3& p) {
    const CubeFocus fo = cube_focus(p);
    float v[30];
    quartic_gather(cs, fo, v);
    const Lanes r = coset_sum(v, Lanes{fo.x, 1.0 - fo.z}, Lanes{fo.y, 1.0 - fo.y}, Lanes{fo.z, 1.0 - fo.x});
    return 0.125 * (r[0] + r[1]);
}

}  // namespace bcc
