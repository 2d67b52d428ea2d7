#pragma once
// A scene (docs/DESIGN.md §render), and nothing else: camera, image size, one headlight, an
// iso-value or a transfer function, the ray step and the gradient step, and whether rays
// skip empty space (which changes the time a frame takes, never the image).
//
// Units. The ray step is in voxels: the sample spacing of the lattice, i.e. the CC
// spacing, and for BCC the spacing of one coset (the primary's, 2 doubled-grid units;
// 2/55 x 2 for 28x28x56 over [-1,1]^3); the smallest over the axes when they differ. So
// one --step takes the same number of samples per voxel on either lattice, and a BCC
// volume with 70% of a CC volume's samples (the paper's pairs: 28x28x56 and 40^3) takes
// about 70% of its steps along the same ray: its coset spacing is (2/0.7)^(1/3) = 1.42
// CC spacings. The gradient step is in lattice units, the coordinates the kernels take
// (CC index; BCC doubled grid).
#include <bccvol/lattice/volume.h>
#include <bccvol/render/camera.h>
#include <bccvol/render/transfer_function.h>

#include <optional>

namespace bcc {

struct Scene {
    Camera camera;
    int width = 512, height = 512;
    double step = 0.5;            // voxels (above)
    double gradient_step = 0.1;   // lattice units: central differences at +-gradient_step
    double iso = 0.5;             // without a transfer function: the first crossing along the ray
    std::optional<TransferFunction> transfer;  // emission-absorption instead of the iso-surface
    Vec3 background{0, 0, 0};     // linear RGB where the rays miss (or see through)
    Vec3 color{0.9, 0.8, 0.6};    // the iso-surface's diffuse colour, linear RGB
    // Empty-space skipping (render/brick_grid.h): rays step over bricks whose reconstruction
    // cannot cross the iso-value or is fully transparent. On for users (render, and plan's
    // frame timing through this default); off (render --no-skip) for the paper's tables.
    bool skip = true;
};

// World distance of `step` voxels on this lattice.
double world_step(const LatticeSpec& spec, double step);

// The most steps one ray takes (the shader's MAX_STEPS, defined from this): a span holding
// more is sampled with the step that spreads this many over it, so no count overflows.
// Mesa's llvmpipe ends every loop of a shader once 65535 iterations have run in all of them
// together, which silently cut longer rays short; this leaves room for the skipped runs
// and the bisection (docs/DESIGN.md §render).
inline constexpr int kMaxStepsPerRay = 32768;

// The longest ray through the volume's box (its diagonal) in voxels, and the smallest
// --step whose steps along it stay within kMaxStepsPerRay.
double box_diagonal_voxels(const LatticeSpec& spec);
double min_step_voxels(const LatticeSpec& spec);
// bcc::UsageError when `step` voxels would need more than kMaxStepsPerRay steps on a ray
// across the box: the ray caster would take a coarser step than asked, so a user asking
// for it is told rather than given a different image.
void check_step(const LatticeSpec& spec, double step);

// The orbit distance at which the sphere around the box fills the field of view.
double framing_distance(const Box& box, double fov_deg);
Vec3 box_center(const Box& box);

// The view render shows and plan times when none is asked for (render's option defaults):
// an orbit around the box's centre at the framing distance.
struct OrbitView {
    double azimuth = 30, elevation = 25, fov = 30;  // degrees
};
inline constexpr OrbitView kDefaultOrbit{};
Camera default_camera(const Box& box);

}  // namespace bcc
