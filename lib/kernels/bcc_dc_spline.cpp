#include <bccvol/kernels/bcc_dc_spline.h>

#include <cmath>

namespace bcc {

namespace {

double hat(double x) {
    x = std::fabs(x);
    return x < 1.0 ? 1.0 - x : 0.0;
}

double trilinear_hat(double x, double y, double z) { return hat(x) * hat(y) * hat(z); }

// The unit cube of the doubled grid that holds p, per axis: the even corner's coordinate,
// the step s (+-1) from it to the odd corner, and the even corner's hat weight a.
struct Cell {
    int even[3], step[3];
    double a[3];
    explicit Cell(const Vec3& p) {
        for (int i = 0; i < 3; ++i) {
            const double f = std::floor(p[i]);
            const int fi = int(f);
            const double t = p[i] - f;
            const bool odd = fi & 1;
            even[i] = odd ? fi + 1 : fi;
            step[i] = odd ? -1 : 1;
            a[i] = odd ? t : 1.0 - t;
        }
    }
    // The 8 weighted points in doubled-grid coordinates: the even corner E and, per axis
    // u, E + 2 s_u e_u (primary coset); the odd corner O = E + s and O - 2 s_u e_u.
    template <class Visit>
    void points(Visit&& visit) const {
        const int odd[3] = {even[0] + step[0], even[1] + step[1], even[2] + step[2]};
        visit(even[0], even[1], even[2]);
        visit(odd[0], odd[1], odd[2]);
        for (int u = 0; u < 3; ++u) {
            int e[3] = {even[0], even[1], even[2]}, o[3] = {odd[0], odd[1], odd[2]};
            e[u] += 2 * step[u];
            o[u] -= 2 * step[u];
            visit(e[0], e[1], e[2]);
            visit(o[0], o[1], o[2]);
        }
    }
};

}  // namespace

// pp-form: the trilinear weights of the cube's corners; the even corner E and the three
// corners next to it (E with one axis u moved to the odd side) carry primary-coset values,
// the latter the mean of E and E + 2 s_u e_u; likewise the odd corner O for the secondary.
double bcc_dc_pp(const CosetView* cs, const Vec3& p) {
    const Cell c(p);
    const double* a = c.a;
    const double b[3] = {1.0 - a[0], 1.0 - a[1], 1.0 - a[2]};
    const double we = a[0] * a[1] * a[2], wo = b[0] * b[1] * b[2];
    // Corner weights: E moved along u, and O moved along u.
    const double wem[3] = {b[0] * a[1] * a[2], a[0] * b[1] * a[2], a[0] * a[1] * b[2]};
    const double wom[3] = {a[0] * b[1] * b[2], b[0] * a[1] * b[2], b[0] * b[1] * a[2]};
    // Coset indices: E / 2 on the primary, (O - 1) / 2 = O >> 1 on the secondary.
    int ie[3], io[3];
    for (int i = 0; i < 3; ++i) {
        ie[i] = c.even[i] >> 1;
        io[i] = (c.even[i] + c.step[i]) >> 1;
    }
    const double ce = cs[0](ie[0], ie[1], ie[2]), co = cs[1](io[0], io[1], io[2]);
    const int* s = c.step;
    const double cen[3] = {cs[0](ie[0] + s[0], ie[1], ie[2]), cs[0](ie[0], ie[1] + s[1], ie[2]),
                           cs[0](ie[0], ie[1], ie[2] + s[2])};
    const double con[3] = {cs[1](io[0] - s[0], io[1], io[2]), cs[1](io[0], io[1] - s[1], io[2]),
                           cs[1](io[0], io[1], io[2] - s[2])};
    double sum = ce * (we + 0.5 * (wem[0] + wem[1] + wem[2])) + co * (wo + 0.5 * (wom[0] + wom[1] + wom[2]));
    for (int u = 0; u < 3; ++u) sum += 0.5 * (wem[u] * cen[u] + wom[u] * con[u]);
    return sum;
}

// B-form: the kernel at each of the 8 points, summed.
double bcc_dc_b(const CosetView* cs, const Vec3& p) {
    double sum = 0.0;
    Cell(p).points([&](int u, int v, int w) {
        sum += bcc_dc_value({p[0] - u, p[1] - v, p[2] - w}) * bcc_fetch(cs, u, v, w);
    });
    return sum;
}

double bcc_dc_value(const Vec3& d) {
    double s = 0.0;
    for (int u = 0; u < 3; ++u)
        for (double e : {-1.0, 1.0}) {
            Vec3 x = d;
            x[u] -= e;
            s += trilinear_hat(x[0], x[1], x[2]);
        }
    return trilinear_hat(d[0], d[1], d[2]) + 0.5 * s;
}

}  // namespace bcc
