// Linear box spline (§3.2.1; CPU: box_spline_linear.cpp): 4 NN fetches, or 2 LIN fetches.
#include "box_spline.glsl"

// Algorithm 1, linear: the printed (2 - (x+y))/8 times 4, so that it interpolates.
float bsp_linear(vec3 x) {
    x = box_fold(x);
    return x.x + x.y > 2.0 ? 0.0 : 1.0 - 0.5 * (x.x + x.y);
}

float bcc_linear(vec3 p) {
    Focus f = box_focus(p);
    // The tetrahedron of focus in Eq. (12)'s order: each step adds one fraction's weight.
    ivec3 p1 = f.base, p4 = f.base + 1;
    ivec3 p2 = p1 + f.xa, p3 = p4 - f.xc;
#ifdef FETCH_LIN
    // The weights are 1 - a, a - b, b - c, c (all >= 0). p1 and p3 = p1 + (1,1,1) - xc lie
    // on the base's coset, p2 and p4 = p2 + (1,1,1) - xa on the other, and (1,1,1) - xi is
    // one coset step along an axis: each pair is one LIN fetch.
    vec3 qa, qb;
    float wa, wb;
    lin_pair(p1, p3, 1.0 - f.a, f.b - f.c, qa, wa);
    lin_pair(p2, p4, f.a - f.b, f.c, qb, wb);
    return lin_two_cosets((p1.x & 1) == 1, qa, wa, qb, wb);
#else
    float d1 = bcc_fetch(p1), d2 = bcc_fetch(p2), d3 = bcc_fetch(p3), d4 = bcc_fetch(p4);
#ifdef FORM_B
    return d1 * bsp_linear(vec3(p1) - p) + d2 * bsp_linear(vec3(p2) - p) + d3 * bsp_linear(vec3(p3) - p) +
           d4 * bsp_linear(vec3(p4) - p);
#else
    return d1 + f.a * (d2 - d1) + f.b * (d3 - d2) + f.c * (d4 - d3);
#endif
#endif
}
