#include <bccvol/render/scene.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bcc {

double world_step(const LatticeSpec& spec, double step) {
    const Vec3 h = spec.step();
    const double voxel = *std::min_element(h.begin(), h.end()) * (spec.kind == LatticeKind::BCC ? 2.0 : 1.0);
    return step * voxel;
}

double box_diagonal_voxels(const LatticeSpec& spec) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (spec.box.hi[a] - spec.box.lo[a]) * (spec.box.hi[a] - spec.box.lo[a]);
    return std::sqrt(d2) / world_step(spec, 1.0);
}

double min_step_voxels(const LatticeSpec& spec) { return box_diagonal_voxels(spec) / kMaxStepsPerRay; }

void check_step(const LatticeSpec& spec, double step) {
    const double steps = box_diagonal_voxels(spec) / step;  // in double: no overflow
    if (steps <= kMaxStepsPerRay) return;
    // A box whose diagonal overflows has no --step to advise (issue 17: "expected --step >= inf").
    if (!std::isfinite(box_diagonal_voxels(spec)))
        throw Error("the volume's box " + spec.box.to_string() + " is too large to cast rays across (its diagonal "
                    "overflows a double)");
    char b[320];
    std::snprintf(b, sizeof b,
                  "--step: a ray across this volume's box (%.6g voxels) would take %.3g steps of %g voxels, more than "
                  "the %d per ray the ray caster takes; expected --step >= %.3g",
                  box_diagonal_voxels(spec), steps, step, kMaxStepsPerRay, min_step_voxels(spec) * (1 + 1e-6));
    throw UsageError(b);
}

double framing_distance(const Box& box, double fov_deg) {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) r2 += 0.25 * (box.hi[a] - box.lo[a]) * (box.hi[a] - box.lo[a]);
    return std::sqrt(r2) / std::sin(0.5 * fov_deg * 3.14159265358979323846 / 180.0);
}

Vec3 box_center(const Box& box) {
    return {0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]), 0.5 * (box.lo[2] + box.hi[2])};
}

Camera default_camera(const Box& box) {
    const OrbitView& o = kDefaultOrbit;
    return orbit_camera(o.azimuth, o.elevation, framing_distance(box, o.fov), o.fov, box_center(box));
}

}  // namespace bcc
