// Cosine-weighted B-splines (Csébfalvi 2013; CPU: bcc_cosine_weighted.cpp): the tensor
// B-spline of each coset, blended by W(p) = (3 + cos(pi p.x) + cos(pi p.y) + cos(pi p.z)) / 6
// (1 on the primary coset, 0 on the secondary) instead of averaged. NN fetches in pp-form
// (the cosines once) or B-form (the kernel psi(d) = phi(d / 2) W(d) at every tap), or LIN.
#include "storage_bcc_cosets.glsl"

// Reduced to [-1, 1] first: far from the origin float pi * x would lose the digits.
vec3 cos_pi(vec3 x) {
    return cos(3.14159265358979 * (x - 2.0 * floor(0.5 * x + 0.5)));
}

float cosine_weight(vec3 x) {
    vec3 c = cos_pi(x);
    return (3.0 + c.x + c.y + c.z) / 6.0;
}

#ifdef FORM_B
float cosine_weighted_coset_b(sampler3D tex, vec3 p, int c, int degree) {
    ivec3 first = ivec3(floor(0.5 * (p - float(c)))) - degree / 2;
    float sum = 0.0;
    for (int k = 0; k <= degree; ++k)
        for (int j = 0; j <= degree; ++j)
            for (int i = 0; i <= degree; ++i) {
                ivec3 n = first + ivec3(i, j, k);
                vec3 d = p - vec3(2 * n + c);
                float w = bspline_value(degree, 0.5 * d.x) * bspline_value(degree, 0.5 * d.y) *
                          bspline_value(degree, 0.5 * d.z) * cosine_weight(d);
                sum += w * cc_texel(tex, n);
            }
    return sum;
}
#endif

float bcc_cosine_weighted(vec3 p, int degree) {
#ifdef FORM_B
    return cosine_weighted_coset_b(u_coset0, p, 0, degree) + cosine_weighted_coset_b(u_coset1, p, 1, degree);
#else
    float w = cosine_weight(p);
    return w * tensor_bspline(u_coset0, 0.5 * p, degree) +
           (1.0 - w) * tensor_bspline(u_coset1, 0.5 * (p - 1.0), degree);
#endif
}
