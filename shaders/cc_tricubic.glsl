// Tricubic (uniform cubic) B-spline on the CC grid: 64 NN fetches or 8 LIN fetches.
#include "storage_cc.glsl"

float cc_tricubic(vec3 p) {
    return tensor_bspline(u_volume, p, 3);
}
