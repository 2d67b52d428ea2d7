#pragma once
// Which coefficients a kernel may reconstruct from: the samples when it interpolates,
// else the coefficients its own prefilter made. Eval and render both ask here.
#include <bccvol/kernels/kernel.h>

namespace bcc {

// Throws bcc::Error naming the file, what it holds and which prefilter to run, unless
// `force` (the paper's unprefiltered rows reconstruct from samples on purpose).
void check_coefficients(const Volume& v, const Kernel& k, const std::string& file, bool force);

}  // namespace bcc
