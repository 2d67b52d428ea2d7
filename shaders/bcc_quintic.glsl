// Quintic box spline (§3.2.2; CPU: box_spline_quintic.cpp for Algorithm 1 and the B-form,
// box_spline_quintic_pp.cpp for the pp-form): 32 NN fetches, or 16 LIN fetches.
#include "box_spline.glsl"

// The 32 support points for a focus: BCC coordinates relative to its base in the sorted
// frame (a >= b >= c), the corners of the 7 unit cubes that p' + s(1,1,1), |s| <= 1,
// crosses. The CPU's kQuinticStencil.
const ivec3 QUINTIC_STENCIL[32] = ivec3[32](
    ivec3(-1, -1, 0), ivec3(-1, 0, -1), ivec3(0, -1, -1), ivec3(0, 0, 0), ivec3(0, 1, -1), ivec3(0, 1, 1),
    ivec3(1, -1, 0), ivec3(1, 0, -1), ivec3(1, 0, 1), ivec3(1, 1, 0), ivec3(1, 1, 2), ivec3(1, 2, 1),
    ivec3(2, 0, 0), ivec3(2, 1, 1), ivec3(2, 2, 0), ivec3(2, 2, 2), ivec3(-1, -1, -1), ivec3(-1, 0, 0),
    ivec3(0, -1, 0), ivec3(0, 0, -1), ivec3(0, 0, 1), ivec3(0, 1, 0), ivec3(1, -1, -1), ivec3(1, 0, 0),
    ivec3(1, 1, -1), ivec3(1, 1, 1), ivec3(1, 2, 0), ivec3(1, 2, 2), ivec3(2, 0, 1), ivec3(2, 1, 0),
    ivec3(2, 1, 2), ivec3(2, 2, 1));

// Stencil point s of focus f in the doubled grid: m[order[i]] = stencil[i], then M m.
ivec3 quintic_point(Focus f, int s) {
    ivec3 m = QUINTIC_STENCIL[s];
    return f.base + m.x * f.xa + m.y * f.xb + m.z * f.xc;
}

#ifdef FORM_B
// The pieces of Eqs. (7)-(10) times 960 (mu = 1/960, nu = 2/960, eta = 4/960), on the
// fundamental domain x >= y >= z >= 0.
float cube(float t) { return t * t * t; }
float piece_b(float x, float y, float z) {
    return cube(x + y - 4.0) * (-3.0 * x * y - 5.0 * z * z + 2.0 * x + 2.0 * y + 20.0 * z + x * x + y * y - 24.0);
}
float piece_t2(float x, float y, float z) {
    return 2.0 * cube(x + z - 2.0) * (x * x - 9.0 * x - 3.0 * x * z + 10.0 * y - 5.0 * y * y + 14.0 + 11.0 * z + z * z);
}
float piece_t3(float x, float y, float z) {
    return 2.0 * cube(y + z - 2.0) * (46.0 - 30.0 * x - z - y + 3.0 * z * y + 5.0 * x * x - y * y - z * z);
}
float piece_t4(float x, float y, float z) {
    return 4.0 * cube(x + y - 2.0) * (x * x + x - 3.0 * x * y - 5.0 * z * z + y * y + y - 6.0);
}
float piece_r3a(float x, float y, float z) {
    return cube(x + y - 4.0) * (-x * x + 8.0 * x + 3.0 * x * y - y * y + 5.0 * z * z - 16.0 - 12.0 * y);
}

// Algorithm 1, quintic, with R2 = B + T2 + T3 (docs/DESIGN.md §kernels: the printed R2 lacks T2).
float bsp_quintic(vec3 p) {
    vec3 s = box_fold(p);
    float x = s.x, y = s.y, z = s.z;
    float r;
    if (x + y > 4.0)
        return 0.0;
    else if (x + y < 2.0)
        r = piece_b(x, y, z) + piece_t2(x, y, z) + piece_t3(x, y, z) - piece_t4(x, y, z);
    else if (x + z < 2.0)
        r = piece_b(x, y, z) + piece_t2(x, y, z) + piece_t3(x, y, z);
    else if (y + z < 2.0)
        r = x - z > 2.0 ? piece_r3a(x, y, z) : piece_b(x, y, z) + piece_t3(x, y, z);
    else
        r = piece_b(x, y, z);
    return r * (1.0 / 960.0);
}
#endif

