// BCC data as two CC textures, one per coset (Csébfalvi & Hadwiger's storage), so that the
// tensor B-spline on each coset can use LIN fetches. Coset c holds the doubled-grid points
// 2i + c, so its own index coordinate at p is (p - c) / 2.
#include "cc_texture.glsl"

uniform sampler3D u_coset0;
uniform sampler3D u_coset1;

// The BCC B-splines: the mean of the same tensor B-spline on each coset.
float bcc_coset_bspline(vec3 p, int degree) {
    return 0.5 * (tensor_bspline(u_coset0, 0.5 * p, degree) + tensor_bspline(u_coset1, 0.5 * (p - 1.0), degree));
}
