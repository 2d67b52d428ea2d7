#include "slice_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace bcc {

namespace {

// 5x7 glyphs, one byte a row, bit 4 the leftmost pixel.
struct Glyph {
    char c;
    unsigned char row[7];
};
constexpr Glyph kFont[] = {
    {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},     {'2', {14, 17, 1, 2, 4, 8, 31}},
    {'3', {31, 2, 4, 2, 1, 17, 14}},     {'4', {2, 6, 10, 18, 31, 2, 2}},    {'5', {31, 16, 30, 1, 1, 17, 14}},
    {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},      {'8', {14, 17, 17, 14, 17, 17, 14}},
    {'9', {14, 17, 17, 15, 1, 2, 12}},   {'A', {14, 17, 17, 31, 17, 17, 17}}, {'B', {30, 17, 17, 30, 17, 17, 30}},
    {'C', {14, 17, 16, 16, 16, 17, 14}}, {'D', {28, 18, 17, 17, 17, 18, 28}}, {'E', {31, 16, 16, 30, 16, 16, 31}},
    {'F', {31, 16, 16, 30, 16, 16, 16}}, {'G', {14, 17, 16, 23, 17, 17, 15}}, {'H', {17, 17, 17, 31, 17, 17, 17}},
    {'I', {14, 4, 4, 4, 4, 4, 14}},      {'J', {7, 2, 2, 2, 2, 18, 12}},     {'K', {17, 18, 20, 24, 20, 18, 17}},
    {'L', {16, 16, 16, 16, 16, 16, 31}}, {'M', {17, 27, 21, 21, 17, 17, 17}}, {'N', {17, 17, 25, 21, 19, 17, 17}},
    {'O', {14, 17, 17, 17, 17, 17, 14}}, {'P', {30, 17, 17, 30, 16, 16, 16}}, {'Q', {14, 17, 17, 17, 21, 18, 13}},
    {'R', {30, 17, 17, 30, 20, 18, 17}}, {'S', {15, 16, 16, 14, 1, 1, 30}},  {'T', {31, 4, 4, 4, 4, 4, 4}},
    {'U', {17, 17, 17, 17, 17, 17, 14}}, {'V', {17, 17, 17, 17, 17, 10, 4}}, {'W', {17, 17, 17, 21, 21, 21, 10}},
    {'X', {17, 17, 10, 4, 10, 17, 17}},  {'Y', {17, 17, 10, 4, 4, 4, 4}},    {'Z', {31, 1, 2, 4, 8, 16, 31}},
    {'.', {0, 0, 0, 0, 0, 12, 12}},      {',', {0, 0, 0, 0, 12, 4, 8}},      {':', {0, 12, 12, 0, 12, 12, 0}},
    {';', {0, 12, 12, 0, 12, 4, 8}},     {'=', {0, 0, 31, 0, 31, 0, 0}},     {'+', {0, 4, 4, 31, 4, 4, 0}},
    {'-', {0, 0, 0, 31, 0, 0, 0}},       {'/', {1, 2, 2, 4, 8, 8, 16}},      {'(', {2, 4, 8, 8, 8, 4, 2}},
    {')', {8, 4, 2, 2, 2, 4, 8}},        {'%', {24, 25, 2, 4, 8, 19, 3}},    {'_', {0, 0, 0, 0, 0, 0, 31}},
};

const Glyph* glyph(char c) {
    if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
    for (const Glyph& g : kFont)
        if (g.c == c) return &g;
    return nullptr;
}

constexpr std::array<unsigned char, 3> kBlack{0, 0, 0};
constexpr int kTextScale = 2;
constexpr int kGap = 12;  // between panels and around the picture

void frame(Rgb8& img, int x0, int y0, int w, int h) {
    for (int x = x0 - 1; x <= x0 + w; ++x) {
        img.set(x, y0 - 1, kBlack);
        img.set(x, y0 + h, kBlack);
    }
    for (int y = y0 - 1; y <= y0 + h; ++y) {
        img.set(x0 - 1, y, kBlack);
        img.set(x0 + w, y, kBlack);
    }
}

}  // namespace

unsigned char window_grey(double x, const Window& w) {
    const double t = w.hi > w.lo ? (x - w.lo) / (w.hi - w.lo) : (x >= w.hi ? 1.0 : 0.0);
    return (unsigned char)std::lround(std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * 255.0);
}

std::array<unsigned char, 3> diverging_rgb(double e, double range) {
    if (!(range > 0) || e == 0) return {255, 255, 255};
    const double t = std::clamp(e / range, -1.0, 1.0);
    // White to a blue (negative) or a red (positive): the ends of Moreland's cool-warm map.
    const double end[3] = {t < 0 ? 59.0 : 180.0, t < 0 ? 76.0 : 4.0, t < 0 ? 192.0 : 38.0};
    const double a = std::abs(t);
    std::array<unsigned char, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = (unsigned char)std::lround(255.0 + a * (end[i] - 255.0));
    return c;
}

