#pragma once
// The quartic box spline per coset (box_spline_quartic.cpp, box_spline_quartic_pp.cpp).
//
// Its directions are those of the linear box spline L (= bsp_linear, integral 4) and the
// cube's, so Q = L * (1/8) 1_[-1,1]^3 and the reconstruction of one coset's samples c_k is
//     f_c(x) = (1/8) sum_k c_k (mass of L(x - .) in the cube k + [-1,1]^3):
// the cubes are that coset's nearest-neighbour cells, so f_c is L smoothing the coset's
// nearest-neighbour reconstruction. In the cube frame (CubeFocus: x >= y >= z in [0,1]^3
// from a lattice corner of the coset in question) the cells' faces that cut L's support,
// a rhombic dodecahedron |u_a| + |u_b| <= 2 around x, are u_a = +-1 only. Per axis,
// 1_cell0 = 1 - [u_a > 1] - [u_a < -1], so summing by parts
//     8 f_c = 4 c_0 + sum over sign patterns s of D_s(c) T_s(x),
// D_s the tensor difference of c over the cells s points into and T_s the mass of L(x - .)
// beyond the faces it names. The face pairs (a, b) with the minus on the larger coordinate
// and every triple but (+,+,+), (+,+,-) miss the dodecahedron (|u_a| + |u_b| would exceed
// 2): 6 one-face, 6 two-face and 2 three-face tails, one term per support point of the coset.
//
// The tails (a >= b and x >= y >= z the sorted coordinates; checked exactly against the
// generic evaluator's polynomials on the tetrahedron):
//  - one face: L's marginal along an axis is 4 times the cubic B-spline, so its mass beyond
//    u_a = 1 is tail1_near(x_a) = (1+x)^4/6 - 2x^4/3 and beyond u_a = -1 tail1_far = (1-x)^4/6;
//  - two faces: the marginal on a plane is 2 hat((u_a+u_b)/2) hat((u_a-u_b)/2); the mass
//    beyond u_a = 1, u_b = 1 is tail2_same(a, b) = (a+b)^3 (2-a+b)/12 - b^4/3 and beyond
//    u_a = 1, u_b = -1 tail2_opposite(a, b) = (a-b)^3 (2-a-b)/12;
//  - three faces: beyond u = (1,1,1) tail3_same = (y+z)^3 (2x-y+z)/24 - z^4/6, beyond
//    (1,1,-1) tail3_opposite = (y-z)^3 (2x-y-z)/24.
// T may be double or a vector of doubles (the pp-form evaluates both cosets at once).

namespace bcc::quartic {

template <class T>
T pow4(T t) {
    const T t2 = t * t;
    return t2 * t2;
}

template <class T>
T tail1_near(T x) {
    return pow4(1.0 + x) * (1.0 / 6.0) - pow4(x) * (2.0 / 3.0);
}
template <class T>
T tail1_far(T x) {
    return pow4(1.0 - x) * (1.0 / 6.0);
}
template <class T>
T tail2_same(T a, T b) {
    const T s = a + b;
    return s * s * s * (2.0 - a + b) * (1.0 / 12.0) - pow4(b) * (1.0 / 3.0);
}
template <class T>
T tail2_opposite(T a, T b) {
    const T d = a - b;
    return d * d * d * (2.0 - a - b) * (1.0 / 12.0);
}
template <class T>
T tail3_same(T x, T y, T z) {
    const T s = y + z;
    return s * s * s * (2.0 * x - y + z) * (1.0 / 24.0) - pow4(z) * (1.0 / 6.0);
}
template <class T>
T tail3_opposite(T x, T y, T z) {
    const T d = y - z;
    return d * d * d * (2.0 * x - y - z) * (1.0 / 24.0);
}

}  // namespace bcc::quartic
