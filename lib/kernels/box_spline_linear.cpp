// Linear box spline (Finkbeiner et al. 2010, §3.2.1): B-form and pp-form.
#include <kernels/box_spline.h>

#include <cmath>
#include <utility>

namespace bcc {

double bsp_linear(const Vec3& p) {
    double x = std::fabs(p[0]), y = std::fabs(p[1]), z = std::fabs(p[2]);
    if (x < y) std::swap(x, y);
    if (y < z) std::swap(y, z);
    if (x < y) std::swap(x, y);
    if (x + y > 2.0) return 0.0;
    return 1.0 - 0.5 * (x + y);  // the printed (2-(x+y))/8 times 4: 1 at the origin
}

std::array<Point3, 4> linear_support(const Focus& fo) {
    const Point3 p1 = bcc_to_grid(fo.base);
    Point3 m2 = fo.base, m3;
    ++m2[fo.order[0]];
    m3 = m2;
    ++m3[fo.order[1]];
    return {p1, bcc_to_grid(m2), bcc_to_grid(m3), Point3{p1[0] + 1, p1[1] + 1, p1[2] + 1}};
}

double bcc_linear_b(const CosetView* cs, const Vec3& p) {
    const std::array<Point3, 4> pts = linear_support(focus(p));
    double sum = 0.0;
    for (const Point3& q : pts)
        sum += bcc_fetch(cs, q[0], q[1], q[2]) * bsp_linear({q[0] - p[0], q[1] - p[1], q[2] - p[2]});
    return sum;
}

// Eq. (12): barycentric interpolation on the tetrahedron of focus.
double bcc_linear_pp(const CosetView* cs, const Vec3& p) {
    const Focus fo = focus(p);
    const std::array<Point3, 4> pts = linear_support(fo);
    double d[4];
    for (int i = 0; i < 4; ++i) d[i] = bcc_fetch(cs, pts[i][0], pts[i][1], pts[i][2]);
    return d[0] + fo.a * (d[1] - d[0]) + fo.b * (d[2] - d[1]) + fo.c * (d[3] - d[2]);
}

}  // namespace bcc
