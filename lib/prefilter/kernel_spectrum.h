#pragma once
// G, the DFT of a kernel sampled on a periodic lattice (docs/DESIGN.md §prefilter):
//   G(xi) = sum over lattice points q of K(q) exp(-2 pi i sum_a xi_a q_a / N_a),
// which is the DFT of the periodically wrapped samples, since the exponential has period N.
// Kernels are compact, so the sum runs over the support only. Every registry kernel is
// symmetric under each axis reflection (which maps CC and BCC lattices onto themselves),
// so G is real, even in each xi_a, and factors by axis into cosines: one (xi_y, xi_z) row
// costs one pass over the support, then each xi_x a sum of r+1 terms. G is evaluated on
// the fly and never stored.
#include <bccvol/kernels/kernel.h>

#include <array>
#include <vector>

namespace bcc {

class KernelSpectrum {
public:
    // period N in lattice units: CC, the stored dims; BCC, the doubled grid (twice the
    // coset dims). Lattice points are k's lattice's: all integers (CC), or doubled-grid
    // points with all-even or all-odd coordinates (BCC). Throws bcc::Error when k is not
    // symmetric under axis reflections.
    KernelSpectrum(const Kernel& k, const std::array<int, 3>& period);

    class Row {
    public:
        double operator()(int fx) const;

    private:
        friend class KernelSpectrum;
        const KernelSpectrum* s_;
        int axis_;
        std::vector<double> sum_;  // per q_axis >= 0: sum over the other two q of m K(q) cos cos
    };
    Row row(int fy, int fz) const { return row_along(0, fy, fz); }
    // A row along `axis` (G as a function of f_axis), the other two axes' frequencies f1, f2
    // in axis order (the sheared BCC filter's rows run along its shear axis: bcc_shear.h).
    Row row_along(int axis, int f1, int f2) const;
    double at(int fx, int fy, int fz) const { return row(fy, fz)(fx); }
    double dc() const { return dc_; }  // G(0) = sum of the lattice samples

private:
    // One tap per orbit of the axis reflections: q >= 0, weight = K(q) times the orbit size.
    struct Tap {
        int q[3];
        double weight;
    };
    double cosine(int axis, int f, int q) const { return cos_[axis][std::size_t(f) * (r_ + 1) + q]; }

    std::vector<Tap> taps_;
    int r_ = 0;  // largest |q_a| with K(q) != 0
    double dc_ = 0;
    std::array<std::vector<double>, 3> cos_;  // cos(2 pi f q / N_a), f in [0, N_a), 0 <= q <= r
};

}  // namespace bcc
