#pragma once
// A 1D transfer function for emission-absorption rendering (docs/DESIGN.md §render): control points
// "value r g b a", piecewise linear between them and clamped beyond the first and last.
// r, g, b is the emitted colour (linear, 0..1); a is the opacity of one voxel of depth
// (the ray caster corrects it for its step).
#include <array>
#include <string>
#include <vector>

namespace bcc {

struct TransferFunction {
    struct Point {
        double value;
        std::array<double, 4> rgba;
    };
    std::vector<Point> points;  // at least two, values strictly increasing

    std::array<double, 4> operator()(double value) const;
    // n RGBA entries at n equally spaced values from the first point's to the last's.
    std::vector<float> table(int n) const;
};

// One point a line, '#' starts a comment, blank lines are skipped; the points may come in
// any order. Throws bcc::Error naming FILE:LINE for a malformed line, a component outside
// 0..1, two points at one value, or fewer than two points.
// The file must be a regular file of at most 16 MiB (io/input_file.h).
TransferFunction read_transfer_function(const std::string& path);
// The same over text in memory (`path` in messages): the fuzzing entry point.
TransferFunction parse_transfer_function(const std::string& text, const std::string& path);

}  // namespace bcc