#ifdef FORM_B
// Two points per iteration, as in bcc_quartic.glsl: a 32-step loop over the 32-entry
// stencil is one Mesa always unrolls, bsp_quintic inlined 32 times at each reconstruction
// site of the ray caster.
float bcc_quintic(vec3 p) {
    Focus f = box_focus(p);
    float sum = 0.0;
    for (int k = 0; k < 16; ++k) {
        ivec3 g = quintic_point(f, 2 * k), h = quintic_point(f, 2 * k + 1);
        sum += bcc_fetch(g) * bsp_quintic(vec3(g) - p) + bcc_fetch(h) * bsp_quintic(vec3(h) - p);
    }
    return sum;
}

#elif defined(FETCH_LIN)
// The pp-form below is linear in the gathered values; its weights per value (the kernel at
// each stencil point, but without the B-form's 32 kernel evaluations) are its transpose:
// the central cube's trilinear polynomial and the six beyond-face terms, distributed to the
// points through the same differences. W is indexed like the pp-form's v.
#define WAT(i, j, k) W[(i) + 1 + 4 * ((j) + 1) + 16 * ((k) + 1)]
#define ADD_DD0(i, j, k, x) WAT((i) - 1, j, k) += (x); WAT(i, j, k) -= 2.0 * (x); WAT((i) + 1, j, k) += (x)
#define ADD_DD1(i, j, k, x) WAT(i, (j) - 1, k) += (x); WAT(i, j, k) -= 2.0 * (x); WAT(i, (j) + 1, k) += (x)
#define ADD_DD2(i, j, k, x) WAT(i, j, (k) - 1) += (x); WAT(i, j, k) -= 2.0 * (x); WAT(i, j, (k) + 1) += (x)

// quintic_beyond's result as weights of its corner values g00, g10, g01, g11.
vec4 quintic_beyond_weights(float u, float w, float len, float dir) {
    float l3 = len * len * len, s = len * dir * (1.0 / 12.0), q = len * len * (1.0 / 20.0);
    return l3 * vec4((1.0 - u) * (1.0 - w) * (1.0 / 6.0) + s * (u + w - 2.0) + q,
                     u * (1.0 - w) * (1.0 / 6.0) + s * (1.0 - u - w) - q,
                     (1.0 - u) * w * (1.0 / 6.0) + s * (1.0 - u - w) - q, u * w * (1.0 / 6.0) + s * (u + w) + q);
}

// The 32 stencil points as 16 pairs one coset step apart along an axis (stencil offsets
// differing by (1,1,0), (1,0,1) or (0,1,1): xi_i + xi_j = 2 e_k), a perfect matching of each
// coset's 16 points: (x, y) on the base's coset (even offset sums), (z, w) on the other.
// One LIN fetch per pair; the weights are >= 0 (tests/test_kernel_traits.cpp).
const ivec4 QUINTIC_PAIRS[8] = ivec4[8](ivec4(0, 3, 16, 18), ivec4(1, 4, 17, 20), ivec4(2, 7, 19, 24),
                                        ivec4(5, 11, 21, 26), ivec4(6, 12, 22, 23), ivec4(8, 13, 25, 27),
                                        ivec4(9, 14, 28, 30), ivec4(10, 15, 29, 31));

float quintic_weight(float W[64], int s) {
    ivec3 m = QUINTIC_STENCIL[s];
    return WAT(m.x, m.y, m.z);
}

