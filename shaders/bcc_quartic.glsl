// Quartic box spline (Kim 2013; CPU: box_spline_quartic.cpp for the kernel and the B-form,
// box_spline_quartic_pp.cpp for the pp-form, box_spline_quartic_tails.h for the derivation):
// 30 NN fetches, or 16 LIN fetches.
#include "box_spline.glsl"

// The 30 support points for x >= y >= z in [0,1]^3, doubled-grid offsets from the origin in
// the sorted frame; slot 2k on the origin's coset, slot 2k+1 its image (1,1,1) - (m.z, m.y,
// m.x) on the other. The CPU's kQuarticStencil.
const ivec3 QUARTIC_STENCIL[30] = ivec3[30](
    ivec3(0, 0, 0), ivec3(1, 1, 1), ivec3(2, 0, 0), ivec3(1, 1, -1), ivec3(0, 2, 0), ivec3(1, -1, 1),
    ivec3(0, 0, 2), ivec3(-1, 1, 1), ivec3(-2, 0, 0), ivec3(1, 1, 3), ivec3(0, -2, 0), ivec3(1, 3, 1),
    ivec3(0, 0, -2), ivec3(3, 1, 1), ivec3(2, 2, 0), ivec3(1, -1, -1), ivec3(2, 0, 2), ivec3(-1, 1, -1),
    ivec3(0, 2, 2), ivec3(-1, -1, 1), ivec3(2, -2, 0), ivec3(1, 3, -1), ivec3(2, 0, -2), ivec3(3, 1, -1),
    ivec3(0, 2, -2), ivec3(3, -1, 1), ivec3(2, 2, 2), ivec3(-1, -1, -1), ivec3(2, 2, -2), ivec3(3, -1, -1));

ivec3 quartic_point(CubeFocus f, ivec3 m) { return f.origin + m.x * f.ex + m.y * f.ey + m.z * f.ez; }

// The masses of the linear box spline beyond the faces of a coset's nearest-neighbour cells
// (box_spline_quartic_tails.h), at x >= y >= z.
float quartic_pow4(float t) { return (t * t) * (t * t); }
float tail1_near(float x) { return quartic_pow4(1.0 + x) * (1.0 / 6.0) - quartic_pow4(x) * (2.0 / 3.0); }
float tail1_far(float x) { return quartic_pow4(1.0 - x) * (1.0 / 6.0); }
float tail2_same(float a, float b) {
    float s = a + b;
    return s * s * s * (2.0 - a + b) * (1.0 / 12.0) - quartic_pow4(b) * (1.0 / 3.0);
}
float tail2_opposite(float a, float b) {
    float d = a - b;
    return d * d * d * (2.0 - a - b) * (1.0 / 12.0);
}
float tail3_same(float x, float y, float z) {
    float s = y + z;
    return s * s * s * (2.0 * x - y + z) * (1.0 / 24.0) - quartic_pow4(z) * (1.0 / 6.0);
}
float tail3_opposite(float x, float y, float z) {
    float d = y - z;
    return d * d * d * (2.0 * x - y - z) * (1.0 / 24.0);
}

#if defined(FORM_B) || defined(FETCH_LIN)
// 8 x the weights of the even slots at x >= y >= z: the coefficient of each cell's sample in
// the per-coset sum once its tensor differences are expanded; the tails once, then sums.
void quartic_even_weights(float x, float y, float z, out float w[15]) {
    float nx = tail1_near(x), ny = tail1_near(y), nz = tail1_near(z);
    float fx = tail1_far(x), fy = tail1_far(y), fz = tail1_far(z);
    float sxy = tail2_same(x, y), sxz = tail2_same(x, z), syz = tail2_same(y, z);
    float oxy = tail2_opposite(x, y), oxz = tail2_opposite(x, z), oyz = tail2_opposite(y, z);
    float s3 = tail3_same(x, y, z), o3 = tail3_opposite(x, y, z);
    w[0] = 4.0 - nx - ny - nz - fx - fy - fz + sxy + sxz + syz + oxy + oxz + oyz - s3 - o3;
    w[1] = nx - sxy - sxz - oxy - oxz + s3 + o3;
    w[2] = ny - sxy - syz - oyz + s3 + o3;
    w[3] = nz - sxz - syz + s3;
    w[4] = fx;
    w[5] = fy - oxy;
    w[6] = fz - oxz - oyz + o3;
    w[7] = sxy - s3 - o3;
    w[8] = sxz - s3;
    w[9] = syz - s3;
    w[10] = oxy;
    w[11] = oxz - o3;
    w[12] = oyz - o3;
    w[13] = s3;
    w[14] = o3;
}
#endif

#ifdef FORM_B
// The kernel: the weight of the lattice point at the origin in p's cube frame.
float bsp_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    // The origin in the sorted frame: the frame's axes are signed unit vectors.
    ivec3 o = f.origin;
    ivec3 m = -ivec3(o.x * f.ex.x + o.y * f.ex.y + o.z * f.ex.z, o.x * f.ey.x + o.y * f.ey.y + o.z * f.ey.z,
                     o.x * f.ez.x + o.y * f.ez.y + o.z * f.ez.z);
    int slot = -1;
    for (int s = 0; s < 30; ++s)
        if (QUARTIC_STENCIL[s] == m) slot = s;
    if (slot < 0) return 0.0;
    // Odd slots are the even ones of the point reflection (1,1,1) - (z, y, x).
    bool odd = (slot & 1) == 1;
    float w[15];
    quartic_even_weights(odd ? 1.0 - f.z : f.x, odd ? 1.0 - f.y : f.y, odd ? 1.0 - f.x : f.z, w);
    return 0.125 * w[slot >> 1];
}

