// Quartic box spline (Kim 2013; CPU: box_spline_quartic.cpp for the kernel and the B-form,
// box_spline_quartic_pp.cpp for the pp-form, box_spline_quartic_tails.h for the derivation):
// 30 NN fetches.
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

#ifdef FORM_B
// 8 x the weight of even slot k at x >= y >= z: the coefficient of that cell's sample in
// the per-coset sum once its tensor differences are expanded.
float quartic_even_weight(int k, float x, float y, float z) {
    if (k == 0)
        return 4.0 - tail1_near(x) - tail1_near(y) - tail1_near(z) - tail1_far(x) - tail1_far(y) - tail1_far(z) +
               tail2_same(x, y) + tail2_same(x, z) + tail2_same(y, z) + tail2_opposite(x, y) + tail2_opposite(x, z) +
               tail2_opposite(y, z) - tail3_same(x, y, z) - tail3_opposite(x, y, z);
    if (k == 1)
        return tail1_near(x) - tail2_same(x, y) - tail2_same(x, z) - tail2_opposite(x, y) - tail2_opposite(x, z) +
               tail3_same(x, y, z) + tail3_opposite(x, y, z);
    if (k == 2)
        return tail1_near(y) - tail2_same(x, y) - tail2_same(y, z) - tail2_opposite(y, z) + tail3_same(x, y, z) +
               tail3_opposite(x, y, z);
    if (k == 3) return tail1_near(z) - tail2_same(x, z) - tail2_same(y, z) + tail3_same(x, y, z);
    if (k == 4) return tail1_far(x);
    if (k == 5) return tail1_far(y) - tail2_opposite(x, y);
    if (k == 6) return tail1_far(z) - tail2_opposite(x, z) - tail2_opposite(y, z) + tail3_opposite(x, y, z);
    if (k == 7) return tail2_same(x, y) - tail3_same(x, y, z) - tail3_opposite(x, y, z);
    if (k == 8) return tail2_same(x, z) - tail3_same(x, y, z);
    if (k == 9) return tail2_same(y, z) - tail3_same(x, y, z);
    if (k == 10) return tail2_opposite(x, y);
    if (k == 11) return tail2_opposite(x, z) - tail3_opposite(x, y, z);
    if (k == 12) return tail2_opposite(y, z) - tail3_opposite(x, y, z);
    if (k == 13) return tail3_same(x, y, z);
    return tail3_opposite(x, y, z);
}

// The kernel: the weight of the lattice point at the origin in p's cube frame.
float bsp_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    // The origin in the sorted frame: the frame's axes are signed unit vectors.
    ivec3 o = f.origin;
    ivec3 m = -ivec3(o.x * f.ex.x + o.y * f.ex.y + o.z * f.ex.z, o.x * f.ey.x + o.y * f.ey.y + o.z * f.ey.z,
                     o.x * f.ez.x + o.y * f.ez.y + o.z * f.ez.z);
    for (int s = 0; s < 30; ++s)
        if (QUARTIC_STENCIL[s] == m)
            return 0.125 * ((s & 1) == 1 ? quartic_even_weight(s >> 1, 1.0 - f.z, 1.0 - f.y, 1.0 - f.x)
                                         : quartic_even_weight(s >> 1, f.x, f.y, f.z));
    return 0.0;
}

float bcc_quartic(vec3 p) {
    CubeFocus f = cube_focus(p);
    float sum = 0.0;
    for (int s = 0; s < 30; ++s) {
        ivec3 g = quartic_point(f, QUARTIC_STENCIL[s]);
        sum += bcc_fetch(g) * bsp_quartic(vec3(g) - p);
    }
    return sum;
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
