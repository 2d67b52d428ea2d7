#include <bccvol/kernels/tensor_profile.h>
#include <bccvol/resample/least_squares_separable.h>
#include <bccvol/util/error.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace bcc {

namespace {

// A matrix taking an axis of n_in entries to one of n_out, stored by input index: input i
// contributes to outputs first[i] .. first[i] + len(i) - 1 with values[offset[i] + t]. Both
// the 1-D system matrices (whose rows, the clamped taps merged, are contiguous runs) and dense
// eigenvector matrices fit this shape, so one axis pass serves both, its inner loop an axpy.
struct RunMatrix {
    int n_in = 0, n_out = 0;
    std::vector<int> first;
    std::vector<std::size_t> offset;  // n_in + 1 entries
    std::vector<double> values;
    int len(int i) const { return int(offset[std::size_t(i) + 1] - offset[std::size_t(i)]); }
};

// A dense double grid, x fastest.
struct Grid {
    std::array<int, 3> n{0, 0, 0};
    std::vector<double> v;
    Grid() = default;
    explicit Grid(std::array<int, 3> dims) : n(dims), v(std::size_t(dims[0]) * dims[1] * dims[2], 0.0) {}
    std::size_t size() const { return v.size(); }
};

// out(..., o, ...) = sum over i of M(i -> o) in(..., i, ...) along `axis`; lines in parallel.
Grid apply(const Grid& in, int axis, const RunMatrix& m) {
    std::array<int, 3> dims = in.n;
    dims[axis] = m.n_out;
    Grid out(dims);
    const std::size_t nx_in = std::size_t(in.n[0]), nx_out = std::size_t(dims[0]);
    if (axis == 0) {
        const std::size_t lines = std::size_t(in.n[1]) * in.n[2];
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t l = r.begin(); l != r.end(); ++l) {
                const double* src = in.v.data() + l * nx_in;
                double* __restrict dst = out.v.data() + l * nx_out;
                for (int i = 0; i < m.n_in; ++i) {
                    const double a = src[i];
                    if (a == 0.0) continue;
                    const double* w = m.values.data() + m.offset[std::size_t(i)];
                    double* d = dst + m.first[std::size_t(i)];
                    const int len = m.len(i);
                    for (int t = 0; t < len; ++t) d[t] += w[t] * a;
                }
            }
        });
    } else if (axis == 1) {
        tbb::parallel_for(tbb::blocked_range<int>(0, in.n[2]), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k) {
                const double* src = in.v.data() + std::size_t(k) * in.n[1] * nx_in;
                double* dst = out.v.data() + std::size_t(k) * dims[1] * nx_out;
                for (int i = 0; i < m.n_in; ++i) {
                    const double* s = src + std::size_t(i) * nx_in;
                    const double* w = m.values.data() + m.offset[std::size_t(i)];
                    for (int t = 0; t < m.len(i); ++t) {
                        double* __restrict d = dst + std::size_t(m.first[std::size_t(i)] + t) * nx_out;
                        const double wt = w[t];
                        for (std::size_t x = 0; x < nx_in; ++x) d[x] += wt * s[x];
                    }
                }
            }
        });
    } else {
        const std::size_t row = nx_in;
        const std::size_t slice_in = row * in.n[1], slice_out = slice_in;
        tbb::parallel_for(tbb::blocked_range<int>(0, in.n[1]), [&](const tbb::blocked_range<int>& r) {
            for (int j = r.begin(); j != r.end(); ++j) {
                for (int i = 0; i < m.n_in; ++i) {
                    const double* s = in.v.data() + std::size_t(i) * slice_in + std::size_t(j) * row;
                    const double* w = m.values.data() + m.offset[std::size_t(i)];
                    for (int t = 0; t < m.len(i); ++t) {
                        double* __restrict d =
                            out.v.data() + std::size_t(m.first[std::size_t(i)] + t) * slice_out + std::size_t(j) * row;
                        const double wt = w[t];
                        for (std::size_t x = 0; x < row; ++x) d[x] += wt * s[x];
                    }
                }
            }
        });
    }
    return out;
}