void Rgb8::set(int x, int y, const std::array<unsigned char, 3>& c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::memcpy(&rgb[(std::size_t(y) * width + x) * 3], c.data(), 3);
}

std::array<unsigned char, 3> Rgb8::get(int x, int y) const {
    const unsigned char* p = &rgb[(std::size_t(y) * width + x) * 3];
    return {p[0], p[1], p[2]};
}

int text_width(const std::string& s, int scale) { return int(s.size()) * 6 * scale; }

int draw_text(Rgb8& img, int x, int y, const std::string& s, int scale, const std::array<unsigned char, 3>& c) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Glyph* g = glyph(s[i]);
        if (!g) continue;
        for (int r = 0; r < 7; ++r)
            for (int b = 0; b < 5; ++b)
                if (g->row[r] & (16 >> b))
                    for (int dy = 0; dy < scale; ++dy)
                        for (int dx = 0; dx < scale; ++dx)
                            img.set(x + int(i) * 6 * scale + b * scale + dx, y + r * scale + dy, c);
    }
    return text_width(s, scale);
}

int slice_zoom(int cols, int rows) {
    const int side = std::max(cols, rows);
    return std::clamp((kMinSide + side - 1) / std::max(side, 1), 1, 16);
}

SliceGreyImage grey_slice_image(const std::vector<double>& values, int cols, int rows, const Window& w) {
    const int z = slice_zoom(cols, rows);
    SliceGreyImage img{cols * z, rows * z, z, std::vector<unsigned char>(std::size_t(cols) * z * rows * z)};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            img.grey[std::size_t(y) * img.width + x] = window_grey(values[std::size_t(y / z) * cols + x / z], w);
    return img;
}

std::string short_number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3G", x);
    return b;
}

Rgb8 comparison_image(const std::vector<double>& ref, const std::vector<double>& recon, int cols, int rows,
                      const Window& w, double error_range, const ComparisonText& text, PanelLayout* layout) {
    const int z = slice_zoom(cols, rows), pw = cols * z, ph = rows * z;
    const int line = 7 * kTextScale + 8;  // one line of text and its spacing
    const int bar_w = 16;
    const std::string top = "+" + short_number(error_range), bottom = short_number(-error_range);
    const int label_w = std::max({text_width(top, kTextScale), text_width(bottom, kTextScale),
                                  text_width(text.units, kTextScale)});
    int width = kGap + 3 * (pw + kGap) + bar_w + 6 + label_w + kGap;
    width = std::max(width, kGap + text_width(text.caption, kTextScale) + kGap);
    const int height = kGap + line + ph + kGap + line + kGap;
    Rgb8 img(width, height, 255);
    PanelLayout l;
    l.zoom = z;
    l.y0 = kGap + line;
    for (int p = 0; p < 3; ++p) l.x0[p] = kGap + p * (pw + kGap);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const std::size_t j = std::size_t(r) * cols + c;
            const unsigned char gr = window_grey(ref[j], w), gc = window_grey(recon[j], w);
            const std::array<unsigned char, 3> e = diverging_rgb(recon[j] - ref[j], error_range);
            for (int dy = 0; dy < z; ++dy)
                for (int dx = 0; dx < z; ++dx) {
                    const int x = c * z + dx, y = l.y0 + r * z + dy;
                    img.set(l.x0[0] + x, y, {gr, gr, gr});
                    img.set(l.x0[1] + x, y, {gc, gc, gc});
                    img.set(l.x0[2] + x, y, e);
                }
        }
    for (int p = 0; p < 3; ++p) {
        frame(img, l.x0[p], l.y0, pw, ph);
        // A title wider than its panel is drawn at half size rather than over the next one.
        const int scale = text_width(text.title[p], kTextScale) <= pw + kGap / 2 ? kTextScale : 1;
        draw_text(img, l.x0[p], kGap + (kTextScale - scale) * 7, text.title[p], scale, kBlack);
    }
    // The colour bar: +range at the top, -range at the bottom, white in the middle.
    const int bx = l.x0[2] + pw + kGap;
    for (int y = 0; y < ph; ++y) {
        const double e = error_range * (1.0 - 2.0 * (y + 0.5) / ph);
        for (int x = 0; x < bar_w; ++x) img.set(bx + x, l.y0 + y, diverging_rgb(e, error_range));
    }
    frame(img, bx, l.y0, bar_w, ph);
    const int tx = bx + bar_w + 6, th = 7 * kTextScale;
    draw_text(img, tx, l.y0, top, kTextScale, kBlack);
    draw_text(img, tx, l.y0 + ph / 2 - th / 2, "0", kTextScale, kBlack);
    draw_text(img, tx, l.y0 + ph - th, bottom, kTextScale, kBlack);
    if (!text.units.empty()) draw_text(img, tx, l.y0 + ph / 4 - th / 2, text.units, kTextScale, kBlack);
    draw_text(img, kGap, l.y0 + ph + kGap, text.caption, kTextScale, kBlack);
    if (layout) *layout = l;
    return img;
}

}  // namespace bcc
