#pragma once
// bccvol eval --backend gl (docs/DESIGN.md §eval): the same points, truth and statistics as
// eval_cpu, the reconstruction from the kernel's GLSL instead of the CPU evaluator. The
// GLSL runs in float: points go up as float lattice coordinates, values come back as float,
// and the statistics are computed on the CPU in double. Needs a current context.
#include <bccvol/eval/error_stats.h>
#include <bccvol/gl/kernel_variant.h>
#include <bccvol/gl/shader_library.h>

namespace bcc {

EvalResult eval_gl(const Volume& v, const Kernel& k, const Function& f, const EvalOptions& opt, Fetch fetch,
                   const ShaderLibrary& lib);

}  // namespace bcc
