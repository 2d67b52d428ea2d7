#pragma once
// Least-squares conversion (issue 19; docs/DESIGN.md §resample): the coefficients of kernel K on a
// target lattice that minimise the squared error of K's reconstruction at a scan's own grid
// points inside the region `eval --reference` measures (reference_error.h: the target's box
// less the margin, masked), so that eval with the same options reports the least error any
// coefficient set can reach. The normal equations (A^T A + lambda I) c = A^T b + lambda c0
// are solved matrix-free by preconditioned conjugate gradients from c0, resample's default
// coefficients. A is K's reconstruction at the points from the kernel's transposed block
// form (block_taps, kernel.h: each point's taps and the weights the block evaluator eval uses
// gives them, to 1e-12); its adjoint splats each point's residual onto those taps with those
// weights, slab by slab in two colours, so the sums are race-free and do not depend on the
// threads.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bcc {

class ProgressSink;

struct LeastSquaresOptions {
    std::optional<double> margin;      // world units off every face of the target's box; unset: default_margin
    std::optional<double> mask_above;  // only points whose value is >= this
    double tolerance = 1e-6;           // stop at |normal residual| <= tolerance |A^T b|
    int max_iterations = 300;
    // The pull toward c0, as a fraction of the largest diagonal entry D of A^T A: `weak`
    // for the coefficients the region sees less than `weak_below` as well as the best seen
    // one (beyond its faces, under the mask: their least-squares values are ill-determined
    // and would drift), `floor` for every other (it only keeps the system definite: the
    // normal residual moves by about floor x |c - c0| / |c|, far below the tolerance).
    double weak = 1e-3, weak_below = 0.01, floor = 1e-10;
    // gram: z = S C^-1 S r, C the circulant with the kernel's continuous Gram on the target
    // lattice (its symbol floored), S = (d_ref / (diag + lambda))^1/2 with d_ref = C's
    // diagonal: C^-1 in the interior, Jacobi's scale at the faces; jacobi: z = r / (diag + lambda).
    enum class Preconditioner { Gram, Jacobi } preconditioner = Preconditioner::Gram;
    // least_squares_volume: the exact separable solve (least_squares_separable.h) where it
    // applies (a tensor kernel, CC scan and target, no mask); false: conjugate gradients always.
    bool separable = true;
    // The caller's sink: the iterations as progress (of max_iterations: the tolerance may stop
    // sooner), FFTW's wisdom warnings, and cancellation between iterations. nullptr: silent.
    ProgressSink* progress = nullptr;
};

// One axis-aligned grid of data points (a CC scan, one coset of a BCC scan, a dense
// sampling of a function) restricted to the region: world position origin + n step.
struct PointGrid {
    Vec3 origin{0, 0, 0}, step{1, 1, 1};
    std::array<int, 3> first{0, 0, 0}, dims{0, 0, 0};  // grid indices first..first+dims-1
    std::vector<float> value;                          // x fastest; dims[0] dims[1] dims[2] (a scan's own floats)
    std::vector<unsigned char> used;                   // 0: under the mask (weight 0)
    std::size_t offset = 0;                            // into the flat point vectors
};

// The problem, built once: the points, the target (its pad raised where the region's taps
// reach past the stored samples; see target()), the products.
class LeastSquaresProblem {
public:
    // scan: CC or BCC samples. Throws Error when the scan does not cover the target's box,
    // the region holds no point, or the target has more unknowns than the region points.
    LeastSquaresProblem(const Volume& scan, const Kernel& k, const LatticeSpec& target, const LeastSquaresOptions& o,
                        const std::string& scan_name);

    const LatticeSpec& target() const { return target_; }
    const Kernel& kernel() const { return *k_; }
    std::size_t unknowns() const { return unknowns_; }    // stored coefficients, all cosets
    std::uint64_t points() const { return used_points_; }  // region points (masked ones excluded)
    std::size_t slots() const { return slots_; }          // point vector length (masked ones included)
    double margin() const { return margin_; }
    bool default_margin() const { return default_margin_; }
    const Box& region() const { return region_; }
    const std::vector<PointGrid>& grids() const { return grids_; }

