// BCC data in one R32F texture, the paper's Fig. 6 layout: the doubled-grid point
// (u, v, w) is texel (u div 2, v div 2, w), so z slices alternate cosets (with padding:
// texel (u div 2 + pad, v div 2 + pad, w + 2 pad)). A LIN fetch would blend the two
// cosets, so this layout has NN fetches only, and each coset's clamp-to-edge is done
// here on coset indices.
#include "lattice.glsl"

uniform sampler3D u_bcc;

// g: all even (primary coset) or all odd (secondary); then g >> 1 (an arithmetic shift)
// is the coset index (g - c) / 2, negative g included.
float bcc_fetch(ivec3 g) {
#ifdef COUNT_FETCHES
    ++g_fetches;
#endif
    int c = g.x & 1;
    ivec3 n = textureSize(u_bcc, 0);
    ivec3 i = clamp((g >> 1) + u_pad, ivec3(0), ivec3(n.x - 1, n.y - 1, n.z / 2 - 1));
    return texelFetch(u_bcc, ivec3(i.xy, 2 * i.z + c), 0).r;
}
