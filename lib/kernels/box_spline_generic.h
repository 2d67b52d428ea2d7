#pragma once
// A box spline for any set of integer directions in 3-D, by the de Boor-Höllig recurrence:
// the reference the closed forms (bsp_linear, bsp_quintic, bsp_quartic) are tested
// against, and written independently of them. Slow (microseconds): tests only.
//
// M_Z for n = |Z| > 3 directions, y = Z t any representation:
//     (n - 3) M_Z(y) = sum over xi in Z with Z \ xi spanning of
//                      t_xi M_{Z\xi}(y) + (1 - t_xi) M_{Z\xi}(y - xi),
// down to bases, where M_B = 1/|det B| on the half-open parallelepiped B [0,1)^3.
//
// Knot planes: the identity holds off a set of measure zero, so at a point on a knot plane
// every sub-spline is taken as its limit from one fixed side, x + (e, e^2, e^3) for e -> 0+
// (lexicographic perturbation). Which side each base case is on is decided exactly, on
// the point rounded once to a 2^-60 fixed-point grid, so the whole recurrence sees one
// consistent point; for a continuous spline that limit is its value.
#include <bccvol/lattice/lattice.h>

#include <array>
#include <vector>

namespace bcc {

class GenericBoxSpline {
public:
    using Direction = std::array<int, 3>;

    // Centred (support symmetric about 0), scaled by `covolume` so that its translates by a
    // lattice holding the directions sum to 1 (the BCC doubled grid: 4, two points per 2^3).
    // Throws std::invalid_argument unless 3 <= n <= 10 and the directions span R^3.
    explicit GenericBoxSpline(std::vector<Direction> directions, double covolume = 4.0);

    double operator()(const Vec3& x) const;
    int degree() const { return int(dirs_.size()) - 3; }
    const std::vector<Direction>& directions() const { return dirs_; }

private:
    struct Subset {
        bool spans = false;
        int basis[3] = {-1, -1, -1};  // |Z| > 3: t is nonzero on these only
        double inverse[3][3] = {};     // of the basis matrix (columns = basis directions)
        long long adj[3][3] = {};      // |Z| == 3: adjugate, so that det * lambda = adj y
        long long det = 0;
        int tie[3] = {0, 0, 0};        // |Z| == 3: sign of d lambda_i along the perturbation
        double half_box[3] = {};       // the zonotope's bounding box half-widths (pruning)
        double centre[3] = {};
    };
    struct Point;
    double eval(unsigned mask, int state, const Point& y, std::vector<double>& memo) const;

    std::vector<Direction> dirs_;
    std::vector<Subset> subsets_;  // by bit mask
    std::vector<int> pow3_;
    double scale_;
    Vec3 centre_;
};

}  // namespace bcc