    // out[point] = K's reconstruction from c (stored order, coset 0 then 1) at each point
    // (0 for a masked one).
    void forward(const std::vector<double>& c, std::vector<double>& out) const;
    // out[coef] = sum over points of r[point] K(point - coef) (masked points excluded).
    void adjoint(const std::vector<double>& r, std::vector<double>& out) const;
    // diag(A^T A).
    std::vector<double> gram_diagonal() const;
    // out = A^T A x, or with `data` A^T (b - A x) and *sse = |b - A x|^2 (sse may be null): one
    // pass over the points, each point's taps found once and no vector over the points.
    void normal(const std::vector<double>& x, std::vector<double>& out, bool data, double* sse = nullptr) const;
    // The solve's start in one pass: diag(A^T A), A^T b and A^T (b - A x).
    void start(const std::vector<double>& x, std::vector<double>& diag, std::vector<double>& atb,
               std::vector<double>& res) const;
    // The data b, in point order (0 for a masked point).
    std::vector<double> data() const;

    // Stored order <-> a volume on target().
    std::vector<double> flatten(const Volume& v) const;
    Volume to_volume(const std::vector<double>& c) const;

private:
    // row(first slot, m, taps a point, tap, weight) for each block of one point row (z index k)
    // of grid g, in order: the kernel's taps (BlockTapsFn layout) of those m points.
    template <class Row>
    void for_rows(int g, int k, Row&& row) const;
    // point(grid, first slot, m, taps a point, tap, weight, sum) for every block of points, slab
    // by slab in two colours (race-free, thread-independent); *sum = the slabs' sums.
    template <class Point>
    void sweep(Point&& point, double* sum) const;

    const Kernel* k_;
    LatticeSpec target_;
    std::vector<PointGrid> grids_;
    std::vector<std::array<std::vector<double>, 3>> lat_;  // per grid, axis: lattice coordinate of each index
    std::size_t unknowns_ = 0, slots_ = 0;
    std::uint64_t used_points_ = 0;
    double margin_ = 0;
    bool default_margin_ = true;
    Box region_;
};

struct LeastSquaresResult {
    Volume coefficients;        // on the problem's target(), meta empty: the caller describes it
    std::vector<double> exact;  // the same in double, stored order
    double residual = 0;        // final |normal residual| / |A^T b|, recomputed from the result
    int iterations = 0;
    double initial_residual = 0;
    double rmse = 0;            // over the region's points
};

// Solves the problem from `initial` (a volume on problem.target(): resample's default
// coefficients for K), regularised toward it.
LeastSquaresResult solve_least_squares(const LeastSquaresProblem& p, const Volume& initial,
                                       const LeastSquaresOptions& o);

}  // namespace bcc

namespace bcc {

struct Function;  // functions/function.h

struct LeastSquaresSummary {
    LeastSquaresResult solve;
    double margin = 0;
    bool default_margin = true;
    Box region;
    std::uint64_t points = 0;
    int pad = 0;  // the output's pad (the target's, or more: LeastSquaresProblem)
    bool separable = false;  // solved by least_squares_separable (solve.iterations 0)
};

// The whole conversion of a volume source: the problem; resample's default coefficients for
// K on its target (resample_volume with `source_kernel` and the default filter, then K's
// default prefilter where K does not interpolate) as the start and the prior; the solve.
// The result holds K's coefficients (holds: LeastSquaresFit, the residual and iterations)
// and describes the fit in its provenance (bccvol:filter "least-squares for K, region ...").
Volume least_squares_volume(const Volume& scan, const Kernel& source_kernel, const Kernel& k, const LatticeSpec& target,
                            const LeastSquaresOptions& o, const std::string& scan_name, LeastSquaresSummary* summary);
// A function source: least squares over its samples on the dense CC grid over the target's
// box with `dense` times the target's (coset) resolution per axis; margin unset means 0 here
// (the function is known up to the faces).
Volume least_squares_function(const Function& f, const Kernel& k, const LatticeSpec& target, int dense,
                              const LeastSquaresOptions& o, LeastSquaresSummary* summary);

}  // namespace bcc
