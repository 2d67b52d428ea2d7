// What every storage layout shares. Reconstruction functions take lattice coordinates
// (DESIGN.md §2): CC index space, or the BCC doubled grid (primary coset at even u, v, w).
// Index 0 is the first sample inside the box; the u_pad samples stored on every side of
// each coset have negative indices, so a coset index i is texel i + u_pad.
uniform int u_pad;
