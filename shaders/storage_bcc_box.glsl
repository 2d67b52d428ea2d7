// The box splines' storage, chosen by the fetch mode: NN fetches from the paper's one
// interleaved texture (Fig. 6); LIN fetches from the two coset textures, where a linear
// fetch along one axis blends two samples of the same coset and nothing else.
#include "lattice.glsl"
#ifdef FETCH_LIN
#include "storage_bcc_cosets.glsl"

// One LIN fetch in place of the same-coset points g1 and g2 (one axis step of the coset
// apart) with weights w1, w2: w1 f(g1) + w2 f(g2) = (w1 + w2) f(g1 + t (g2 - g1)), t =
// w2 / (w1 + w2), which needs both weights >= 0. A box spline is non-negative everywhere
// (a convolution of non-negative functions; tests/test_kernel_traits.cpp samples it), so
// only float round-off can dip below 0, and that is cut off. q: the fetch point in the
// coordinates of the points' coset texture; w: its weight.
void lin_pair(ivec3 g1, ivec3 g2, float w1, float w2, out vec3 q, out float w) {
    w1 = max(w1, 0.0);
    w2 = max(w2, 0.0);
    w = w1 + w2;
    float t = w > 0.0 ? w2 / w : 0.0;
    q = 0.5 * (mix(vec3(g1), vec3(g2), t) - float(g1.x & 1));
}

// The fetch (qa, wa) on the coset of the focus's base and (qb, wb) on the other, each from
// its texture. The textures are picked by selecting the coordinates, not by branching, so
// that SIMD lanes whose bases lie on different cosets do not run both fetches.
float lin_two_cosets(bool base_odd, vec3 qa, float wa, vec3 qb, float wb) {
    vec3 q0 = base_odd ? qb : qa, q1 = base_odd ? qa : qb;
    float w0 = base_odd ? wb : wa, w1 = base_odd ? wa : wb;
    return w0 * cc_lin(u_coset0, q0) + w1 * cc_lin(u_coset1, q1);
}
#else
#include "storage_bcc_interleaved.glsl"
#endif
