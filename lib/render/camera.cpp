#include <bccvol/render/camera.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace bcc {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 unit(const Vec3& a) {
    const double n = norm(a);
    return {a[0] / n, a[1] / n, a[2] / n};
}
}  // namespace

Camera orbit_camera(double az, double el, double distance, double fov, const Vec3& target) {
    if (!(distance > 0)) throw UsageError("--distance: expected > 0, given " + std::to_string(distance));
    if (!(fov > 0 && fov < 180)) throw UsageError("--fov: expected 0 < fov < 180 degrees, given " + std::to_string(fov));
    if (!(std::fabs(el) < 90)) throw UsageError("--elevation: expected -90 < elevation < 90, given " + std::to_string(el));
    Camera c;
    c.target = target;
    c.eye = {target[0] + distance * std::cos(el * kDeg) * std::cos(az * kDeg),
             target[1] + distance * std::cos(el * kDeg) * std::sin(az * kDeg), target[2] + distance * std::sin(el * kDeg)};
    c.up = {0, 0, 1};
    c.fov_deg = fov;
    return c;
}

Camera parse_lookat(const std::string& s, double fov) {
    std::string t = s;
    for (char& ch : t)
        if (ch == ',') ch = ' ';
    std::istringstream in(t);
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    if (!in.eof() || (v.size() != 6 && v.size() != 9))
        throw UsageError("--lookat: expected 'ex,ey,ez,tx,ty,tz[,ux,uy,uz]', given '" + s + "'");
    for (double x : v)
        if (!std::isfinite(x)) throw UsageError("--lookat: expected finite numbers, given '" + s + "'");
    if (!(fov > 0 && fov < 180)) throw UsageError("--fov: expected 0 < fov < 180 degrees, given " + std::to_string(fov));
    Camera c;
    c.eye = {v[0], v[1], v[2]};
    c.target = {v[3], v[4], v[5]};
    if (v.size() == 9) c.up = {v[6], v[7], v[8]};
    c.fov_deg = fov;
    const Vec3 f = sub(c.target, c.eye);
    if (norm(f) == 0 || norm(cross(f, c.up)) < 1e-12 * norm(f) * norm(c.up))
        throw UsageError("--lookat: expected eye != target and up not parallel to the view, given '" + s + "'");
    return c;
}

CameraFrame camera_frame(const Camera& c) {
    CameraFrame fr;
    fr.forward = unit(sub(c.target, c.eye));
    Vec3 up = c.up;
    if (norm(cross(fr.forward, up)) < 1e-9) up = {0, 1, 0};  // looking straight along up
    fr.right = unit(cross(fr.forward, up));
    fr.up = cross(fr.right, fr.forward);
    return fr;
}

Vec3 pixel_ray(const Camera& c, int w, int h, double px, double py) {
    const CameraFrame fr = camera_frame(c);
    const double t = std::tan(0.5 * c.fov_deg * kDeg);
    const double sx = (2.0 * (px + 0.5) / w - 1.0) * t * double(w) / h;
    const double sy = (1.0 - 2.0 * (py + 0.5) / h) * t;
    return unit({fr.forward[0] + sx * fr.right[0] + sy * fr.up[0], fr.forward[1] + sx * fr.right[1] + sy * fr.up[1],
                 fr.forward[2] + sx * fr.right[2] + sy * fr.up[2]});
}

}  // namespace bcc
