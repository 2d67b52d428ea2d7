// What every storage layout shares. Reconstruction functions take lattice coordinates
// (docs/DESIGN.md §lattices): CC index space, or the BCC doubled grid (primary coset at even u, v, w).
// Index 0 is the first sample inside the box; the u_pad samples stored on every side of
// each coset have negative indices, so a coset index i is texel i + u_pad.
uniform int u_pad;

#ifdef COUNT_FETCHES
// Debug (bccvol render --count-fetches): every texture fetch adds one, so that Table 1's
// counts are measured in the shader itself rather than taken on trust.
int g_fetches = 0;
#endif
