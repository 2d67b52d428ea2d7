#pragma once
// Analytic test functions with gradients, defined in world space. A registry like the
// kernels', so resample, eval and render take --function NAME.
#include <bccvol/lattice/lattice.h>

#include <string>
#include <vector>

namespace bcc {

struct Function {
    const char* name;
    const char* description;
    Box box;  // the box the function is meant to be sampled and evaluated in
    double (*value)(const Vec3& x);
    Vec3 (*gradient)(const Vec3& x);
};

const std::vector<Function>& functions();
const Function& find_function(const std::string& name);  // UsageError listing names
std::string function_names();

// Marschner-Lobb with f_M = 6, alpha = 0.25 (Marschner & Lobb 1994).
double marschner_lobb(const Vec3& x);
Vec3 marschner_lobb_gradient(const Vec3& x);

}  // namespace bcc
