#pragma once
// The pictures of a slice (docs/DESIGN.md §eval): a grey image through a window, or three
// panels side by side (reference, reconstruction, error on a diverging scale with its
// colour bar) and a caption drawn in a built-in 5x7 font, so the picture carries its own
// numbers. Small slices are enlarged by a whole factor (nearest pixel) to at least
// kMinSide pixels, so that one data point stays one block of pixels.
#include <array>
#include <string>
#include <vector>

namespace bcc {

constexpr int kMinSide = 256;

struct Window {
    double lo = 0, hi = 1;
};
// LO -> 0, HI -> 255, linear between, clamped outside (grey levels are the data's, no gamma).
unsigned char window_grey(double x, const Window& w);
// e in [-range, range] on a blue-white-red scale; exactly white at 0 (and for range 0).
std::array<unsigned char, 3> diverging_rgb(double e, double range);

struct Rgb8 {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;  // row-major, top row first, 3 bytes a pixel
    Rgb8(int w, int h, unsigned char fill) : width(w), height(h), rgb(std::size_t(w) * h * 3, fill) {}
    void set(int x, int y, const std::array<unsigned char, 3>& c);
    std::array<unsigned char, 3> get(int x, int y) const;
};

// Text in the 5x7 font (digits, A-Z with a-z drawn as capitals, " .,:;=+-/()%_"), each
// pixel of the font `scale` pixels wide; others are blank. Returns the width drawn.
int draw_text(Rgb8& img, int x, int y, const std::string& s, int scale, const std::array<unsigned char, 3>& c);
int text_width(const std::string& s, int scale);

// The whole factor that brings the longer side of cols x rows to at least kMinSide (at most 16).
int slice_zoom(int cols, int rows);

struct SliceGreyImage {
    int width, height, zoom;
    std::vector<unsigned char> grey;
};
SliceGreyImage grey_slice_image(const std::vector<double>& values, int cols, int rows, const Window& w);

// Where each panel's data point lands: panel p's (col, row) at
// (x0[p] + col*zoom, y0 + row*zoom), zoom x zoom pixels.
struct PanelLayout {
    int zoom = 1, x0[3] = {0, 0, 0}, y0 = 0;
};
struct ComparisonText {
    std::string title[3];  // above each panel
    std::string caption;   // below them
    std::string units;     // after the colour bar's numbers ("" for none)
};
Rgb8 comparison_image(const std::vector<double>& ref, const std::vector<double>& recon, int cols, int rows,
                      const Window& w, double error_range, const ComparisonText& text, PanelLayout* layout);

// printf("%.3G") : numbers in the font's alphabet.
std::string short_number(double x);

}  // namespace bcc
