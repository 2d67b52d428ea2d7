// The de Boor-Höllig recurrence for a box spline in 3-D (box_spline_generic.h).
#include <bccvol/kernels/box_spline_generic.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace bcc {

namespace {

using Wide = __int128;
constexpr int kFixedBits = 60;  // the point's fixed-point grid: 2^-60
constexpr Wide kOne = Wide(1) << kFixedBits;  // scale by multiplying: << of a negative value is UB

using Dir = GenericBoxSpline::Direction;

Dir cross(const Dir& a, const Dir& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
long long dot(const Dir& a, const Dir& b) { return (long long)a[0] * b[0] + (long long)a[1] * b[1] + (long long)a[2] * b[2]; }

int popcount(unsigned m) { return __builtin_popcount(m); }

}  // namespace

// A point of the recurrence: in double for the weights t, and in fixed point for the
// exact side-of-plane decisions of the base cases.
struct GenericBoxSpline::Point {
    double y[3];
    Wide fixed[3];
};

GenericBoxSpline::GenericBoxSpline(std::vector<Direction> directions, double covolume)
    : dirs_(std::move(directions)), scale_(covolume) {
    const int n = int(dirs_.size());
    if (n < 3 || n > 10) throw std::invalid_argument("GenericBoxSpline: expected 3 to 10 directions");
    for (const Direction& d : dirs_)
        for (int c : d)
            if (std::abs(c) > 1000) throw std::invalid_argument("GenericBoxSpline: direction entries must be within +-1000");
    pow3_.assign(n + 1, 1);
    for (int i = 1; i <= n; ++i) pow3_[i] = 3 * pow3_[i - 1];
    for (int a = 0; a < 3; ++a) {
        long long s = 0;
        for (const Direction& d : dirs_) s += d[a];
        centre_[a] = 0.5 * double(s);
    }
    subsets_.resize(std::size_t(1) << n);
    for (unsigned mask = 0; mask < subsets_.size(); ++mask) {
        if (popcount(mask) < 3) continue;
        Subset& s = subsets_[mask];
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < n; ++i)
                if (mask >> i & 1) {
                    s.half_box[a] += 0.5 * std::abs(dirs_[i][a]);
                    s.centre[a] += 0.5 * dirs_[i][a];
                }
        // The first spanning triple (by index) is the basis t lives on.
        for (int i = 0; i < n && !s.spans; ++i)
            for (int j = i + 1; j < n && !s.spans; ++j)
                for (int k = j + 1; k < n && !s.spans; ++k) {
                    if (!(mask >> i & 1) || !(mask >> j & 1) || !(mask >> k & 1)) continue;
                    const Dir r[3] = {cross(dirs_[j], dirs_[k]), cross(dirs_[k], dirs_[i]), cross(dirs_[i], dirs_[j])};
                    const long long det = dot(dirs_[i], r[0]);
                    if (det == 0) continue;
                    s.spans = true;
                    s.basis[0] = i;
                    s.basis[1] = j;
                    s.basis[2] = k;
                    s.det = det;
                    for (int row = 0; row < 3; ++row) {
                        for (int a = 0; a < 3; ++a) {
                            s.adj[row][a] = r[row][a];
                            s.inverse[row][a] = double(r[row][a]) / double(det);
                        }
                        // d lambda_row along (e, e^2, e^3): the first nonzero entry decides.
                        const int first = r[row][0] != 0 ? r[row][0] : r[row][1] != 0 ? r[row][1] : r[row][2];
                        s.tie[row] = (first > 0) == (det > 0) ? 1 : -1;
                    }
                }
    }
    if (!subsets_.back().spans) throw std::invalid_argument("GenericBoxSpline: the directions do not span R^3");
}

double GenericBoxSpline::eval(unsigned mask, int state, const Point& p, std::vector<double>& memo) const {
    double& m = memo[std::size_t(state)];
    if (!std::isnan(m)) return m;
    const Subset& s = subsets_[mask];
    // Outside the zonotope's bounding box (with room for rounding): zero, no recursion.
    for (int a = 0; a < 3; ++a)
        if (std::fabs(p.y[a] - s.centre[a]) > s.half_box[a] + 1e-9) return m = 0.0;
    if (popcount(mask) == 3) {
        // Inside the half-open parallelepiped, at the perturbed point: lambda = adj y / det.
        const Wide d = Wide(s.det < 0 ? -s.det : s.det) * kOne;
        for (int i = 0; i < 3; ++i) {
            Wide l = Wide(s.adj[i][0]) * p.fixed[0] + Wide(s.adj[i][1]) * p.fixed[1] + Wide(s.adj[i][2]) * p.fixed[2];
            if (s.det < 0) l = -l;
            const bool in = (l > 0 && l < d) || (l == 0 && s.tie[i] > 0) || (l == d && s.tie[i] < 0);
            if (!in) return m = 0.0;
        }
        return m = 1.0 / double(s.det < 0 ? -s.det : s.det);
    }
    double t[10] = {};
    for (int k = 0; k < 3; ++k)
        t[s.basis[k]] = s.inverse[k][0] * p.y[0] + s.inverse[k][1] * p.y[1] + s.inverse[k][2] * p.y[2];
    double sum = 0;
    const int n = int(dirs_.size());
    for (int i = 0; i < n; ++i) {
        if (!(mask >> i & 1)) continue;
        const unsigned rest = mask & ~(1u << i);
        if (!subsets_[rest].spans) continue;  // M_{Z\xi} is a measure on a plane: zero a.e.
        Point q = p;
        for (int a = 0; a < 3; ++a) {
            q.y[a] -= dirs_[i][a];
            q.fixed[a] -= Wide(dirs_[i][a]) * kOne;
        }
        sum += t[i] * eval(rest, state + pow3_[i], p, memo) + (1.0 - t[i]) * eval(rest, state + 2 * pow3_[i], q, memo);
    }
    return m = sum / double(popcount(mask) - 3);
}

double GenericBoxSpline::operator()(const Vec3& x) const {
    Point p;
    for (int a = 0; a < 3; ++a) {
        if (std::isnan(x[a])) return x[a];
        if (std::fabs(x[a]) > 1e6) return 0.0;  // beyond any support (directions are at most 1000 long)
        p.y[a] = x[a] + centre_[a];
        // The centre is a multiple of 1/2: exact in fixed point; x is rounded to 2^-60 once.
        p.fixed[a] = Wide(std::ldexp(x[a], kFixedBits)) + Wide(std::llround(2 * centre_[a])) * (kOne / 2);
    }
    std::vector<double> memo(std::size_t(pow3_.back()), std::numeric_limits<double>::quiet_NaN());
    return scale_ * eval(unsigned(subsets_.size() - 1), 0, p, memo);
}

}  // namespace bcc
