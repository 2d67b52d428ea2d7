// bccvol render (docs/DESIGN.md §render; lib/render/ray_caster_gl.cpp drives it): one ray per pixel,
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
// SKIP: empty-space skipping (brick_grid.glsl): samples in a brick whose class says what
// they hold are not reconstructed; the image is the same.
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

#include "brick_grid.glsl"

// At most MAX_STEPS steps per ray (#defined from kMaxStepsPerRay, lib/render/scene.h, why
// there): a span longer than MAX_STEPS steps is sampled with the step that spreads
// MAX_STEPS over it, so that no step count overflows (`--step 1e-9`) and every ray still
// reaches the far side of the box. At the default step (half a voxel) that is a ray through
// 16384 voxels. bccvol render refuses a --step that would need more.

float ray_step(vec2 span) {
    return max(u_step, (span.y - span.x) / float(MAX_STEPS));
}

// Sample i of the span is at t = span.x + i step (the last one clamped to the span's end).
int step_count(vec2 span, float step) {
    return int(min(ceil((span.y - span.x) / step), float(MAX_STEPS)));
}

float sample_t(vec2 span, float step, int i) {
    return min(span.x + float(i) * step, span.y);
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
// 1 - (1 - a)^s. Stops once the ray is 99% opaque. A skipped run is fully transparent: its
// samples would add nothing. One flat loop (a sample or a skipped run per iteration), so
// that SIMD lanes on different runs never wait for each other.
vec4 composite(vec3 o, vec3 d, vec2 span, float step, float step_voxels) {
    vec4 acc = vec4(0.0);
    int n = step_count(span, step);
    int run_end = -1;  // the last sample of the run the ray is in
    for (int i = 0; i < n && acc.a < 0.99;) {
        float t = sample_t(span, step, i);
        int cls = BRICK_MARCH;
        if (i > run_end) run_end = brick_run(o, d, t, span.x, step, i, n - 1, cls);
        if (cls == BRICK_MARCH) {
            vec4 c = transfer(volume_at(o + t * d));
            float a = 1.0 - pow(1.0 - c.a, step_voxels);
            acc += (1.0 - acc.a) * a * vec4(c.rgb, 1.0);
            ++i;
        } else {
            i = run_end + 1;
        }
    }
    return acc;
}
#else
const int BISECTIONS = 10;  // the crossing to 1/1024 of a step

// The crossing between t0 and t1 (below0: the side t0 is on), to 1/1024 of their distance.
float bisect(vec3 o, vec3 d, float t0, float t1, bool below0) {
    for (int k = 0; k < BISECTIONS; ++k) {
        float tm = 0.5 * (t0 + t1);
        if ((volume_at(o + tm * d) - u_iso < 0.0) == below0)
            t0 = tm;
        else
            t1 = tm;
    }
    return 0.5 * (t0 + t1);
}

// The first t in span where the reconstruction crosses u_iso (either way), between the first
// two successive samples on either side of it. Only the side of each sample matters, and in
// a skipped run every sample's side is the run's class: the same pair is found, bisected
// alike. One flat loop, as in composite().
bool first_crossing(vec3 o, vec3 d, vec2 span, float step, out float t_hit) {
    int n = step_count(span, step);
    float t0 = span.x;
    bool below0 = false, started = false;
    int run_end = -1;
    for (int i = 0; i <= n;) {
        float t1 = sample_t(span, step, i);
        int cls = BRICK_MARCH;
        if (i > run_end) run_end = brick_run(o, d, t1, span.x, step, i, n, cls);
        bool below1 = cls == BRICK_MARCH ? volume_at(o + t1 * d) - u_iso < 0.0 : cls == BRICK_BELOW;
        if (started && below1 != below0) {
            t_hit = bisect(o, d, t0, t1, below0);
            return true;
        }
        started = true;
        below0 = below1;
        if (cls == BRICK_MARCH) {
            t0 = t1;
            ++i;
        } else {
            t0 = sample_t(span, step, run_end);
            i = run_end + 1;
        }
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
    float step = ray_step(span);
#ifdef RAYCAST_TF
    float step_voxels = step == u_step ? u_step_voxels : u_step_voxels * (step / u_step);
    vec4 c = span.x < span.y ? composite(o, d, span, step, step_voxels) : vec4(0.0);
    o_color = vec4(c.rgb + (1.0 - c.a) * u_background, c.a);
#else
    float t = 0.0;
    bool hit = span.x < span.y && first_crossing(o, d, span, step, t);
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
