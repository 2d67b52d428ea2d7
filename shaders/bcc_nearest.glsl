// Nearest BCC point (its Voronoi cell is a truncated octahedron): the closer of the
// nearest primary and the nearest secondary point, ties to the primary as on the CPU
// (bcc_nearest.cpp).
#include "storage_bcc_interleaved.glsl"

float bcc_nearest(vec3 p) {
    ivec3 e = 2 * ivec3(floor(0.5 * p + 0.5));
    // floor((p - 1) / 2 + 1/2) = floor(p / 2), without the rounding of p - 1.
    ivec3 o = 2 * ivec3(floor(0.5 * p)) + 1;
    vec3 de = p - vec3(e), dodd = p - vec3(o);
    return dot(de, de) <= dot(dodd, dodd) ? bcc_fetch(e) : bcc_fetch(o);
}
