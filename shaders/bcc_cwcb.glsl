// Cosine-weighted tricubic B-spline (CWCB): 2 x 64 NN fetches or 2 x 8 LIN fetches.
#include "cosine_weighted.glsl"

float bcc_cwcb(vec3 p) {
    return bcc_cosine_weighted(p, 3);
}
