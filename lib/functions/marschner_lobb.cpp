#include <bccvol/functions/function.h>

#include <cmath>

namespace bcc {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kFm = 6.0;
constexpr double kAlpha = 0.25;
}  // namespace

// f(x,y,z) = (1 - sin(pi z/2) + alpha (1 + rho(r))) / (2 (1 + alpha)),
// rho(r) = cos(2 pi f_M cos(pi r / 2)), r = sqrt(x^2 + y^2).
double marschner_lobb(const Vec3& p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    const double rho = std::cos(2.0 * kPi * kFm * std::cos(kPi * r / 2.0));
    return (1.0 - std::sin(kPi * p[2] / 2.0) + kAlpha * (1.0 + rho)) / (2.0 * (1.0 + kAlpha));
}

Vec3 marschner_lobb_gradient(const Vec3& p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    const double c = 1.0 / (2.0 * (1.0 + kAlpha));
    // d rho / d r = sin(2 pi fM cos(pi r/2)) * 2 pi fM * (-sin(pi r/2)) * pi/2 * (-1)
    const double drho = -std::sin(2.0 * kPi * kFm * std::cos(kPi * r / 2.0)) * 2.0 * kPi * kFm *
                        (-std::sin(kPi * r / 2.0)) * (kPi / 2.0);
    // d rho/dx = drho * x / r; the limit at r = 0 is 0 since sin(pi r/2)/r stays finite
    // and is multiplied by x.
    double gx = 0.0, gy = 0.0;
    if (r > 0.0) {
        gx = c * kAlpha * drho * p[0] / r;
        gy = c * kAlpha * drho * p[1] / r;
    }
    const double gz = -c * std::cos(kPi * p[2] / 2.0) * kPi / 2.0;
    return {gx, gy, gz};
}

}  // namespace bcc
