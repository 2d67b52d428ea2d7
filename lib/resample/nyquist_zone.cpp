#include <bccvol/resample/nyquist_zone.h>

#include <cmath>

namespace bcc {

namespace {

const double kPi = 3.14159265358979323846;
const double kBoundary = kPi * (1 + 1e-9);

}  // namespace

bool NyquistZone::contains(const Vec3& xi) const {
    const Vec3 t{std::fabs(xi[0]) * step[0], std::fabs(xi[1]) * step[1], std::fabs(xi[2]) * step[2]};
    if (kind == LatticeKind::CC) return t[0] <= kBoundary && t[1] <= kBoundary && t[2] <= kBoundary;
    return t[0] + t[1] <= kBoundary && t[0] + t[2] <= kBoundary && t[1] + t[2] <= kBoundary;
}

const char* NyquistZone::shape() const { return kind == LatticeKind::CC ? "cube" : "rhombic dodecahedron"; }

double NyquistZone::volume() const {
    // CC: (2 pi / h)^3. BCC: pi^3 / (hx hy hz) times the volume of D3's Voronoi cell,
    // which is det D3 = 2.
    const double cell = step[0] * step[1] * step[2];
    return (kind == LatticeKind::CC ? 8.0 : 2.0) * kPi * kPi * kPi / cell;
}

NyquistZone nyquist_zone(const LatticeSpec& s) { return NyquistZone{s.kind, s.step()}; }

double sample_density(const LatticeSpec& s) {
    const Vec3 h = s.step();
    // A BCC unit cell of the doubled grid, 2h on a side, holds 2 points.
    return (s.kind == LatticeKind::CC ? 1.0 : 0.25) / (h[0] * h[1] * h[2]);
}

Vec3 reduce_to_bcc_zone(const Vec3& t) {
    Vec3 f;
    int sum = 0, worst = 0;
    double worst_err = -1;
    for (int a = 0; a < 3; ++a) {
        f[a] = std::round(t[a]);
        sum += int(f[a]);
        const double err = std::fabs(t[a] - f[a]);
        if (err > worst_err) worst_err = err, worst = a;
    }
    // An odd sum is not in D3: round the coordinate that was closest to a half the other way.
    if (sum % 2 != 0) f[worst] += t[worst] >= f[worst] ? 1.0 : -1.0;
    return {t[0] - f[0], t[1] - f[1], t[2] - f[2]};
}

}  // namespace bcc
