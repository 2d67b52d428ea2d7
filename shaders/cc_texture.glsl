// One CC grid in one R32F 3D texture: NN and LIN fetches, both clamp-to-edge, and the
// tensor-product uniform B-splines of degree 1 and 3 on it in the variants of Table 1:
// NN fetches in pp-form (separable weights) or B-form (the kernel at every tap), or LIN
// fetches (FETCH_LIN).
#include "lattice.glsl"

// texelFetch ignores wrap modes, so the clamp-to-edge is done here.
float cc_texel(sampler3D t, ivec3 i) {
#ifdef COUNT_FETCHES
    ++g_fetches;
#endif
    return texelFetch(t, clamp(i + u_pad, ivec3(0), textureSize(t, 0) - 1), 0).r;
}

// The sampler's CLAMP_TO_EDGE clamps each of the eight texels it blends, the same
// clamp-to-edge as cc_texel's.
float cc_lin(sampler3D t, vec3 q) {
#ifdef COUNT_FETCHES
    ++g_fetches;
#endif
    return texture(t, (q + float(u_pad) + 0.5) / vec3(textureSize(t, 0))).r;
}

// Weights of the taps floor(q) - degree/2 + n, n = 0..degree, at fraction t.
vec4 bspline_weights(int degree, float t) {
    if (degree == 1) return vec4(1.0 - t, t, 0.0, 0.0);
    float s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    return vec4(s * s * s, 3.0 * t3 - 6.0 * t2 + 4.0, -3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0, t3) / 6.0;
}

float bspline_value(int degree, float x) {
    x = abs(x);
    if (degree == 1) return max(1.0 - x, 0.0);
    if (x < 1.0) return (4.0 - 6.0 * x * x + 3.0 * x * x * x) / 6.0;
    if (x < 2.0) return (2.0 - x) * (2.0 - x) * (2.0 - x) / 6.0;
    return 0.0;
}

#ifdef FETCH_LIN
// Sigg & Hadwiger (GPU Gems 2, ch. 20): on each axis w0 f(i-1) + w1 f(i) is (w0 + w1)
// times one linear fetch between i-1 and i, and likewise for the taps i+1, i+2, so eight
// LIN fetches replace the 64 taps. Both sums are at least 1/6: no division by zero.
float tricubic_lin(sampler3D tex, vec3 q) {
    vec3 f = floor(q), t = q - f;
    vec4 wx = bspline_weights(3, t.x), wy = bspline_weights(3, t.y), wz = bspline_weights(3, t.z);
    vec3 g0 = vec3(wx.x + wx.y, wy.x + wy.y, wz.x + wz.y);
    vec3 g1 = vec3(wx.z + wx.w, wy.z + wy.w, wz.z + wz.w);
    vec3 s0 = f - 1.0 + vec3(wx.y, wy.y, wz.y) / g0;
    vec3 s1 = f + 1.0 + vec3(wx.w, wy.w, wz.w) / g1;
    float z0 = g0.y * (g0.x * cc_lin(tex, vec3(s0.x, s0.y, s0.z)) + g1.x * cc_lin(tex, vec3(s1.x, s0.y, s0.z))) +
               g1.y * (g0.x * cc_lin(tex, vec3(s0.x, s1.y, s0.z)) + g1.x * cc_lin(tex, vec3(s1.x, s1.y, s0.z)));
    float z1 = g0.y * (g0.x * cc_lin(tex, vec3(s0.x, s0.y, s1.z)) + g1.x * cc_lin(tex, vec3(s1.x, s0.y, s1.z))) +
               g1.y * (g0.x * cc_lin(tex, vec3(s0.x, s1.y, s1.z)) + g1.x * cc_lin(tex, vec3(s1.x, s1.y, s1.z)));
    return g0.z * z0 + g1.z * z1;
}
#endif

// degree is a constant at every call site, so the branches on it fold away.
float tensor_bspline(sampler3D tex, vec3 q, int degree) {
#ifdef FETCH_LIN
    return degree == 1 ? cc_lin(tex, q) : tricubic_lin(tex, q);
#else
    vec3 f = floor(q);
    ivec3 first = ivec3(f) - degree / 2;
#ifndef FORM_B
    vec3 t = q - f;
    vec4 wx = bspline_weights(degree, t.x), wy = bspline_weights(degree, t.y), wz = bspline_weights(degree, t.z);
#endif
    float sum = 0.0;
    for (int k = 0; k <= degree; ++k)
        for (int j = 0; j <= degree; ++j)
            for (int i = 0; i <= degree; ++i) {
                ivec3 n = first + ivec3(i, j, k);
#ifdef FORM_B
                vec3 d = q - vec3(n);
                float w = bspline_value(degree, d.x) * bspline_value(degree, d.y) * bspline_value(degree, d.z);
#else
                float w = wx[i] * wy[j] * wz[k];
#endif
                sum += w * cc_texel(tex, n);
            }
    return sum;
#endif
}
