#include <bccvol/render/angle_error.h>

#include <algorithm>
#include <cmath>

namespace bcc {

AngleStats add_angle_error(Image& img, const Camera& camera, const Function& f) {
    const std::vector<float>& depth = img.channel("depth");
    const std::vector<float>* n[3] = {&img.channel("normal.x"), &img.channel("normal.y"), &img.channel("normal.z")};
    std::vector<float>& angle = img.channel("angle");
    std::vector<float> hit(angle.size(), 0.0f);
    for (int py = 0; py < img.height; ++py)
        for (int px = 0; px < img.width; ++px) {
            const std::size_t i = std::size_t(py) * img.width + px;
            if (!std::isfinite(depth[i])) continue;
            hit[i] = 1;
            const Vec3 d = pixel_ray(camera, img.width, img.height, px, py);
            const Vec3 x = {camera.eye[0] + depth[i] * d[0], camera.eye[1] + depth[i] * d[1],
                            camera.eye[2] + depth[i] * d[2]};
            const Vec3 g = f.gradient(x);
            const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            if (gn == 0) continue;
            double c = 0;
            for (int a = 0; a < 3; ++a) c += (*n[a])[i] * g[a] / gn;
            angle[i] = float(std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846);
        }
    return angle_stats(angle, hit);
}

}  // namespace bcc
