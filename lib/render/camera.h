#pragma once
// The camera of a scene: orbit (azimuth, elevation, distance around a target) or look-at,
// a vertical field of view, and the ray through a pixel. Pixel (0,0) is the top-left.
#include <bccvol/lattice/lattice.h>

namespace bcc {

struct Camera {
    Vec3 eye{0, 0, 4};
    Vec3 target{0, 0, 0};
    Vec3 up{0, 0, 1};
    double fov_deg = 30.0;
};

// Azimuth around +z from +x, elevation above the xy-plane, in degrees.
Camera orbit_camera(double azimuth_deg, double elevation_deg, double distance, double fov_deg,
                    const Vec3& target = {0, 0, 0});
// "ex,ey,ez,tx,ty,tz[,ux,uy,uz]"; throws UsageError when malformed or degenerate.
Camera parse_lookat(const std::string& s, double fov_deg);

// Orthonormal camera frame: right, true up, forward (unit vectors).
struct CameraFrame {
    Vec3 right, up, forward;
};
CameraFrame camera_frame(const Camera& c);

// Unit direction of the ray through the centre of pixel (px, py) of a w x h image.
Vec3 pixel_ray(const Camera& c, int w, int h, double px, double py);

}  // namespace bcc
