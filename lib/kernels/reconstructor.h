#pragma once
// A volume and a kernel form bound together, evaluated at world positions. The coset
// views and the world→lattice map are built once, outside the hot loop. Callers with many
// points use the block call (docs/DESIGN.md §kernels): one indirect call per kBlock points, the
// kernel's block path behind it.
#include <bccvol/kernels/kernel.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace bcc {

struct Reconstructor {
    // Points per call of the block evaluator: the lattice coordinates of one block live on
    // the stack (3 x 512 bytes), and a block is long enough to amortise the call.
    static constexpr std::size_t kBlock = 64;

    Reconstructor(const Volume& v, const Kernel& k, Form f) : fn(evaluator(k, f)), block(block_evaluator(k, f)) {
        check_lattice(k, v.spec, "the volume");
        for (int c = 0; c < v.spec.coset_count(); ++c) cs[c] = v.view(c);
        const Vec3 h = v.spec.step();
        for (int a = 0; a < 3; ++a) {
            lo[a] = v.spec.box.lo[a];
            inv_step[a] = 1.0 / h[a];
            q_hi[a] = (v.spec.box.hi[a] - v.spec.box.lo[a]) * inv_step[a];
        }
    }
    // A point far outside the box reads only clamped edge samples, and those repeat with the
    // lattice's period (2 steps: a period of CC and of BCC's doubled grid). Folded back by whole
    // periods to within kFold steps of the box it gives the same value, and no kernel's integer
    // arithmetic overflows (issue 17: x = 1e9 gave 4.95e12). Past 2^52 a coordinate has no
    // fraction left to keep: it becomes the fold's edge.
    static double fold(double q, double hi) {
        constexpr double kFold = 160, kWhole = 4503599627370496.0;  // 2^52
        if (q < -kFold) return q < -kWhole ? -kFold : q + 2 * std::ceil((-kFold - q) / 2);
        if (q > hi + kFold) return q > kWhole ? hi + kFold : q - 2 * std::ceil((q - hi - kFold) / 2);
        return q;
    }
    double coordinate(const Vec3& x, int a) const { return fold((x[a] - lo[a]) * inv_step[a], q_hi[a]); }
    double operator()(const Vec3& x) const { return fn(cs, {coordinate(x, 0), coordinate(x, 1), coordinate(x, 2)}); }

    // out[j] = (*this)(x[j]) for j < n, through the block path.
    void operator()(const Vec3* x, std::size_t n, double* out) const {
        if (!block.block) {  // the generic loop: no need to split the points into arrays first
            for (std::size_t j = 0; j < n; ++j) out[j] = (*this)(x[j]);
            return;
        }
        double q[3][kBlock];
        for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
            const std::size_t m = std::min(kBlock, n - j0);
            for (std::size_t j = 0; j < m; ++j)
                for (int a = 0; a < 3; ++a) q[a][j] = coordinate(x[j0 + j], a);
            block(cs, q[0], q[1], q[2], m, out + j0);
        }
    }

    EvalFn fn;
    BlockEvaluator block;
    CosetView cs[2];
    Vec3 lo, inv_step, q_hi;
};

}  // namespace bcc
