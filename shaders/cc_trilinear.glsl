// Trilinear B-spline on the CC grid: 8 NN fetches or 1 LIN fetch (Table 1).
#include "storage_cc.glsl"

float cc_trilinear(vec3 p) {
    return tensor_bspline(u_volume, p, 1);
}
