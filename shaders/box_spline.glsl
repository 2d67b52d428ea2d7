// What the box splines share (Finkbeiner et al. 2010, §3; CPU: box_spline.h), in
// doubled-grid units. In BCC coordinates p' = M^-1 p = ((x+y)/2, (x+z)/2, (y+z)/2) the
// lattice is Z^3 and both splines are one polynomial per Kuhn tetrahedron: sorting the
// fractional parts of p' (the focus) names the tetrahedron and, for every support point
// at once, which piece of the kernel applies.
#include "storage_bcc_box.glsl"

// The columns of M (Eq. 1): xi_1, xi_2, xi_3.
const ivec3 XI[3] = ivec3[3](ivec3(1, 1, -1), ivec3(1, -1, 1), ivec3(-1, 1, 1));

// The axis order of the fractions by key = (f0<f1) | (f1<f2)<<1 | (f0<f2)<<2; keys 3 and 4
// cannot occur. The same table as the CPU's kFocusOrder, so ties break alike.
const ivec3 FOCUS_ORDER[8] = ivec3[8](ivec3(0, 1, 2), ivec3(1, 0, 2), ivec3(0, 2, 1), ivec3(0, 1, 2),
                                      ivec3(0, 1, 2), ivec3(1, 2, 0), ivec3(2, 0, 1), ivec3(2, 1, 0));

struct Focus {
    ivec3 base;        // M floor(p'): a lattice point, doubled grid
    ivec3 xa, xb, xc;  // M e_i for the axes of the largest, middle and smallest fraction
    float a, b, c;     // the fractions, a >= b >= c
};

Focus box_focus(vec3 p) {
    vec3 q = 0.5 * vec3(p.x + p.y, p.x + p.z, p.y + p.z);
    vec3 fl = floor(q);
    vec3 f = q - fl;
    ivec3 m = ivec3(fl);
    ivec3 order = FOCUS_ORDER[int(f.x < f.y) | int(f.y < f.z) << 1 | int(f.x < f.z) << 2];
    Focus o;
    o.base = ivec3(m.x + m.y - m.z, m.x - m.y + m.z, -m.x + m.y + m.z);
    o.xa = XI[order.x];
    o.xb = XI[order.y];
    o.xc = XI[order.z];
    o.a = f[order.x];
    o.b = f[order.y];
    o.c = f[order.z];
    return o;
}

// Algorithm 1, lines 2-3: into the fundamental domain x >= y >= z >= 0.
vec3 box_fold(vec3 x) {
    x = abs(x);
    if (x.x < x.y) x.xy = x.yx;
    if (x.y < x.z) x.yz = x.zy;
    if (x.x < x.y) x.xy = x.yx;
    return x;
}

// The quartic's frame (CPU: CubeFocus in box_spline.h): the unit cube of the doubled grid
// holding p, reflected so that its lattice corners are (0,0,0) and (1,1,1) from `origin`,
// then sorted: p = origin + x ex + y ey + z ez with x >= y >= z in [0,1].
struct CubeFocus {
    ivec3 origin;
    ivec3 ex, ey, ez;  // signed unit vectors of the sorted, reflected axes
    float x, y, z;
};

CubeFocus cube_focus(vec3 p) {
    vec3 fl = floor(p);
    ivec3 g = ivec3(fl);
    // The lattice corner has every coordinate of g.x's parity: flip the others' axes.
    ivec3 flip = (g ^ g.x) & 1;
    vec3 t = p - fl;
    vec3 u = vec3(flip.x == 1 ? 1.0 - t.x : t.x, flip.y == 1 ? 1.0 - t.y : t.y, flip.z == 1 ? 1.0 - t.z : t.z);
    ivec3 order = FOCUS_ORDER[int(u.x < u.y) | int(u.y < u.z) << 1 | int(u.x < u.z) << 2];
    ivec3 sgn = 1 - 2 * flip;
    const ivec3 E[3] = ivec3[3](ivec3(1, 0, 0), ivec3(0, 1, 0), ivec3(0, 0, 1));
    CubeFocus f;
    f.origin = g + flip;
    f.ex = sgn[order.x] * E[order.x];
    f.ey = sgn[order.y] * E[order.y];
    f.ez = sgn[order.z] * E[order.z];
    f.x = u[order.x];
    f.y = u[order.y];
    f.z = u[order.z];
    return f;
}
