#pragma once
// A volume and a kernel form bound together, evaluated at world positions. The coset
// views and the world→lattice map are built once, outside the hot loop.
#include <kernels/kernel.h>

namespace bcc {

struct Reconstructor {
    Reconstructor(const Volume& v, const Kernel& k, Form f) : fn(evaluator(k, f)) {
        check_lattice(k, v.spec, "the volume");
        for (int c = 0; c < v.spec.coset_count(); ++c) cs[c] = v.view(c);
        const Vec3 h = v.spec.step();
        for (int a = 0; a < 3; ++a) {
            lo[a] = v.spec.box.lo[a];
            inv_step[a] = 1.0 / h[a];
        }
    }
    double operator()(const Vec3& x) const {
        return fn(cs, {(x[0] - lo[0]) * inv_step[0], (x[1] - lo[1]) * inv_step[1], (x[2] - lo[2]) * inv_step[2]});
    }

    EvalFn fn;
    CosetView cs[2];
    Vec3 lo, inv_step;
};

}  // namespace bcc