// A_a by scan point (input: scan point along the axis, output: stored coefficient): the taps
// and weights of the kernel's profile at the point's lattice coordinate, computed as
// Reconstructor computes it from LatticeSpec::sample_world, each tap clamped to the stored
// range as CosetView clamps and merged into the coefficient it then reads.
RunMatrix axis_matrix(const TensorProfile& p, const LatticeSpec& scan, const LatticeSpec& target, int a, int lo,
                      int hi) {
    RunMatrix m;
    m.n_in = hi - lo + 1;
    m.n_out = target.stored_dims()[a];
    m.offset.push_back(0);
    const double hs = scan.step()[a], ht = target.step()[a];
    const double inv_step = 1.0 / ht;
    const int pad = target.pad, last = target.coset_dims()[a] - 1 + pad;
    std::vector<double> w(std::size_t(p.taps));
    for (int i = lo; i <= hi; ++i) {
        const double x = scan.box.lo[a] + double(i) * hs;
        const double q = (x - target.box.lo[a]) * inv_step;
        const int i0 = p.taps_at(q, w.data());
        const int f = std::clamp(i0, -pad, last), l = std::clamp(i0 + p.taps - 1, -pad, last);
        m.first.push_back(f + pad);
        const std::size_t base = m.values.size();
        m.values.resize(base + std::size_t(l - f + 1), 0.0);
        for (int t = 0; t < p.taps; ++t) m.values[base + std::size_t(std::clamp(i0 + t, -pad, last) - f)] += w[std::size_t(t)];
        m.offset.push_back(m.values.size());
    }
    return m;
}

RunMatrix transpose(const RunMatrix& m) {
    RunMatrix t;
    t.n_in = m.n_out;
    t.n_out = m.n_in;
    std::vector<int> lo(std::size_t(t.n_in), t.n_out), hi(std::size_t(t.n_in), -1);
    for (int i = 0; i < m.n_in; ++i)
        for (int k = 0; k < m.len(i); ++k) {
            const int o = m.first[std::size_t(i)] + k;
            lo[std::size_t(o)] = std::min(lo[std::size_t(o)], i);
            hi[std::size_t(o)] = std::max(hi[std::size_t(o)], i);
        }
    t.offset.push_back(0);
    for (int o = 0; o < t.n_in; ++o) {
        if (hi[std::size_t(o)] < lo[std::size_t(o)]) lo[std::size_t(o)] = hi[std::size_t(o)] + 1;  // empty run
        t.first.push_back(lo[std::size_t(o)]);
        t.offset.push_back(t.offset.back() + std::size_t(hi[std::size_t(o)] - lo[std::size_t(o)] + 1));
    }
    t.values.assign(t.offset.back(), 0.0);
    for (int i = 0; i < m.n_in; ++i)
        for (int k = 0; k < m.len(i); ++k) {
            const int o = m.first[std::size_t(i)] + k;
            t.values[t.offset[std::size_t(o)] + std::size_t(i - t.first[std::size_t(o)])] +=
                m.values[m.offset[std::size_t(i)] + std::size_t(k)];
        }
    return t;
}

// G = A^T A (n_out x n_out, row-major), A given by scan point.
std::vector<double> gram(const RunMatrix& m) {
    const std::size_t n = std::size_t(m.n_out);
    std::vector<double> g(n * n, 0.0);
    for (int i = 0; i < m.n_in; ++i) {
        const double* w = m.values.data() + m.offset[std::size_t(i)];
        const std::size_t f = std::size_t(m.first[std::size_t(i)]);
        for (int p = 0; p < m.len(i); ++p)
            for (int q = 0; q < m.len(i); ++q) g[(f + std::size_t(p)) * n + f + std::size_t(q)] += w[p] * w[q];
    }
    return g;
}