// Two slots per iteration, on purpose: Mesa's loop unrolling forces out any loop that indexes
// an array by its counter when the array's size is the trip count, and the 30-step loop over
// the 30 slots, unrolled with bsp_quartic (itself a 30-step search) inlined in it at each of
// the ray caster's eight reconstruction sites, made a 32x32 llvmpipe render run past 15
// minutes at 2.8 GB; this way it compiles in seconds.
float bcc_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    float sum = 0.0;
    for (int k = 0; k < 15; ++k) {
        ivec3 ge = quartic_point(f, QUARTIC_STENCIL[2 * k]), go = quartic_point(f, QUARTIC_STENCIL[2 * k + 1]);
        sum += bcc_fetch(ge) * bsp_quartic(vec3(ge) - p) + bcc_fetch(go) * bsp_quartic(vec3(go) - p);
    }
    return sum;
}

#elif defined(FETCH_LIN)
// Each coset's 15 points as 7 pairs one coset step apart along an axis (even slots 2i and
// 2j; the odd slots 2i+1, 2j+1 pair alike, being their point reflection) and one single
// point, slot 8 / 9: 15 is odd, so 8 fetches per coset is the least that pairs reach. The
// weights are >= 0 (tests/test_kernel_traits.cpp); the single point is a LIN fetch at
// its texel's centre.
const ivec2 QUARTIC_PAIRS[7] = ivec2[7](ivec2(0, 6), ivec2(1, 11), ivec2(2, 12), ivec2(3, 9), ivec2(5, 10),
                                        ivec2(7, 14), ivec2(8, 13));

float bcc_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    float we[15], wo[15];
    quartic_even_weights(f.x, f.y, f.z, we);
    quartic_even_weights(1.0 - f.z, 1.0 - f.y, 1.0 - f.x, wo);
    bool origin_odd = (f.origin.x & 1) == 1;
    vec3 qa, qb;
    float wa, wb;
    ivec3 ga = quartic_point(f, QUARTIC_STENCIL[8]), gb = quartic_point(f, QUARTIC_STENCIL[9]);
    lin_pair(ga, ga, we[4], 0.0, qa, wa);
    lin_pair(gb, gb, wo[4], 0.0, qb, wb);
    float sum = lin_two_cosets(origin_odd, qa, wa, qb, wb);
    for (int k = 0; k < 7; ++k) {
        ivec2 s = 2 * QUARTIC_PAIRS[k];
        lin_pair(quartic_point(f, QUARTIC_STENCIL[s.x]), quartic_point(f, QUARTIC_STENCIL[s.y]), we[s.x >> 1],
                 we[s.y >> 1], qa, wa);
        lin_pair(quartic_point(f, QUARTIC_STENCIL[s.x + 1]), quartic_point(f, QUARTIC_STENCIL[s.y + 1]),
                 wo[s.x >> 1], wo[s.y >> 1], qb, wb);
        sum += lin_two_cosets(origin_odd, qa, wa, qb, wb);
    }
    return 0.125 * sum;
}

#else
// pp-form: per coset, the tails times the tensor differences of the samples c (cells in
// the order of even slots: 0, +x, +y, +z, -x, -y, -z, ++0, +0+, 0++, +-0, +0-, 0+-, +++,
// ++-), 8 f_c at x >= y >= z.
float quartic_coset(float c[15], float x, float y, float z) {
    float px = c[1] - c[0], py = c[2] - c[0], pz = c[3] - c[0];
    float mx = c[4] - c[0], my = c[5] - c[0], mz = c[6] - c[0];
    float ppxy = c[7] - c[1] - py, ppxz = c[8] - c[1] - pz, ppyz = c[9] - c[2] - pz;
    float pmxy = c[10] - c[1] - my, pmxz = c[11] - c[1] - mz, pmyz = c[12] - c[2] - mz;
    float ppp = c[13] - c[9] - (c[8] - c[3]) - ppxy;
    float ppm = c[14] - c[12] - (c[11] - c[6]) - ppxy;
    return 4.0 * c[0] + px * tail1_near(x) + py * tail1_near(y) + pz * tail1_near(z) + mx * tail1_far(x) +
           my * tail1_far(y) + mz * tail1_far(z) + ppxy * tail2_same(x, y) + ppxz * tail2_same(x, z) +
           ppyz * tail2_same(y, z) + pmxy * tail2_opposite(x, y) + pmxz * tail2_opposite(x, z) +
           pmyz * tail2_opposite(y, z) + ppp * tail3_same(x, y, z) + ppm * tail3_opposite(x, y, z);
}

float bcc_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    float even[15], odd[15];
    for (int k = 0; k < 15; ++k) {
        even[k] = bcc_fetch(quartic_point(f, QUARTIC_STENCIL[2 * k]));
        odd[k] = bcc_fetch(quartic_point(f, QUARTIC_STENCIL[2 * k + 1]));
    }
    return 0.125 * (quartic_coset(even, f.x, f.y, f.z) + quartic_coset(odd, 1.0 - f.z, 1.0 - f.y, 1.0 - f.x));
}
#endif
