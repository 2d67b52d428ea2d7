#include <bccvol/functions/function.h>
#include <bccvol/util/error.h>
#include <bccvol/util/suggest.h>

#include <cmath>

namespace bcc {

namespace {
// Distance from the origin: the iso-surface at v is a sphere of radius v (render tests).
double sphere(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
Vec3 sphere_gradient(const Vec3& p) {
    const double r = sphere(p);
    if (r == 0.0) return {0, 0, 0};
    return {p[0] / r, p[1] / r, p[2] / r};
}
// A linear ramp: every kernel that reproduces linear functions must return it exactly.
double ramp(const Vec3& p) { return 0.25 + 0.5 * p[0] - 0.3 * p[1] + 0.2 * p[2]; }
Vec3 ramp_gradient(const Vec3&) { return {0.5, -0.3, 0.2}; }
}  // namespace

const std::vector<Function>& functions() {
    static const std::vector<Function> table = {
        {"ml", "Marschner-Lobb, f_M = 6, alpha = 0.25", Box{}, marschner_lobb, marschner_lobb_gradient},
        {"sphere", "distance from the origin (iso v = sphere of radius v)", Box{}, sphere, sphere_gradient},
        {"ramp", "linear ramp 0.25 + 0.5x - 0.3y + 0.2z", Box{}, ramp, ramp_gradient},
    };
    return table;
}

std::string function_names() {
    std::string s;
    for (const Function& f : functions()) s += (s.empty() ? "" : ", ") + std::string(f.name);
    return s;
}

const Function& find_function(const std::string& name) {
    for (const Function& f : functions())
        if (name == f.name) return f;
    std::vector<std::string> names;
    for (const Function& f : functions()) names.push_back(f.name);
    throw UsageError("unknown function '" + name + "'" + did_you_mean(name, names) + " (expected one of: " +
                     function_names() + ")");
}

}  // namespace bcc
