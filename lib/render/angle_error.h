#pragma once
// The paper's error images (Figures 7-8): the angle between the reconstructed surface
// normal and the analytic one at every pixel where the ray hit the iso-surface.
#include <bccvol/functions/function.h>
#include <bccvol/io/image_file.h>
#include <bccvol/render/angle_stats.h>
#include <bccvol/render/camera.h>

namespace bcc {

// img holds `depth` (world distance from the eye, +inf at misses) and normal.x/y/z (the
// reconstruction's unit gradient), as GlRayCaster::geometry writes them. Adds `angle`: in
// degrees, between that normal and f's gradient at the hit point eye + depth * ray (the
// ray through the pixel's centre), 0 at misses and where f's gradient vanishes. Returns its
// statistics over the hit pixels.
AngleStats add_angle_error(Image& img, const Camera& camera, const Function& f);

}  // namespace bcc
