#pragma once
// Where a volume lies in the scanner's space (docs/DESIGN.md §lattices, "World frame"). Everything
// computes in the axis-aligned box coordinates of LatticeSpec; the frame maps those to the
// coordinates of the scan the data came from, so that writers put every sample where the
// source had it, whatever the lattice and step. Identity by default (a function's volume).
#include <bccvol/lattice/lattice.h>

#include <array>
#include <map>
#include <string>

namespace bcc {

using Mat3 = std::array<Vec3, 3>;  // rows

struct WorldFrame {
    // scanner = matrix * box + offset; any invertible matrix (oblique and flipped included).
    Mat3 matrix{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    Vec3 offset{0, 0, 0};
    // Provenance: the NIfTI xform codes the source had (0: none; written back as given) and
    // the NRRD space the coordinates are in ("right-anterior-superior", "left-posterior-
    // superior", ...; empty: none named). NIfTI input is RAS.
    int sform_code = 0, qform_code = 0;
    std::string space;

    Vec3 apply(const Vec3& box) const;        // box coordinates -> scanner
    Vec3 apply_linear(const Vec3& d) const;   // a displacement
    Vec3 inverse(const Vec3& scanner) const;  // scanner -> box coordinates
    bool is_identity() const;                 // matrix and offset (provenance aside)
    bool oblique() const;                     // off-diagonal terms that are not rounding
    // The same map in RAS coordinates (what NIfTI stores): LPS and LAS spaces flip x (and y);
    // RAS, no space or a space without an anatomical sense are taken as they are.
    WorldFrame to_ras() const;
    // The same points in `space` (a frame in RAS, LPS or LAS); empty or unknown: as to_ras.
    WorldFrame in_space(const std::string& space) const;
    // "m00 m01 m02 t0 m10 m11 m12 t1 m20 m21 m22 t2" (%.17g), and back (bcc::Error if not 12
    // finite numbers with an invertible matrix).
    std::string affine_string() const;
    static WorldFrame parse_affine(const std::string& s);
    bool operator==(const WorldFrame& o) const;
};

// Signs that turn `space`'s coordinates into RAS (+1 or -1 per axis).
Vec3 ras_signs(const std::string& space);

// The frame as file metadata (VDB): bccvol:frame (the affine), bccvol:frame_space,
// bccvol:nifti_sform_code and bccvol:nifti_qform_code, each only when it says something.
void put_frame_keys(const WorldFrame& f, std::map<std::string, std::string>& meta);
// Removes those keys from `meta` and returns the frame they describe (identity if none).
// Throws bcc::Error naming the key when a value does not parse.
WorldFrame take_frame_keys(std::map<std::string, std::string>& meta);
// Only the two code keys (NRRD, whose own fields hold the affine and the space).
void put_code_keys(const WorldFrame& f, std::map<std::string, std::string>& meta);
void take_code_keys(std::map<std::string, std::string>& meta, WorldFrame& f);

// Coset c's index -> scanner map of `spec` under `f`: columns (the images of the unit index
// steps) and the position of index (0,0,0). What VDB transforms and NIfTI affines store.
struct IndexMap {
    Mat3 matrix;  // rows; column a = image of index step e_a
    Vec3 origin;
};
IndexMap index_to_scanner(const WorldFrame& f, const LatticeSpec& spec, int c);

}  // namespace bcc