// Cyclic Jacobi on a symmetric n x n matrix: g becomes diagonal (the eigenvalues), v (row-major,
// column c the eigenvector of eigenvalue c) orthogonal. Rotations skip exactly zero
// off-diagonal entries, so a coefficient no scan point touches (a zero row of g) keeps its unit
// eigenvector and eigenvalue 0 exactly.
void jacobi_eigen(std::vector<double>& g, std::size_t n, std::vector<double>& v) {
    v.assign(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) v[i * n + i] = 1.0;
    auto A = [&](std::size_t i, std::size_t j) -> double& { return g[i * n + j]; };
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0, diag = 0;
        for (std::size_t i = 0; i < n; ++i) {
            diag += A(i, i) * A(i, i);
            for (std::size_t j = i + 1; j < n; ++j) off += A(i, j) * A(i, j);
        }
        if (off <= 1e-32 * diag || off == 0.0) return;
        for (std::size_t p = 0; p < n; ++p)
            for (std::size_t q = p + 1; q < n; ++q) {
                const double apq = A(p, q);
                if (apq == 0.0) continue;
                const double app = A(p, p), aqq = A(q, q);
                if (std::fabs(apq) < 1e-300 ||
                    (sweep > 3 && std::fabs(apq) * 1e18 < std::fabs(app) && std::fabs(apq) * 1e18 < std::fabs(aqq))) {
                    A(p, q) = A(q, p) = 0.0;
                    continue;
                }
                const double theta = (aqq - app) / (2.0 * apq);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (std::size_t k = 0; k < n; ++k) {  // columns p, q
                    const double akp = A(k, p), akq = A(k, q);
                    A(k, p) = c * akp - s * akq;
                    A(k, q) = s * akp + c * akq;
                }
                for (std::size_t k = 0; k < n; ++k) {  // rows p, q
                    const double apk = A(p, k), aqk = A(q, k);
                    A(p, k) = c * apk - s * aqk;
                    A(q, k) = s * apk + c * aqk;
                }
                A(p, q) = A(q, p) = 0.0;
                for (std::size_t k = 0; k < n; ++k) {
                    const double vkp = v[k * n + p], vkq = v[k * n + q];
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
    }
}

// One axis's Gram eigendecomposition as two run matrices: into the eigenbasis (coefficient i to
// eigen index c: V(i, c)) and back (c to i).
struct AxisEigen {
    std::vector<double> lambda;
    RunMatrix to_eigen, from_eigen;
    double max_lambda = 0;
};

// With weak > 0, of G_a + weak max(diag) D_a, D_a selecting the coefficients whose diagonal
// is below weak_below of the largest: the pull's axis factor (least_squares_separable_values).
AxisEigen axis_eigen(const RunMatrix& a, double weak = 0, double weak_below = 0) {
    const std::size_t n = std::size_t(a.n_out);
    std::vector<double> g = gram(a), v;
    if (weak > 0) {
        double dmax = 0;
        for (std::size_t i = 0; i < n; ++i) dmax = std::max(dmax, g[i * n + i]);
        for (std::size_t i = 0; i < n; ++i)
            if (g[i * n + i] < weak_below * dmax) g[i * n + i] += weak * dmax;
    }
    jacobi_eigen(g, n, v);
    AxisEigen e;
    for (std::size_t i = 0; i < n; ++i) {
        e.lambda.push_back(g[i * n + i]);
        e.max_lambda = std::max(e.max_lambda, g[i * n + i]);
    }
    for (RunMatrix* m : {&e.to_eigen, &e.from_eigen}) {
        m->n_in = m->n_out = int(n);
        m->first.assign(n, 0);
        m->offset.resize(n + 1);
        for (std::size_t i = 0; i <= n; ++i) m->offset[i] = i * n;
        m->values.resize(n * n);
    }
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < n; ++c) {
            e.to_eigen.values[i * n + c] = v[i * n + c];
            e.from_eigen.values[c * n + i] = v[i * n + c];
        }
    return e;
}

// The Cholesky factor of one axis's Gram restricted to the coefficients some point touches
// (a contiguous run [t0, t1]: consecutive points' taps overlap), banded (half-width taps - 1).
// ok is false where the run is not contiguous or a pivot falls below 1e-11 of the largest
// diagonal entry: the solve then takes the eigen path.
struct AxisCholesky {
    bool ok = false;
    int t0 = 0, t1 = -1, band = 0, n = 0;
    std::vector<double> l;  // (t1 - t0 + 1) x (band + 1): l[i * (band + 1) + d] = L(i, i - d)
    double at(int i, int d) const { return l[std::size_t(i) * std::size_t(band + 1) + std::size_t(d)]; }
};

