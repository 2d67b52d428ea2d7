// Nearest neighbour on the CC grid, rounding half up as the CPU does (cc_nearest.cpp).
#include "storage_cc.glsl"

float cc_nearest(vec3 p) {
    return cc_texel(u_volume, ivec3(floor(p + 0.5)));
}
