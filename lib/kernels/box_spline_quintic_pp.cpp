// Quintic box spline, pp-form: one polynomial on the tetrahedron of focus, evaluated in a
// factored form that costs about 250 flops instead of 32 kernel evaluations.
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
#include <kernels/box_spline.h>

namespace bcc {

namespace {

template <int I, int J, int K>
double at(const double* v) {
    constexpr int s = quintic_slot(I, J, K);
    static_assert(s >= 0, "point outside the quintic stencil");
    return v[s];
}

// Second difference along axis A at (I,J,K).
template <int A, int I, int J, int K>
double dd(const double* v) {
    constexpr int di = A == 0, dj = A == 1, dk = A == 2;
    return at<I - di, J - dj, K - dk>(v) - 2.0 * at<I, J, K>(v) + at<I + di, J + dj, K + dk>(v);
}

// integral_0^L (L-t) t G(u + dir t, w + dir t) dt for G bilinear with corner values g00,
// g10 (u=1), g01 (w=1), g11: the hat is L-t past the face and the polynomial change t G.
double beyond(double g00, double g10, double g01, double g11, double u, double w, double len, double dir) {
    const double gu = g10 - g00, gw = g01 - g00, guw = g11 - g10 - g01 + g00;
    const double g = g00 + gu * u + (gw + guw * u) * w;
    const double slope = gu + gw + guw * (u + w);
    return len * len * len * (g * (1.0 / 6.0) + len * (dir * slope * (1.0 / 12.0) + len * guw * (1.0 / 20.0)));
}

// v in kQuinticStencil order; a >= b >= c.
double tetrahedron_polynomial(const double* v, double a, double b, double c) {
    // Central cube: T0 in monomial form; integral of hat(s) T0(f + s(1,1,1)) ds is
    // T0(f) + (1/12) d^2/ds^2 T0 (the hat's moments are 1, 0, 1/6, 0).
    const double t000 = at<0, 0, 0>(v);
    const double t100 = at<1, 0, 0>(v) - t000, t010 = at<0, 1, 0>(v) - t000, t001 = at<0, 0, 1>(v) - t000;
    const double t110 = at<1, 1, 0>(v) - at<1, 0, 0>(v) - at<0, 1, 0>(v) + t000;
    const double t101 = at<1, 0, 1>(v) - at<1, 0, 0>(v) - at<0, 0, 1>(v) + t000;
    const double t011 = at<0, 1, 1>(v) - at<0, 1, 0>(v) - at<0, 0, 1>(v) + t000;
    const double t111 = at<1, 1, 1>(v) - at<1, 1, 0>(v) - at<1, 0, 1>(v) - at<0, 1, 1>(v) + at<1, 0, 0>(v) +
                        at<0, 1, 0>(v) + at<0, 0, 1>(v) - t000;
    double r = t000 + a * (t100 + b * (t110 + c * t111) + c * t101) + b * (t010 + c * t011) + c * t001 +
               (1.0 / 6.0) * (t110 + t101 + t011 + t111 * (a + b + c));

    // Backwards (s < 0) across z=0, y=0, x=0; forwards across x=1, y=1, z=1. Face-local
    // coordinates where the segment meets the face: (a-c, b-c), (a-b, c-b+1), (b-a+1, c-a+1).
    const double ac = a - c, bc = b - c, ab = a - b, cb = c - b + 1, ba = b - a + 1, ca = c - a + 1;
    r += beyond(dd<2, 0, 0, 0>(v), dd<2, 1, 0, 0>(v), dd<2, 0, 1, 0>(v), dd<2, 1, 1, 0>(v), ac, bc, 1 - c, -1);
    r += beyond(dd<1, 0, 0, -1>(v), dd<1, 1, 0, -1>(v), dd<1, 0, 0, 0>(v), dd<1, 1, 0, 0>(v), ab, cb, 1 - b, -1);
    r += beyond(dd<0, 0, -1, -1>(v), dd<0, 0, 0, -1>(v), dd<0, 0, -1, 0>(v), dd<0, 0, 0, 0>(v), ba, ca, 1 - a, -1);
    r += beyond(dd<0, 1, 0, 0>(v), dd<0, 1, 1, 0>(v), dd<0, 1, 0, 1>(v), dd<0, 1, 1, 1>(v), ba, ca, a, 1);
    r += beyond(dd<1, 1, 1, 0>(v), dd<1, 2, 1, 0>(v), dd<1, 1, 1, 1>(v), dd<1, 2, 1, 1>(v), ab, cb, b, 1);
    r += beyond(dd<2, 1, 1, 1>(v), dd<2, 2, 1, 1>(v), dd<2, 1, 2, 1>(v), dd<2, 2, 2, 1>(v), ac, bc, c, 1);
    return r;
}

}  // namespace

double bcc_quintic_pp(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    double v[32];
    quintic_gather(cs, fo, v);
    return tetrahedron_polynomial(v, fo.a, fo.b, fo.c);
}

}  // namespace bcc