float bcc_quintic(vec3 p) {
    Focus f = box_focus(p);
    float a = f.a, b = f.b, c = f.c;
    float W[64];
    for (int i = 0; i < 64; ++i) W[i] = 0.0;
    // The central cube: the coefficients of its monomials t_ijk, then Moebius-inverted to its
    // corners.
    float c100 = a, c010 = b, c001 = c;
    float c110 = a * b + 1.0 / 6.0, c101 = a * c + 1.0 / 6.0, c011 = b * c + 1.0 / 6.0;
    float c111 = a * b * c + (a + b + c) * (1.0 / 6.0);
    WAT(1, 1, 1) = c111;
    WAT(1, 1, 0) = c110 - c111;
    WAT(1, 0, 1) = c101 - c111;
    WAT(0, 1, 1) = c011 - c111;
    WAT(1, 0, 0) = c100 - c110 - c101 + c111;
    WAT(0, 1, 0) = c010 - c110 - c011 + c111;
    WAT(0, 0, 1) = c001 - c101 - c011 + c111;
    WAT(0, 0, 0) = 1.0 - c100 - c010 - c001 + c110 + c101 + c011 - c111;
    float ac = a - c, bc = b - c, ab = a - b, cb = c - b + 1.0, ba = b - a + 1.0, ca = c - a + 1.0;
    vec4 k = quintic_beyond_weights(ac, bc, 1.0 - c, -1.0);
    ADD_DD2(0, 0, 0, k.x); ADD_DD2(1, 0, 0, k.y); ADD_DD2(0, 1, 0, k.z); ADD_DD2(1, 1, 0, k.w);
    k = quintic_beyond_weights(ab, cb, 1.0 - b, -1.0);
    ADD_DD1(0, 0, -1, k.x); ADD_DD1(1, 0, -1, k.y); ADD_DD1(0, 0, 0, k.z); ADD_DD1(1, 0, 0, k.w);
    k = quintic_beyond_weights(ba, ca, 1.0 - a, -1.0);
    ADD_DD0(0, -1, -1, k.x); ADD_DD0(0, 0, -1, k.y); ADD_DD0(0, -1, 0, k.z); ADD_DD0(0, 0, 0, k.w);
    k = quintic_beyond_weights(ba, ca, a, 1.0);
    ADD_DD0(1, 0, 0, k.x); ADD_DD0(1, 1, 0, k.y); ADD_DD0(1, 0, 1, k.z); ADD_DD0(1, 1, 1, k.w);
    k = quintic_beyond_weights(ab, cb, b, 1.0);
    ADD_DD1(1, 1, 0, k.x); ADD_DD1(2, 1, 0, k.y); ADD_DD1(1, 1, 1, k.z); ADD_DD1(2, 1, 1, k.w);
    k = quintic_beyond_weights(ac, bc, c, 1.0);
    ADD_DD2(1, 1, 1, k.x); ADD_DD2(2, 1, 1, k.y); ADD_DD2(1, 2, 1, k.z); ADD_DD2(2, 2, 1, k.w);
    bool base_odd = (f.base.x & 1) == 1;
    float sum = 0.0;
    // 8 steps over the 8 pairs of pairs: Mesa unrolls this loop, so every W index is a constant.
    for (int i = 0; i < 8; ++i) {
        ivec4 s = QUINTIC_PAIRS[i];
        vec3 qa, qb;
        float wa, wb;
        lin_pair(quintic_point(f, s.x), quintic_point(f, s.y), quintic_weight(W, s.x), quintic_weight(W, s.y), qa, wa);
        lin_pair(quintic_point(f, s.z), quintic_point(f, s.w), quintic_weight(W, s.z), quintic_weight(W, s.w), qb, wb);
        sum += lin_two_cosets(base_odd, qa, wa, qb, wb);
    }
    return sum;
}

#else
// pp-form: one polynomial on the tetrahedron of focus. In BCC coordinates the quintic is
// the trilinear B-spline smoothed by a hat along the diagonal,
//     f(p') = integral_{-1}^{1} (1-|s|) T(p' + s(1,1,1)) ds,
// T the trilinear interpolant. Integrate the central cube's trilinear polynomial over the
// whole segment, then add per face the segment crosses the change of polynomial beyond it.

