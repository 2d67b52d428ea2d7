#pragma once
// Images for render output: EXR (float RGBA plus named extra channels such as depth,
// normal.x and angle) and PNG (8-bit). Rows are stored top-down; GL reads bottom-up, so
// its readback goes through flip_rows() first.
#include <map>
#include <string>
#include <vector>

namespace bcc {

struct Image {
    int width = 0, height = 0;
    std::map<std::string, std::vector<float>> channels;  // each width*height, row-major, top row first

    Image() = default;
    Image(int w, int h) : width(w), height(h) {}
    std::vector<float>& channel(const std::string& name);  // created zeroed on first use
    const std::vector<float>& channel(const std::string& name) const;  // throws if absent
    bool has(const std::string& name) const { return channels.count(name) != 0; }
};

// Reverses the row order of a bottom-up buffer of `components` floats per pixel.
void flip_rows(std::vector<float>& data, int width, int height, int components);

// Every channel as 32-bit float, atomically (temporary name, then rename).
void write_exr(const Image& img, const std::string& path);
Image read_exr(const std::string& path);

// R, G, B (and A when present) in [0,1] linear, written as 8-bit sRGB.
void write_png_rgb(const Image& img, const std::string& path);
// One channel mapped linearly from [lo, hi] to 0..255 (clamped), no gamma: for error
// images whose grey level is a measurement (0 degrees black, >= 30 degrees white).
void write_png_gray(const Image& img, const std::string& channel, float lo, float hi, const std::string& path);
// 8-bit pixels as they are (1 grey, 3 RGB or 4 RGBA bytes a pixel, top row first): for
// pictures whose bytes were chosen already (slice windows, colour scales).
void write_png_8bit(const std::vector<unsigned char>& bytes, int width, int height, int components,
                    const std::string& path);
// 8-bit samples of a PNG (grey, RGB or RGBA), for tests: returns channels per pixel.
std::vector<unsigned char> read_png(const std::string& path, int* width, int* height, int* components);

}  // namespace bcc