AxisCholesky axis_cholesky(const RunMatrix& a, int taps) {
    AxisCholesky c;
    c.n = a.n_out;
    c.band = taps - 1;
    const std::vector<double> g = gram(a);
    const std::size_t n = std::size_t(a.n_out);
    std::vector<int> touched;
    double max_diag = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (g[i * n + i] > 0) touched.push_back(int(i));
        max_diag = std::max(max_diag, g[i * n + i]);
    }
    if (touched.empty() || touched.back() - touched.front() + 1 != int(touched.size())) return c;
    c.t0 = touched.front();
    c.t1 = touched.back();
    const int m = c.t1 - c.t0 + 1, p = c.band;
    c.l.assign(std::size_t(m) * std::size_t(p + 1), 0.0);
    auto L = [&](int i, int j) -> double& { return c.l[std::size_t(i) * std::size_t(p + 1) + std::size_t(i - j)]; };
    for (int i = 0; i < m; ++i)
        for (int j = std::max(0, i - p); j <= i; ++j) {
            double s = g[std::size_t(c.t0 + i) * n + std::size_t(c.t0 + j)];
            for (int k = std::max(0, i - p); k < j; ++k) s -= L(i, k) * L(j, k);
            if (i == j) {
                if (!(s > 1e-11 * max_diag)) return c;
                L(i, i) = std::sqrt(s);
            } else {
                L(i, j) = s / L(j, j);
            }
        }
    c.ok = true;
    return c;
}

// x = G^-1 r on the touched run (and 0 elsewhere: the minimum-norm solution) for every line of
// g along `axis`: a line is `width` contiguous doubles per axis position, `stride` apart.
void cholesky_solve_line(const AxisCholesky& c, double* base, std::size_t stride, std::size_t width) {
    const int m = c.t1 - c.t0 + 1, p = c.band;
    auto row = [&](int i) { return base + std::size_t(i) * stride; };
    for (int i = 0; i < c.t0; ++i) std::fill(row(i), row(i) + width, 0.0);
    for (int i = c.t1 + 1; i < c.n; ++i) std::fill(row(i), row(i) + width, 0.0);
    for (int i = 0; i < m; ++i) {  // L y = r
        double* __restrict y = row(c.t0 + i);
        for (int j = std::max(0, i - p); j < i; ++j) {
            const double w = c.at(i, i - j);
            const double* yj = row(c.t0 + j);
            for (std::size_t x = 0; x < width; ++x) y[x] -= w * yj[x];
        }
        const double inv = 1.0 / c.at(i, 0);
        for (std::size_t x = 0; x < width; ++x) y[x] *= inv;
    }
    for (int i = m - 1; i >= 0; --i) {  // L^T x = y
        double* __restrict y = row(c.t0 + i);
        for (int j = i + 1; j <= std::min(m - 1, i + p); ++j) {
            const double w = c.at(j, j - i);
            const double* yj = row(c.t0 + j);
            for (std::size_t x = 0; x < width; ++x) y[x] -= w * yj[x];
        }
        const double inv = 1.0 / c.at(i, 0);
        for (std::size_t x = 0; x < width; ++x) y[x] *= inv;
    }
}

void cholesky_solve(Grid& g, int axis, const AxisCholesky& c) {
    const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
    if (axis == 0) {
        const std::size_t lines = ny * std::size_t(g.n[2]);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t l = r.begin(); l != r.end(); ++l) cholesky_solve_line(c, g.v.data() + l * nx, 1, 1);
        });
    } else if (axis == 1) {
        tbb::parallel_for(tbb::blocked_range<int>(0, g.n[2]), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k) cholesky_solve_line(c, g.v.data() + std::size_t(k) * ny * nx, nx, nx);
        });
    } else {
        tbb::parallel_for(tbb::blocked_range<int>(0, g.n[1]), [&](const tbb::blocked_range<int>& r) {
            for (int j = r.begin(); j != r.end(); ++j) cholesky_solve_line(c, g.v.data() + std::size_t(j) * nx, ny * nx, nx);
        });
    }
}

double norm2(const std::vector<double>& x) {
    double s = 0;
    for (double y : x) s += y * y;
    return s;
}

}  // namespace

