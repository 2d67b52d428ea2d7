// Tricubic BCC B-spline (Csébfalvi & Hadwiger): 2 x 64 NN fetches or 2 x 8 LIN fetches.
#include "storage_bcc_cosets.glsl"

float bcc_tricubic(vec3 p) {
    return bcc_coset_bspline(p, 3);
}
