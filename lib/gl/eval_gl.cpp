#include <bccvol/gl/eval_gl.h>
#include <bccvol/gl/point_evaluator.h>

namespace bcc {

EvalResult eval_gl(const Volume& v, const Kernel& k, const Function& f, const EvalOptions& opt, Fetch fetch,
                   const ShaderLibrary& lib) {
    const EvalPoints pts = eval_points(f, opt);
    GlPointEvaluator gl(v, {k, opt.form, fetch}, lib);
    std::vector<std::array<float, 3>> lattice(pts.x.size());
    for (std::size_t j = 0; j < pts.x.size(); ++j) {
        const Vec3 q = v.spec.to_lattice(pts.x[j]);
        lattice[j] = {float(q[0]), float(q[1]), float(q[2])};
    }
    const std::vector<float> values = gl(lattice);
    return error_statistics(pts.truth, std::vector<double>(values.begin(), values.end()), gl.draw_seconds());
}

}  // namespace bcc
