// Cosine-weighted trilinear B-spline (CWLB): 2 x 8 NN fetches or 2 x 1 LIN fetches.
#include "cosine_weighted.glsl"

float bcc_cwlb(vec3 p) {
    return bcc_cosine_weighted(p, 1);
}