// integral_0^L (L-t) t G(u + dir t, w + dir t) dt, G bilinear with corner values g00,
// g10 (u=1), g01 (w=1), g11.
float quintic_beyond(float g00, float g10, float g01, float g11, float u, float w, float len, float dir) {
    float gu = g10 - g00, gw = g01 - g00, guw = g11 - g10 - g01 + g00;
    float g = g00 + gu * u + (gw + guw * u) * w;
    float slope = gu + gw + guw * (u + w);
    return len * len * len * (g * (1.0 / 6.0) + len * (dir * slope * (1.0 / 12.0) + len * guw * (1.0 / 20.0)));
}

// The gathered values by sorted-frame coordinate, each in [-1, 2].
#define AT(i, j, k) v[(i) + 1 + 4 * ((j) + 1) + 16 * ((k) + 1)]
// Second differences along sorted axis 0, 1, 2 at (i, j, k).
#define DD0(i, j, k) (AT((i) - 1, j, k) - 2.0 * AT(i, j, k) + AT((i) + 1, j, k))
#define DD1(i, j, k) (AT(i, (j) - 1, k) - 2.0 * AT(i, j, k) + AT(i, (j) + 1, k))
#define DD2(i, j, k) (AT(i, j, (k) - 1) - 2.0 * AT(i, j, k) + AT(i, j, (k) + 1))

float bcc_quintic(vec3 p) {
    Focus f = box_focus(p);
    float v[64];
    for (int s = 0; s < 32; ++s) {
        ivec3 m = QUINTIC_STENCIL[s];
        AT(m.x, m.y, m.z) = bcc_fetch(quintic_point(f, s));
    }
    float a = f.a, b = f.b, c = f.c;
    // Central cube in monomial form; the hat's moments are 1, 0, 1/6, 0, so its integral
    // along the diagonal is T0(p') + (1/12) d^2/ds^2 T0.
    float t000 = AT(0, 0, 0);
    float t100 = AT(1, 0, 0) - t000, t010 = AT(0, 1, 0) - t000, t001 = AT(0, 0, 1) - t000;
    float t110 = AT(1, 1, 0) - AT(1, 0, 0) - AT(0, 1, 0) + t000;
    float t101 = AT(1, 0, 1) - AT(1, 0, 0) - AT(0, 0, 1) + t000;
    float t011 = AT(0, 1, 1) - AT(0, 1, 0) - AT(0, 0, 1) + t000;
    float t111 = AT(1, 1, 1) - AT(1, 1, 0) - AT(1, 0, 1) - AT(0, 1, 1) + AT(1, 0, 0) + AT(0, 1, 0) + AT(0, 0, 1) - t000;
    float r = t000 + a * (t100 + b * (t110 + c * t111) + c * t101) + b * (t010 + c * t011) + c * t001 +
              (1.0 / 6.0) * (t110 + t101 + t011 + t111 * (a + b + c));
    // Backwards (s < 0) across z=0, y=0, x=0; forwards across x=1, y=1, z=1, in face-local
    // coordinates where the segment meets the face.
    float ac = a - c, bc = b - c, ab = a - b, cb = c - b + 1.0, ba = b - a + 1.0, ca = c - a + 1.0;
    r += quintic_beyond(DD2(0, 0, 0), DD2(1, 0, 0), DD2(0, 1, 0), DD2(1, 1, 0), ac, bc, 1.0 - c, -1.0);
    r += quintic_beyond(DD1(0, 0, -1), DD1(1, 0, -1), DD1(0, 0, 0), DD1(1, 0, 0), ab, cb, 1.0 - b, -1.0);
    r += quintic_beyond(DD0(0, -1, -1), DD0(0, 0, -1), DD0(0, -1, 0), DD0(0, 0, 0), ba, ca, 1.0 - a, -1.0);
    r += quintic_beyond(DD0(1, 0, 0), DD0(1, 1, 0), DD0(1, 0, 1), DD0(1, 1, 1), ba, ca, a, 1.0);
    r += quintic_beyond(DD1(1, 1, 0), DD1(2, 1, 0), DD1(1, 1, 1), DD1(2, 1, 1), ab, cb, b, 1.0);
    r += quintic_beyond(DD2(1, 1, 1), DD2(2, 1, 1), DD2(1, 2, 1), DD2(2, 2, 1), ac, bc, c, 1.0);
    return r;
}
#endif
