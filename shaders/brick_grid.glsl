// Empty-space skipping (docs/DESIGN.md §render; the classes come from lib/render/brick_grid.cpp).
// The box is cut into cubic bricks of u_brick lattice units, and u_brick_class holds, per
// brick, what a ray may know there without sampling: nothing (BRICK_MARCH), or that every
// reconstruction in it is below the iso-value / transparent (BRICK_BELOW) or at or above
// it (BRICK_ABOVE). A ray's samples are taken in runs: the samples from `first` on that lie
// in the brick holding sample `first`, up to where the ray leaves that brick. The runs never
// move a sample (sample i stays at t_start + i step), so skipping changes which samples are
// reconstructed, never where; the brick's bound reaches half a lattice unit beyond it, for
// the sample positions float rounding puts just past the exit. Without SKIP a run is the
// whole ray.

const int BRICK_MARCH = 0, BRICK_BELOW = 1, BRICK_ABOVE = 2;

#ifdef SKIP
uniform sampler3D u_brick_class;  // R32F, NEAREST: class + 4 x skip radius, per brick
uniform float u_brick;            // brick side, lattice units
#endif

// The last sample (<= last) of the run that starts at sample `first`, at distance t along
// the ray o + t d (lattice coordinates); cls: the run's class.
int brick_run(vec3 o, vec3 d, float t, float t_start, float step, int first, int last, out int cls) {
#ifdef SKIP
    ivec3 n = textureSize(u_brick_class, 0);
    ivec3 b = clamp(ivec3(floor((o + t * d) / u_brick)), ivec3(0), n - 1);
    int code = int(texelFetch(u_brick_class, b, 0).r);
    cls = code & 3;
    // Every brick within r of b has b's class: the run ends where the ray leaves their cube.
    float r = float(code >> 2);
    vec3 inv = 1.0 / vec3(nonzero(d.x), nonzero(d.y), nonzero(d.z));
    vec3 lo = (vec3(b) - r) * u_brick;
    vec3 t_out = max((lo - o) * inv, (lo + (2.0 * r + 1.0) * u_brick - o) * inv);
    float t_exit = min(min(t_out.x, t_out.y), t_out.z);
    return int(clamp(floor((t_exit - t_start) / step), float(first), float(last)));
#else
    cls = BRICK_MARCH;
    return last;
#endif
}
