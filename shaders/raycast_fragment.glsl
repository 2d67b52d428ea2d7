// bccvol render (docs/DESIGN.md §7; lib/render/ray_caster_gl.cpp drives it): one ray per pixel,
// clipped to the volume's world box and sampled every u_step (world units) from where it
// enters. RECONSTRUCT (a preamble #define naming the kernel's function, whose file comes
// before this one) takes lattice coordinates; world to lattice is a scale and an offset per
// axis, so the ray is carried into lattice coordinates once and sampled there, with t
// still the world distance from the eye.
//
// Iso-surface (default): the first crossing of u_iso along the ray, refined by bisection,
// its normal the gradient of the reconstruction by central differences, shaded by a
// headlight (Blinn-Phong). u_geometry: the pixel holds (normal, depth) instead of a colour.
// RAYCAST_TF: emission-absorption through a 1D transfer function, front to back.
// COUNT_FETCHES: the pixel holds (texture fetches, reconstructions) along its ray.

uniform vec2 u_size;                // pixels
uniform vec3 u_eye;                 // world
uniform vec3 u_forward;             // unit view direction
uniform vec3 u_right, u_up;         // camera axes scaled to the image plane's half extents at distance 1
uniform vec3 u_box_lo, u_box_hi;    // the volume's world box
uniform vec3 u_to_lattice;          // lattice = (world - u_box_lo) * u_to_lattice
uniform float u_step;               // world
uniform vec3 u_background;          // linear RGB

#ifdef RAYCAST_TF
uniform sampler1D u_tf;             // RGBA at equally spaced values over u_tf_range
uniform vec2 u_tf_range;
uniform float u_step_voxels;        // the step in voxels, for the opacity correction
#else
uniform float u_iso;
uniform float u_gradient_step;      // lattice units
uniform vec3 u_color;
uniform bool u_geometry;
#endif

out vec4 o_color;

#ifdef COUNT_FETCHES
int g_reconstructions = 0;
#endif

float volume_at(vec3 p) {
#ifdef COUNT_FETCHES
    ++g_reconstructions;
#endif
    return RECONSTRUCT(p);
}

// A ray parallel to a slab still gets finite slab distances of the right sign.
float nonzero(float x) {
    return abs(x) < 1e-20 ? 1e-20 : x;
}

// [t_near, t_far] of the ray inside the box (from the eye on); t_near >= t_far: it misses.
vec2 clip_to_box(vec3 dir) {
    vec3 inv = 1.0 / vec3(nonzero(dir.x), nonzero(dir.y), nonzero(dir.z));
    vec3 t0 = (u_box_lo - u_eye) * inv, t1 = (u_box_hi - u_eye) * inv;
    vec3 lo = min(t0, t1), hi = max(t0, t1);
    return vec2(max(max(lo.x, lo.y), max(lo.z, 0.0)), min(min(hi.x, hi.y), hi.z));
}

#ifdef RAYCAST_TF
vec4 transfer(float v) {
    float x = clamp((v - u_tf_range.x) / (u_tf_range.y - u_tf_range.x), 0.0, 1.0);
    float n = float(textureSize(u_tf, 0));
    return texture(u_tf, (x * (n - 1.0) + 0.5) / n);
}

// Front-to-back compositing; a is the opacity of one voxel, so a step of s voxels has
// 1 - (1 - a)^s. Stops once the ray is 99% opaque.
vec4 composite(vec3 o, vec3 d, vec2 span) {
    vec4 acc = vec4(0.0);
    int n = int(ceil((span.y - span.x) / u_step));
    for (int i = 0; i < n && acc.a < 0.99; ++i) {
        vec4 c = transfer(volume_at(o + (span.x + float(i) * u_step) * d));
        float a = 1.0 - pow(1.0 - c.a, u_step_voxels);
        acc += (1.0 - acc.a) * a * vec4(c.rgb, 1.0);
    }
    return acc;
}
#else
const int BISECTIONS = 10;  // the crossing to 1/1024 of a step

// The first t in span where the reconstruction crosses u_iso (either way).
bool first_crossing(vec3 o, vec3 d, vec2 span, out float t_hit) {
    int n = int(ceil((span.y - span.x) / u_step));
    float t0 = span.x, f0 = volume_at(o + t0 * d) - u_iso;
    for (int i = 1; i <= n; ++i) {
        float t1 = min(span.x + float(i) * u_step, span.y);
        float f1 = volume_at(o + t1 * d) - u_iso;
        if ((f0 < 0.0) != (f1 < 0.0)) {
            for (int k = 0; k < BISECTIONS; ++k) {
                float tm = 0.5 * (t0 + t1), fm = volume_at(o + tm * d) - u_iso;
                if ((fm < 0.0) == (f0 < 0.0)) {
                    t0 = tm;
                    f0 = fm;
                } else {
                    t1 = tm;
                }
            }
            t_hit = 0.5 * (t0 + t1);
            return true;
        }
        t0 = t1;
        f0 = f1;
    }
    return false;
}

// The unit gradient of the reconstruction in world space: central differences along the
// lattice axes, then d/dx = d/du du/dx.
vec3 world_normal(vec3 p, vec3 dir) {
    float h = u_gradient_step;
    vec3 g = vec3(volume_at(p + vec3(h, 0.0, 0.0)) - volume_at(p - vec3(h, 0.0, 0.0)),
                  volume_at(p + vec3(0.0, h, 0.0)) - volume_at(p - vec3(0.0, h, 0.0)),
                  volume_at(p + vec3(0.0, 0.0, h)) - volume_at(p - vec3(0.0, 0.0, h))) *
             u_to_lattice;
    float len = length(g);
    return len > 0.0 ? g / len : -dir;
}

// The light sits at the eye, so light, view and half vector all point back along the ray;
// two-sided, so that a surface seen from inside is lit too.
const float AMBIENT = 0.1, DIFFUSE = 0.75, SPECULAR = 0.3, SHININESS = 40.0;
vec3 headlight(vec3 n, vec3 dir) {
    float c = abs(dot(n, dir));
    return u_color * (AMBIENT + DIFFUSE * c) + vec3(SPECULAR * pow(c, SHININESS));
}
#endif

void main() {
    vec2 ndc = 2.0 * gl_FragCoord.xy / u_size - 1.0;
    vec3 dir = normalize(u_forward + ndc.x * u_right + ndc.y * u_up);
    vec2 span = clip_to_box(dir);
    vec3 o = (u_eye - u_box_lo) * u_to_lattice, d = dir * u_to_lattice;
#ifdef RAYCAST_TF
    vec4 c = span.x < span.y ? composite(o, d, span) : vec4(0.0);
    o_color = vec4(c.rgb + (1.0 - c.a) * u_background, c.a);
#else
    float t = 0.0;
    bool hit = span.x < span.y && first_crossing(o, d, span, t);
    vec3 n = hit ? world_normal(o + t * d, dir) : vec3(0.0);
    if (u_geometry)
        o_color = hit ? vec4(n, t) : vec4(0.0, 0.0, 0.0, -1.0);
    else
        o_color = hit ? vec4(headlight(n, dir), 1.0) : vec4(u_background, 0.0);
#endif
#ifdef COUNT_FETCHES
    o_color = vec4(float(g_fetches), float(g_reconstructions), 0.0, 0.0);
#endif
}