bool separable_least_squares_applies(const Volume& scan, const Kernel& k, const LatticeSpec& target, bool masked) {
    return !masked && scan.spec.kind == LatticeKind::CC && scan.holds.is_samples() &&
           target.kind == LatticeKind::CC && k.lattice == LatticeKind::CC && k.tensor != nullptr;
}

std::vector<double> least_squares_separable_values(const Volume& scan, const Kernel& k, const LatticeSpec& target,
                                                   const std::array<int, 3>& lo_in, const std::array<int, 3>& hi_in,
                                                   const Volume* prior, double lambda,
                                                   SeparableLeastSquaresReport* report, double weak, double weak_below) {
    if (!separable_least_squares_applies(scan, k, target, false))
        throw Error("separable least squares: expected a cc scan of samples, a cc target and a tensor-product cc kernel, "
                    "given a " + std::string(to_string(scan.spec.kind)) + " scan holding " + scan.holds.name() +
                    ", a " + to_string(target.kind) + " target and " + k.name);
    if (!(lambda >= 0 && std::isfinite(lambda)))
        throw Error("separable least squares: expected a regularisation weight >= 0, given " + std::to_string(lambda));
    if (prior && !(prior->spec == target))
        throw Error("separable least squares: expected the prior on the target lattice " + target.size_string() +
                    " pad " + std::to_string(target.pad) + ", given " + prior->spec.size_string() + " pad " +
                    std::to_string(prior->spec.pad));
    std::array<int, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(lo_in[a], -scan.spec.pad);
        hi[a] = std::min(hi_in[a], scan.spec.size[a] - 1 + scan.spec.pad);
        if (lo[a] > hi[a])
            throw Error("separable least squares: expected a non-empty box of scan points, given indices " +
                        std::to_string(lo_in[a]) + ".." + std::to_string(hi_in[a]) + " on axis " + std::to_string(a));
    }
    const TensorProfile& p = *k.tensor;
    RunMatrix A[3], At[3];
    AxisEigen E[3];
    AxisCholesky C[3];
    for (int a = 0; a < 3; ++a) {
        A[a] = axis_matrix(p, scan.spec, target, a, lo[a], hi[a]);
        At[a] = transpose(A[a]);
    }
    // lambda = 0, well conditioned: G_a^-1 A_a^T along each axis by the banded Cholesky factor of
    // G_a on its touched run (O(n taps) a line; the untouched coefficients 0, minimum norm).
    // Otherwise, and for lambda > 0, which couples the axes: each axis's eigendecomposition.
    // The pull (weak > 0, with a prior): (x)(G_a + mu_a D_a) (c - prior) = A^T (b - A prior) (+ lambda
    // (c - prior) on the left), mu_a D_a the axis's weak coefficients' pull. Its normal matrix is
    // (x)G_a plus products that each hold a D_a factor: a row that no axis calls weak is the plain
    // normal equation's, and a coefficient seen only by kernel tails along some axis is held
    // near the prior by the data it does see along the others.
    const bool pulled = weak > 0 && prior;
    auto prepare = [&](int a) {
        if (lambda == 0 && !pulled) C[a] = axis_cholesky(A[a], p.taps);
        E[a] = pulled ? axis_eigen(A[a], weak, weak_below) : axis_eigen(A[a]);
    };
    tbb::parallel_invoke([&] { prepare(0); }, [&] { prepare(1); }, [&] { prepare(2); });
    // lambda = 0 truncates the spectrum of the 3-D normal matrix, not each axis's: an eigen
    // product l_x l_y l_z below kRank of the largest counts as zero. Per-axis pseudo-inverses
    // multiply small eigenvalues (three of 1e-11 make 1e-33: the distance from the centre on 24^3 fitted
    // onto 21^3 then came out with 400 times point sampling's RMSE). 1e-14 leaves the fit exact (tests: the residual
    // orthogonal to every basis function to 1e-6; 1e-12 already breaks that for cc-tricubic on a
    // padded target). The Cholesky path serves when no product falls below it (then the
    // solution is the same); otherwise the eigen path.
    constexpr double kRank = 1e-14;
    const double mu_max = E[0].max_lambda * E[1].max_lambda * E[2].max_lambda;
    bool cholesky = lambda == 0;
    double mu_min = 1, cond[3];
    for (int a = 0; a < 3; ++a) {
        double m = E[a].max_lambda;
        for (double l : E[a].lambda)
            if (l > 1e-14 * E[a].max_lambda) m = std::min(m, l);
        mu_min *= m;
        cond[a] = E[a].max_lambda / m;
        cholesky = cholesky && C[a].ok;
    }
    cholesky = cholesky && mu_min >= kRank * mu_max && !pulled;
    // Mixed (lambda = 0, one axis without a Cholesky factor: a target finer than the scan along
    // it makes its Gram singular): the two others by their factors, that one in its eigenbasis,
    // an eigenvalue l dropped where l / max < kRank cond_1 cond_2. Every product kept is then
    // above the 3-D bound, and where none of that axis's eigenvalues lies between 1e-14 of its
    // largest and that bound, the products dropped are exactly the 3-D rule's: the same solution.
    bool good[3];
    int n_good = 0;
    double good_cond = 1;
    for (int a = 0; a < 3; ++a) {
        good[a] = lambda == 0 && C[a].ok && !pulled;
        if (good[a]) {
            ++n_good;
            good_cond *= cond[a];
        }
    }
    bool mixed = !cholesky && n_good == 2;
    for (int a = 0; a < 3 && mixed; ++a)
        if (!good[a])
            for (double l : E[a].lambda) {
                const double rel = l / E[a].max_lambda;
                if (rel >= 1e-14 && rel < kRank * good_cond) mixed = false;
            }

    Grid b({hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1});
    for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
            double* d = b.v.data() + (std::size_t(z - lo[2]) * b.n[1] + std::size_t(y - lo[1])) * b.n[0];
            for (int x = lo[0]; x <= hi[0]; ++x) d[x - lo[0]] = scan.at(0, x, y, z);
        }
    Grid prior_grid;
    if (pulled) {
        prior_grid = Grid(target.stored_dims());
        for (std::size_t i = 0; i < prior_grid.size(); ++i) prior_grid.v[i] = prior->coset[0][i];
    }
    Grid r;
    if (pulled) {  // A^T (b - A prior)
        Grid e = apply(apply(apply(prior_grid, 0, At[0]), 1, At[1]), 2, At[2]);
        for (std::size_t i = 0; i < e.size(); ++i) e.v[i] = b.v[i] - e.v[i];
        r = apply(apply(apply(e, 0, A[0]), 1, A[1]), 2, A[2]);
    } else {
        r = apply(apply(apply(b, 0, A[0]), 1, A[1]), 2, A[2]);  // A^T b
    }
    if (prior && lambda > 0 && !pulled)
        for (std::size_t i = 0; i < r.size(); ++i) r.v[i] += lambda * double(prior->coset[0][i]);
    const double rhs_norm =
        pulled ? std::sqrt(norm2(apply(apply(apply(b, 0, A[0]), 1, A[1]), 2, A[2]).v)) : std::sqrt(norm2(r.v));

    Grid c;
    if (cholesky) {
        c = std::move(r);
        for (int a = 0; a < 3; ++a) cholesky_solve(c, a, C[a]);
    } else if (mixed) {
        c = std::move(r);
        for (int a = 0; a < 3; ++a)
            if (good[a]) cholesky_solve(c, a, C[a]);
        for (int a = 0; a < 3; ++a)
            if (!good[a]) c = apply(c, a, E[a].to_eigen);
        const double bound = kRank * good_cond;
        tbb::parallel_for(tbb::blocked_range<int>(0, c.n[2]), [&](const tbb::blocked_range<int>& rz) {
            for (int z = rz.begin(); z != rz.end(); ++z)
                for (int j = 0; j < c.n[1]; ++j)
                    for (int i = 0; i < c.n[0]; ++i) {
                        const int idx[3] = {i, j, z};
                        double rel = 1, mu = 1;
                        for (int a = 0; a < 3; ++a)
                            if (!good[a]) {
                                const double l = E[a].lambda[std::size_t(idx[a])];
                                mu *= l;
                                rel *= l / E[a].max_lambda;
                            }
                        double& v = c.v[(std::size_t(z) * c.n[1] + j) * c.n[0] + i];
                        v = rel >= bound ? v / mu : 0.0;
                    }
        });
        for (int a = 0; a < 3; ++a)
            if (!good[a]) c = apply(c, a, E[a].from_eigen);
    } else {
        // In the eigenbasis the normal matrix (x)G + lambda I is diagonal: l_x l_y l_z + lambda.
        // A coefficient no point touches has a zero row in some G_a, whose unit vector Jacobi
        // keeps exactly: it comes out at the prior.
        Grid y = apply(apply(apply(r, 0, E[0].to_eigen), 1, E[1].to_eigen), 2, E[2].to_eigen);
        tbb::parallel_for(tbb::blocked_range<int>(0, y.n[2]), [&](const tbb::blocked_range<int>& rz) {
            for (int z = rz.begin(); z != rz.end(); ++z)
                for (int j = 0; j < y.n[1]; ++j)
                    for (int i = 0; i < y.n[0]; ++i) {
                        const double mu =
                            E[0].lambda[std::size_t(i)] * E[1].lambda[std::size_t(j)] * E[2].lambda[std::size_t(z)];
                        double& v = y.v[(std::size_t(z) * y.n[1] + j) * y.n[0] + i];
                        if (lambda > 0 || pulled)
                            v /= mu + lambda;
                        else
                            v = mu >= kRank * mu_max ? v / mu : 0.0;
                    }
        });
        c = apply(apply(apply(y, 0, E[0].from_eigen), 1, E[1].from_eigen), 2, E[2].from_eigen);
        if (pulled)
            for (std::size_t i = 0; i < c.size(); ++i) c.v[i] += prior_grid.v[i];
    }

    if (report) {
        Grid g;
        {
            Grid e = apply(apply(apply(c, 0, At[0]), 1, At[1]), 2, At[2]);  // A c
            for (std::size_t i = 0; i < e.size(); ++i) e.v[i] -= b.v[i];
            report->residual_rms = std::sqrt(norm2(e.v) / double(e.size()));
            if (!pulled) g = apply(apply(apply(e, 0, A[0]), 1, A[1]), 2, A[2]);  // A^T (A c - b)
        }
        if (!pulled && lambda > 0)
            for (std::size_t i = 0; i < g.size(); ++i)
                g.v[i] += lambda * (c.v[i] - (prior ? double(prior->coset[0][i]) : 0.0));
        if (pulled) {  // (x)G'_a (c - prior) + lambda (c - prior) - A^T (b - A prior), r the last: no grid over the points
            Grid dc(c.n);
            for (std::size_t i = 0; i < dc.size(); ++i) dc.v[i] = c.v[i] - prior_grid.v[i];
            g = apply(apply(apply(dc, 0, E[0].to_eigen), 1, E[1].to_eigen), 2, E[2].to_eigen);
            for (int z = 0; z < g.n[2]; ++z)
                for (int j = 0; j < g.n[1]; ++j)
                    for (int i = 0; i < g.n[0]; ++i)
                        g.v[(std::size_t(z) * g.n[1] + j) * g.n[0] + i] *=
                            E[0].lambda[std::size_t(i)] * E[1].lambda[std::size_t(j)] * E[2].lambda[std::size_t(z)];
            g = apply(apply(apply(g, 0, E[0].from_eigen), 1, E[1].from_eigen), 2, E[2].from_eigen);
            for (std::size_t i = 0; i < g.size(); ++i) g.v[i] += lambda * dc.v[i] - r.v[i];
        }
        const double gn = std::sqrt(norm2(g.v));
        report->relative_normal_residual = rhs_norm > 0 ? gn / rhs_norm : gn;
    }
    return std::move(c.v);
}

Volume least_squares_separable(const Volume& scan, const Kernel& k, const LatticeSpec& target,
                               const std::array<int, 3>& lo, const std::array<int, 3>& hi, const Volume* prior,
                               double lambda, SeparableLeastSquaresReport* report, double weak, double weak_below) {
    const std::vector<double> c =
        least_squares_separable_values(scan, k, target, lo, hi, prior, lambda, report, weak, weak_below);
    Volume out(target);
    for (std::size_t i = 0; i < c.size(); ++i) out.coset[0][i] = float(c[i]);
    return out;
}

}  // namespace bcc
