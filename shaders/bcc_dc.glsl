// DC-spline (Domonkos & Csébfalvi 2010; CPU: bcc_dc_spline.cpp): trilinear interpolation on
// the unit cube of the doubled grid that holds p. Its even corner E (primary coset) and odd
// corner O = E + s (secondary) are samples; E moved along axis u to the odd side is the mean
// of E and E + 2 s_u e_u, O moved along u the mean of O and O - 2 s_u e_u. 8 NN fetches, or
// 6 LIN fetches on the coset textures.
#include "storage_bcc_cosets.glsl"

float dc_hat(vec3 d) {
    vec3 h = max(1.0 - abs(d), 0.0);
    return h.x * h.y * h.z;
}

// The kernel: psi(d) = L(d) + (1/2) sum over the six unit axis vectors e of L(d - e).
float dc_kernel(vec3 d) {
    vec3 x = vec3(1.0, 0.0, 0.0), y = vec3(0.0, 1.0, 0.0), z = vec3(0.0, 0.0, 1.0);
    return dc_hat(d) + 0.5 * (dc_hat(d - x) + dc_hat(d + x) + dc_hat(d - y) + dc_hat(d + y) + dc_hat(d - z) +
                              dc_hat(d + z));
}

float bcc_dc(vec3 p) {
    vec3 f = floor(p);
    ivec3 odd = ivec3(f) & 1;
    ivec3 E = ivec3(f) + odd, s = 1 - 2 * odd, O = E + s;
    vec3 a = mix(1.0 - (p - f), p - f, vec3(odd));  // E's hat weight per axis
    vec3 b = 1.0 - a;                               // O's
    // Trilinear weights of E and O moved along x, y, z.
    vec3 wem = vec3(b.x * a.y * a.z, a.x * b.y * a.z, a.x * a.y * b.z);
    vec3 wom = vec3(a.x * b.y * b.z, b.x * a.y * b.z, b.x * b.y * a.z);
#ifdef FETCH_LIN
    // Coset coordinates of E and O; h: half a coset step from E toward O.
    vec3 e = 0.5 * vec3(E), o = 0.5 * vec3(O - 1), h = 0.5 * vec3(s);
    // E and E moved along x together are one fetch on the x line through E, at p's own x
    // (weights (a.x + b.x / 2, b.x / 2) on E and E + 2 s_x), weighted by a.y a.z; likewise O.
    float sum = a.y * a.z * cc_lin(u_coset0, vec3(0.5 * p.x, e.y, e.z)) +
                b.y * b.z * cc_lin(u_coset1, vec3(0.5 * (p.x - 1.0), o.y, o.z));
    // The corners moved along y and z: a mean of two texels is one fetch at their midpoint.
    sum += wem.y * cc_lin(u_coset0, vec3(e.x, e.y + h.y, e.z)) + wem.z * cc_lin(u_coset0, vec3(e.x, e.y, e.z + h.z));
    sum += wom.y * cc_lin(u_coset1, vec3(o.x, o.y - h.y, o.z)) + wom.z * cc_lin(u_coset1, vec3(o.x, o.y, o.z - h.z));
    return sum;
#else
    ivec3 ie = E >> 1, io = O >> 1;  // coset indices E / 2 and (O - 1) / 2
    float ce = cc_texel(u_coset0, ie), co = cc_texel(u_coset1, io);
#ifdef FORM_B
    float sum = ce * dc_kernel(p - vec3(E)) + co * dc_kernel(p - vec3(O));
#else
    float sum = ce * a.x * a.y * a.z + co * b.x * b.y * b.z;
#endif
    for (int u = 0; u < 3; ++u) {
        ivec3 m = ivec3(0);
        m[u] = s[u];
        float cn = cc_texel(u_coset0, ie + m), on = cc_texel(u_coset1, io - m);
#ifdef FORM_B
        sum += cn * dc_kernel(p - vec3(E + 2 * m)) + on * dc_kernel(p - vec3(O - 2 * m));
#else
        sum += 0.5 * (wem[u] * (ce + cn) + wom[u] * (co + on));
#endif
    }
    return sum;
#endif
}
