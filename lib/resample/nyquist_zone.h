#pragma once
// The Nyquist region of a sampling lattice (docs/DESIGN.md §resample): the frequencies, centred
// on zero, that the lattice represents without aliasing; what `resample --filter lowpass`
// keeps of a source before sampling it on that lattice. Frequencies xi are angular, in
// radians per world unit; h is the world step per lattice unit (CC spacing, BCC
// doubled-grid step), axis by axis.
//   CC:  the cube |xi_a| h_a <= pi.
//   BCC: the first Brillouin zone of the reciprocal FCC lattice, the rhombic dodecahedron
//        |xi_a| h_a + |xi_b| h_b <= pi for every pair of axes a != b.
#include <bccvol/lattice/lattice.h>

namespace bcc {

struct NyquistZone {
    LatticeKind kind = LatticeKind::CC;
    Vec3 step{1, 1, 1};  // h: LatticeSpec::step() of the lattice

    // The closed zone (its boundary widened by a relative 1e-9, so that a lattice's own
    // highest frequencies pass its own zone).
    bool contains(const Vec3& xi) const;
    const char* shape() const;  // "cube" | "rhombic dodecahedron"
    // (2 pi)^3 times the samples per unit volume: the zone tiles frequency space under
    // the reciprocal lattice.
    double volume() const;
};

NyquistZone nyquist_zone(const LatticeSpec& s);

// Samples per unit volume of the (infinite) lattice: CC 1/(hx hy hz), BCC 1/(4 hx hy hz).
double sample_density(const LatticeSpec& s);

// BCC frequencies in lattice units t_a = xi_a h_a / pi: two give the same samples on the
// lattice iff they differ by a point of D3 (integer vectors with an even sum, the
// reciprocal FCC lattice in these units), and the zone is D3's Voronoi cell
// |t_a| + |t_b| <= 1. Returns the representative of t in that cell: t minus the closest
// point of D3 (Conway and Sloane's rounding).
Vec3 reduce_to_bcc_zone(const Vec3& t);

}  // namespace bcc
