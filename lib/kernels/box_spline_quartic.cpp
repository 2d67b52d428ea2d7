// Quartic box spline (Kim 2013): the kernel in closed form and the B-form. The kernel is
// the weight one lattice point gets in the per-coset formula of box_spline_quartic_tails.h,
// read off the cube frame of the evaluation point; box_spline_generic.h is its reference.
#include <bccvol/kernels/box_spline_detail.h>
#include <bccvol/kernels/box_spline_quartic_tails.h>

namespace bcc {

namespace {

using namespace quartic;

// 8 x the weight of even slot k (kQuarticEven order) at x >= y >= z in [0,1]^3: the
// coefficient of that cell's sample once the tensor differences D_s are expanded.
double even_weight(int k, double x, double y, double z) {
    switch (k) {
        case 0:
            return 4.0 - tail1_near(x) - tail1_near(y) - tail1_near(z) - tail1_far(x) - tail1_far(y) - tail1_far(z) +
                   tail2_same(x, y) + tail2_same(x, z) + tail2_same(y, z) + tail2_opposite(x, y) +
                   tail2_opposite(x, z) + tail2_opposite(y, z) - tail3_same(x, y, z) - tail3_opposite(x, y, z);
        case 1:
            return tail1_near(x) - tail2_same(x, y) - tail2_same(x, z) - tail2_opposite(x, y) - tail2_opposite(x, z) +
                   tail3_same(x, y, z) + tail3_opposite(x, y, z);
        case 2:
            return tail1_near(y) - tail2_same(x, y) - tail2_same(y, z) - tail2_opposite(y, z) + tail3_same(x, y, z) +
                   tail3_opposite(x, y, z);
        case 3: return tail1_near(z) - tail2_same(x, z) - tail2_same(y, z) + tail3_same(x, y, z);
        case 4: return tail1_far(x);
        case 5: return tail1_far(y) - tail2_opposite(x, y);
        case 6: return tail1_far(z) - tail2_opposite(x, z) - tail2_opposite(y, z) + tail3_opposite(x, y, z);
        case 7: return tail2_same(x, y) - tail3_same(x, y, z) - tail3_opposite(x, y, z);
        case 8: return tail2_same(x, z) - tail3_same(x, y, z);
        case 9: return tail2_same(y, z) - tail3_same(x, y, z);
        case 10: return tail2_opposite(x, y);
        case 11: return tail2_opposite(x, z) - tail3_opposite(x, y, z);
        case 12: return tail2_opposite(y, z) - tail3_opposite(x, y, z);
        case 13: return tail3_same(x, y, z);
        case 14: return tail3_opposite(x, y, z);
    }
    return 0.0;
}

// Stencil slot of a sorted-frame offset in [-2,3]^3, -1 where the kernel is zero.
constexpr int kRange = 6;
constexpr auto kSlot = [] {
    std::array<std::int8_t, kRange * kRange * kRange> t{};
    for (auto& s : t) s = -1;
    for (int j = 0; j < 30; ++j) {
        const auto& m = kQuarticStencil[j];
        t[((m[2] + 2) * kRange + (m[1] + 2)) * kRange + (m[0] + 2)] = std::int8_t(j);
    }
    return t;
}();

}  // namespace

double bsp_quartic(const Vec3& p) {
    // The weight of the lattice point at the origin for an evaluation at p: where is it in
    // p's cube frame?
    const CubeFocus fo = cube_focus(p);
    int m[3];
    for (int i = 0; i < 3; ++i) {
        const int a = fo.order[i];
        m[i] = -fo.sign[a] * fo.origin[a];
        if (m[i] < -2 || m[i] > 3) return 0.0;
    }
    const int slot = kSlot[((m[2] + 2) * kRange + (m[1] + 2)) * kRange + (m[0] + 2)];
    if (slot < 0) return 0.0;
    // Odd slots: the other coset, through the tetrahedron's symmetry (x,y,z) -> (1-z,1-y,1-x).
    const double w = slot & 1 ? even_weight(slot >> 1, 1.0 - fo.z, 1.0 - fo.y, 1.0 - fo.x)
                              : even_weight(slot >> 1, fo.x, fo.y, fo.z);
    return 0.125 * w;
}

double bcc_quartic_b(const CosetView* cs, const Vec3& p) {
    const CubeFocus fo = cube_focus(p);
    const std::array<Point3, 30> pts = quartic_support(fo);
    float v[30];
    quartic_gather(cs, fo, v);
    double sum = 0.0;
    for (int j = 0; j < 30; ++j) sum += v[j] * bsp_quartic({pts[j][0] - p[0], pts[j][1] - p[1], pts[j][2] - p[2]});
    return sum;
}

}  // namespace bcc
