#pragma once
// Orthogonal slices of a reconstruction (docs/DESIGN.md §eval): the plane a = position of
// the world, sampled on a grid of the other two axes and evaluated through the
// Reconstructor, so a BCC volume is seen through its kernel, never through one coset.
// With a reference the grid is the reference's own points, so its panel holds its
// samples untouched and the error is measured where the truth is.
#include <bccvol/eval/reference_error.h>

#include <optional>
#include <string>
#include <vector>

namespace bcc {

// A slice's grid: `cols` by `rows` world points on the plane x_axis = position, columns
// along axis u, rows along axis v (z slices: u = x, v = y; y slices: x, z; x slices: y, z),
// the top row at the largest v so that +v points up in the image.
struct SliceGrid {
    int axis = 2, u = 0, v = 1;
    double position = 0;
    int cols = 0, rows = 0;
    double u0 = 0, du = 0, v0 = 0, dv = 0;  // column c at u0 + c du, row r at v0 + (rows-1-r) dv
    Vec3 point(int col, int row) const;
    std::vector<Vec3> points() const;  // row-major, top row first
};

int parse_axis(const std::string& s);  // "x" | "y" | "z"; UsageError otherwise
const char* axis_name(int axis);

// Where along the axis: a world coordinate, or an index of the lattice the slice is drawn
// on (CC index; BCC doubled-grid units).
struct SlicePosition {
    std::optional<double> world, index;  // neither: the middle of the box
};

// The grid over `spec`'s box: `size` (cols, rows) or, when 0, the lattice's own spacing
// (CC samples, BCC doubled-grid points) along u and v. UsageError for a position outside
// the box, a size outside 2..16384 or both kinds of position.
SliceGrid volume_slice_grid(const LatticeSpec& spec, int axis, const SlicePosition& at, std::array<int, 2> size);

// The grid of a reference's own points inside `box` on its plane nearest the position
// (index: the reference's index). UsageError as above, or bcc::Error when the box holds
// fewer than 2 of its points along u or v.
SliceGrid reference_slice_grid(const LatticeSpec& ref, const Box& box, int axis, const SlicePosition& at);

// The reference's samples at a grid from reference_slice_grid (nearest sample: exact there).
std::vector<double> reference_slice(const Volume& ref, const SliceGrid& g);

struct SliceStats {
    double rmse = 0, max_abs = 0;  // of recon - reference
    double min = 0, max = 0;       // of the reference
};
SliceStats slice_error(const std::vector<double>& ref, const std::vector<double>& recon);

// The value at the percentile p (0..100) of `values` (nearest rank).
double percentile(std::vector<double> values, double p);

}  // namespace bcc
