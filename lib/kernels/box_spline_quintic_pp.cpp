// Quintic box spline, pp-form: one polynomial on the tetrahedron of focus, evaluated in a
// factored form (about 120 two-lane and 60 scalar floating-point operations) instead of
// 32 kernel evaluations.
//
// In BCC coordinates the quintic's directions are e1,e1,e2,e2,e3,e3,d,d (d = -(1,1,1)):
// the trilinear B-spline smoothed by a hat along the diagonal, so with T the trilinear
// interpolant of the data (p' coordinates; no shift, both factors are centred)
//     f(p') = integral_{-1}^{1} (1-|s|) T(p' + s(1,1,1)) ds.
// For a >= b >= c the segment crosses 7 unit cubes, leaving the central one [0,1]^3 at
// s = -c, -b, -a and 1-a, 1-b, 1-c. Integrate the central cube's trilinear polynomial
// over the whole segment, then add, per face crossing, the change of polynomial beyond
// it: T_out - T_in = (distance past the face) * G, G the bilinear interpolant of the
// second differences across the face at its corners. Each term is a closed form.
#include <bccvol/kernels/box_spline_detail.h>

namespace bcc {

namespace {

// Two lanes: the backward face crossings at (a,b,c) with the data, and the same at the
// symmetric point (1-c, 1-b, 1-a) with the data at the image points (the partner slot,
// s ^ 1), which are the forward crossings at (a,b,c). The scalar form runs them as the two
// lanes of one vector; the block form runs each over the block's points, which are then
// the vector lanes. Both do the same operations in the same order.
using Lanes = double __attribute__((vector_size(16)));

template <int I, int J, int K>
constexpr int slot() {
    constexpr int s = quintic_slot(I, J, K);
    static_assert(s >= 0, "point outside the quintic stencil");
    return s;
}

// Second difference along axis A at (I,J,K); p(s) is the lane's sample at slot s.
template <int A, int I, int J, int K, class P>
[[gnu::always_inline]] inline auto dd(const P& p) {
    constexpr int di = A == 0, dj = A == 1, dk = A == 2;
    return p(slot<I - di, J - dj, K - dk>()) - 2.0 * p(slot<I, J, K>()) + p(slot<I + di, J + dj, K + dk>());
}

// integral_0^L (L-t) t G(u - t, w - t) dt for G bilinear with corner values g00, g10
// (u=1), g01 (w=1), g11: past a backward crossing the hat is L-t and the polynomial
// changes by t G.
template <class T>
[[gnu::always_inline]] inline T beyond(T g00, T g10, T g01, T g11, T u, T w, T len) {
    const T gu = g10 - g00, gw = g01 - g00, guw = g11 - g10 - g01 + g00;
    const T g = g00 + gu * u + (gw + guw * u) * w;
    const T slope = gu + gw + guw * (u + w);
    return len * len * len * (g * (1.0 / 6.0) - len * (slope * (1.0 / 12.0) - len * guw * (1.0 / 20.0)));
}

// Crossings of z=0, y=0, x=0 at s = -c, -b, -a. Face-local coordinates where the
// segment meets the face: (x, y), (x, z+1), (y+1, z+1).
template <class T, class P>
[[gnu::always_inline]] inline T crossings(const P& p, T fa, T fb, T fc) {
    T r = beyond(dd<2, 0, 0, 0>(p), dd<2, 1, 0, 0>(p), dd<2, 0, 1, 0>(p), dd<2, 1, 1, 0>(p), fa - fc, fb - fc,
                 1.0 - fc);
    r += beyond(dd<1, 0, 0, -1>(p), dd<1, 1, 0, -1>(p), dd<1, 0, 0, 0>(p), dd<1, 1, 0, 0>(p), fa - fb, fc - fb + 1.0,
                1.0 - fb);
    r += beyond(dd<0, 0, -1, -1>(p), dd<0, 0, 0, -1>(p), dd<0, 0, -1, 0>(p), dd<0, 0, 0, 0>(p), fb - fa + 1.0,
                fc - fa + 1.0, 1.0 - fa);
    return r;
}

// Central cube: T0 in monomial form; integral of hat(s) T0(f + s(1,1,1)) ds is
// T0(f) + (1/12) d^2/ds^2 T0 (the hat's moments are 1, 0, 1/6, 0). at(s): the sample at slot s.
template <class At>
[[gnu::always_inline]] inline double central(const At& at, double a, double b, double c) {
    const double t000 = at(slot<0, 0, 0>());
    const double t100 = at(slot<1, 0, 0>()) - t000, t010 = at(slot<0, 1, 0>()) - t000,
                 t001 = at(slot<0, 0, 1>()) - t000;
    const double t110 = at(slot<1, 1, 0>()) - at(slot<1, 0, 0>()) - at(slot<0, 1, 0>()) + t000;
    const double t101 = at(slot<1, 0, 1>()) - at(slot<1, 0, 0>()) - at(slot<0, 0, 1>()) + t000;
    const double t011 = at(slot<0, 1, 1>()) - at(slot<0, 1, 0>()) - at(slot<0, 0, 1>()) + t000;
    const double t111 = at(slot<1, 1, 1>()) - at(slot<1, 1, 0>()) - at(slot<1, 0, 1>()) - at(slot<0, 1, 1>()) +
                        at(slot<1, 0, 0>()) + at(slot<0, 1, 0>()) + at(slot<0, 0, 1>()) - t000;
    return t000 + a * (t100 + b * (t110 + c * t111) + c * t101) + b * (t010 + c * t011) + c * t001 +
           (1.0 / 6.0) * (t110 + t101 + t011 + t111 * (a + b + c));
}

// v in kQuinticStencil order; a >= b >= c.
double tetrahedron_polynomial(const float* v, double a, double b, double c) {
    const double cen = central([v](int s) { return double(v[s]); }, a, b, c);
    const Lanes fa{a, 1.0 - c}, fb{b, 1.0 - b}, fc{c, 1.0 - a};
    const Lanes r = crossings([v](int s) { return Lanes{double(v[s]), double(v[s ^ 1])}; }, fa, fb, fc);
    return cen + r[0] + r[1];
}

// The transposes, for the taps (BlockTapsFn): each adds the weight its form gives a slot
// through add(slot, weight), the reverse of the forward's arithmetic.

// dd's: g at the three slots with 1, -2, 1.
template <int A, int I, int J, int K, class Add>
[[gnu::always_inline]] inline void dd_t(const Add& add, double g) {
    constexpr int di = A == 0, dj = A == 1, dk = A == 2;
    add(slot<I - di, J - dj, K - dk>(), g);
    add(slot<I, J, K>(), -2.0 * g);
    add(slot<I + di, J + dj, K + dk>(), g);
}

// beyond's: L^3/6 g - L^4/12 slope + L^5/20 guw, each linear in the corners.
[[gnu::always_inline]] inline void beyond_t(double u, double w, double len, double* c) {
    const double l3 = len * len * len, A = l3 * (1.0 / 6.0), B = -l3 * len * (1.0 / 12.0),
                 C = l3 * len * len * (1.0 / 20.0);
    const double s = u + w;
    c[0] = A * (1.0 - u) * (1.0 - w) + B * (s - 2.0) + C;
    c[1] = A * u * (1.0 - w) + B * (1.0 - s) - C;
    c[2] = A * w * (1.0 - u) + B * (1.0 - s) - C;
    c[3] = A * u * w + B * s + C;
}

template <class Add>
[[gnu::always_inline]] inline void crossings_t(const Add& add, double fa, double fb, double fc) {
    double c[4];
    beyond_t(fa - fc, fb - fc, 1.0 - fc, c);
    dd_t<2, 0, 0, 0>(add, c[0]);
    dd_t<2, 1, 0, 0>(add, c[1]);
    dd_t<2, 0, 1, 0>(add, c[2]);
    dd_t<2, 1, 1, 0>(add, c[3]);
    beyond_t(fa - fb, fc - fb + 1.0, 1.0 - fb, c);
    dd_t<1, 0, 0, -1>(add, c[0]);
    dd_t<1, 1, 0, -1>(add, c[1]);
    dd_t<1, 0, 0, 0>(add, c[2]);
    dd_t<1, 1, 0, 0>(add, c[3]);
    beyond_t(fb - fa + 1.0, fc - fa + 1.0, 1.0 - fa, c);
    dd_t<0, 0, -1, -1>(add, c[0]);
    dd_t<0, 0, 0, -1>(add, c[1]);
    dd_t<0, 0, -1, 0>(add, c[2]);
    dd_t<0, 0, 0, 0>(add, c[3]);
}

// central's: the monomials' factors m, then the Moebius differences that make the t's.
template <class Add>
[[gnu::always_inline]] inline void central_t(const Add& add, double a, double b, double c) {
    const double m100 = a, m010 = b, m001 = c, m110 = a * b + 1.0 / 6.0, m101 = a * c + 1.0 / 6.0,
                 m011 = b * c + 1.0 / 6.0, m111 = a * b * c + (1.0 / 6.0) * (a + b + c);
    add(slot<0, 0, 0>(), 1.0 - m100 - m010 - m001 + m110 + m101 + m011 - m111);
    add(slot<1, 0, 0>(), m100 - m110 - m101 + m111);
    add(slot<0, 1, 0>(), m010 - m110 - m011 + m111);
    add(slot<0, 0, 1>(), m001 - m101 - m011 + m111);
    add(slot<1, 1, 0>(), m110 - m111);
    add(slot<1, 0, 1>(), m101 - m111);
    add(slot<0, 1, 1>(), m011 - m111);
    add(slot<1, 1, 1>(), m111);
}

}  // namespace

double bcc_quintic_pp(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    float v[32];
    quintic_gather(cs, fo, v);
    return tetrahedron_polynomial(v, fo.a, fo.b, fo.c);
}

// One build for baseline x86-64 and one for AVX2, chosen at load time: four points a vector
// instead of two. Without FMA, so both give the scalar form's doubles.
BCC_BLOCK_CLONES
void bcc_quintic_pp_block(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                          double* out) {
    FocusBlock fb;
    alignas(64) float v[32 * kBoxBlock];
    for (std::size_t j0 = 0; j0 < n; j0 += kBoxBlock) {
        const std::size_t m = std::min(kBoxBlock, n - j0);
        focus_block(x + j0, y + j0, z + j0, m, fb);
        quintic_gather_block(cs, fb.p0, fb.key, m, v);
        for (std::size_t j = 0; j < m; ++j) {
            const float* w = v + j;  // slot s of point j at w[s * kBoxBlock]
            const double a = fb.a[j], b = fb.b[j], c = fb.c[j];
            const double cen = central([w](int s) { return double(w[s * kBoxBlock]); }, a, b, c);
            const double r0 = crossings([w](int s) { return double(w[s * kBoxBlock]); }, a, b, c);
            const double r1 = crossings([w](int s) { return double(w[(s ^ 1) * kBoxBlock]); }, 1.0 - c, 1.0 - b, 1.0 - a);
            out[j0 + j] = cen + r0 + r1;
        }
    }
}

// The transpose of the block form above: the same gathers' indices, each slot's weight as
// central + both lanes of crossings give it.
BCC_BLOCK_CLONES
void bcc_quintic_pp_taps(const CosetView* cs, const double* x, const double* y, const double* z, std::size_t n,
                         std::ptrdiff_t* tap, double* weight) {
    static_assert(kBoxBlock == kTapBlock, "the taps' layout is the gathers'");
    FocusBlock fb{};  // value-initialised: n may be 0
    focus_block(x, y, z, n, fb);
    quintic_taps_block(cs, fb.p0, fb.key, n, tap);
    for (std::size_t s = 0; s < 32; ++s)
        for (std::size_t j = 0; j < n; ++j) weight[s * kTapBlock + j] = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
        double* w = weight + j;
        const double a = fb.a[j], b = fb.b[j], c = fb.c[j];
        central_t([w](int s, double v) { w[s * kTapBlock] += v; }, a, b, c);
        crossings_t([w](int s, double v) { w[s * kTapBlock] += v; }, a, b, c);
        crossings_t([w](int s, double v) { w[(s ^ 1) * kTapBlock] += v; }, 1.0 - c, 1.0 - b, 1.0 - a);
    }
}

}  // namespace bcc
