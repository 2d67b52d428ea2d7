// Trilinear BCC B-spline (Csébfalvi & Hadwiger): 2 x 8 NN fetches or 2 x 1 LIN fetches.
#include "storage_bcc_cosets.glsl"

float bcc_trilinear(vec3 p) {
    return bcc_coset_bspline(p, 1);
}
