#include "slice.h"

#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bcc {

namespace {

constexpr int kMaxSide = 16384;

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

void plane_axes(int axis, int* u, int* v) {
    *u = axis == 0 ? 1 : 0;
    *v = axis == 2 ? 1 : 2;
}

// Lattice points along each axis over the box: CC samples, BCC doubled-grid points.
std::array<int, 3> lattice_points(const LatticeSpec& s) {
    if (s.kind == LatticeKind::CC) return s.size;
    return {2 * s.size[0], 2 * s.size[1], s.size[2]};
}

void check_inside(double p, const Box& box, int axis, const std::string& what) {
    const double eps = 1e-9 * (box.hi[axis] - box.lo[axis]);
    if (!(p >= box.lo[axis] - eps && p <= box.hi[axis] + eps))
        throw UsageError(what + ": expected a position inside the box's " + axis_name(axis) + " range [" +
                         num(box.lo[axis]) + ", " + num(box.hi[axis]) + "], given " + num(p));
}

void check_position(const SlicePosition& at) {
    if (at.world && at.index) throw UsageError("--position and --index both place the slice: expected one of them");
    for (const auto& o : {at.world, at.index})
        if (o && !std::isfinite(*o)) throw UsageError("slice position: expected a finite number, given " + num(*o));
}

}  // namespace

Vec3 SliceGrid::point(int col, int row) const {
    Vec3 p{};
    p[axis] = position;
    p[u] = u0 + col * du;
    p[v] = v0 + (rows - 1 - row) * dv;
    return p;
}

std::vector<Vec3> SliceGrid::points() const {
    std::vector<Vec3> pts;
    pts.reserve(std::size_t(cols) * rows);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) pts.push_back(point(c, r));
    return pts;
}

int parse_axis(const std::string& s) {
    if (s == "x") return 0;
    if (s == "y") return 1;
    if (s == "z") return 2;
    throw UsageError("--axis: expected x, y or z, given '" + s + "'");
}

const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

SliceGrid volume_slice_grid(const LatticeSpec& spec, int axis, const SlicePosition& at, std::array<int, 2> size) {
    check_position(at);
    SliceGrid g;
    g.axis = axis;
    plane_axes(axis, &g.u, &g.v);
    const Box& b = spec.box;
    const std::array<int, 3> n = lattice_points(spec);
    if (at.index) {
        if (!(*at.index >= 0 && *at.index <= n[axis] - 1))
            throw UsageError("--index: expected a lattice coordinate in [0, " + std::to_string(n[axis] - 1) +
                             "] along " + axis_name(axis) + ", given " + num(*at.index));
        g.position = b.lo[axis] + *at.index * (b.hi[axis] - b.lo[axis]) / (n[axis] - 1);
    } else {
        g.position = at.world ? *at.world : 0.5 * (b.lo[axis] + b.hi[axis]);
        check_inside(g.position, b, axis, "--position");
    }
    g.cols = size[0] ? size[0] : n[g.u];
    g.rows = size[1] ? size[1] : n[g.v];
    for (int s : {g.cols, g.rows})
        if (s < 2 || s > kMaxSide)
            throw UsageError("slice size: expected 2.." + std::to_string(kMaxSide) + " pixels a side, given " +
                             std::to_string(s));
    // The points (24 B), the values (8 B), the reference's values (8 B) and the picture (3 B
    // for each of three panels) of every point.
    require_memory(double(g.cols) * g.rows * 49, "a slice of " + std::to_string(g.cols) + "x" + std::to_string(g.rows),
                   "49 B a point");
    g.u0 = b.lo[g.u];
    g.du = (b.hi[g.u] - b.lo[g.u]) / (g.cols - 1);
    g.v0 = b.lo[g.v];
    g.dv = (b.hi[g.v] - b.lo[g.v]) / (g.rows - 1);
    return g;
}

SliceGrid reference_slice_grid(const LatticeSpec& ref, const Box& box, int axis, const SlicePosition& at) {
    check_position(at);
    SliceGrid g;
    g.axis = axis;
    plane_axes(axis, &g.u, &g.v);
    const Box& rb = ref.box;
    auto step = [&](int a) { return (rb.hi[a] - rb.lo[a]) / (ref.size[a] - 1); };
    long plane;
    if (at.index) {
        plane = std::lround(*at.index);
        if (!(*at.index >= 0 && *at.index <= ref.size[axis] - 1))
            throw UsageError("--index: expected a reference index in [0, " + std::to_string(ref.size[axis] - 1) +
                             "] along " + axis_name(axis) + ", given " + num(*at.index));
    } else {
        const double p = at.world ? *at.world : 0.5 * (box.lo[axis] + box.hi[axis]);
        check_inside(p, box, axis, "--position");
        plane = std::clamp(std::lround((p - rb.lo[axis]) / step(axis)), 0L, long(ref.size[axis] - 1));
    }
    g.position = rb.lo[axis] + plane * step(axis);
    check_inside(g.position, box, axis, "the reference's plane nearest the slice");
    auto range = [&](int a, double* first, int* count) {
        const double h = step(a);
        const long i0 = std::max(0L, long(std::ceil((box.lo[a] - rb.lo[a]) / h - 1e-9)));
        const long i1 = std::min(long(ref.size[a] - 1), long(std::floor((box.hi[a] - rb.lo[a]) / h + 1e-9)));
        if (i1 - i0 + 1 < 2)
            throw Error(std::string("the reference has fewer than 2 of its points along ") + axis_name(a) +
                        " inside the volume's box: expected a reference that covers the box");
        *first = rb.lo[a] + i0 * h;
        *count = int(i1 - i0 + 1);
    };
    range(g.u, &g.u0, &g.cols);
    range(g.v, &g.v0, &g.rows);
    g.du = step(g.u);
    g.dv = step(g.v);
    return g;
}

std::vector<double> reference_slice(const Volume& ref, const SliceGrid& g) {
    const Box& rb = ref.spec.box;
    std::vector<double> out;
    out.reserve(std::size_t(g.cols) * g.rows);
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            const Vec3 p = g.point(c, r);
            int i[3];
            for (int a = 0; a < 3; ++a)
                i[a] = int(std::lround((p[a] - rb.lo[a]) * (ref.spec.size[a] - 1) / (rb.hi[a] - rb.lo[a])));
            out.push_back(ref.at(0, i[0], i[1], i[2]));
        }
    return out;
}

SliceStats slice_error(const std::vector<double>& ref, const std::vector<double>& recon) {
    SliceStats s;
    if (ref.empty()) return s;
    double sum = 0;
    s.min = s.max = ref[0];
    for (std::size_t j = 0; j < ref.size(); ++j) {
        const double e = recon[j] - ref[j];
        sum += e * e;
        s.max_abs = std::max(s.max_abs, std::abs(e));
        s.min = std::min(s.min, ref[j]);
        s.max = std::max(s.max, ref[j]);
    }
    s.rmse = std::sqrt(sum / double(ref.size()));
    return s;
}

double percentile(std::vector<double> values, double p) {
    if (values.empty()) return 0;
    const std::size_t k =
        std::min(values.size() - 1, std::size_t(std::max(0.0, std::ceil(p / 100.0 * double(values.size())) - 1)));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[k];
}

}  // namespace bcc
