#include <bccvol/render/transfer_function.h>
#include <bccvol/io/input_file.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace bcc {

std::array<double, 4> TransferFunction::operator()(double v) const {
    if (v <= points.front().value) return points.front().rgba;
    if (v >= points.back().value) return points.back().rgba;
    const auto hi = std::upper_bound(points.begin(), points.end(), v,
                                     [](double x, const Point& p) { return x < p.value; });
    const Point& a = hi[-1];
    const double t = (v - a.value) / (hi->value - a.value);
    std::array<double, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = a.rgba[i] + t * (hi->rgba[i] - a.rgba[i]);
    return c;
}

std::vector<float> TransferFunction::table(int n) const {
    const double lo = points.front().value, hi = points.back().value;
    std::vector<float> t(std::size_t(n) * 4);
    for (int i = 0; i < n; ++i) {
        const std::array<double, 4> c = (*this)(lo + (hi - lo) * i / (n - 1));
        for (int j = 0; j < 4; ++j) t[std::size_t(i) * 4 + j] = float(c[j]);
    }
    return t;
}

TransferFunction read_transfer_function(const std::string& path) {
    InputFile f = open_input_file(path);  // a regular file: a FIFO or a device is refused at once
    constexpr std::uint64_t kMost = 16 << 20;
    if (f.size > kMost)
        throw Error("transfer function '" + path + "': expected at most 16 MiB of text, given " +
                    std::to_string(f.size) + " bytes");
    std::string text(std::size_t(f.size), '\0');
    text.resize(std::fread(&text[0], 1, text.size(), f.file.get()));
    return parse_transfer_function(text, path);
}

TransferFunction parse_transfer_function(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    TransferFunction tf;
    std::vector<int> line_of;  // for the duplicate-value message
    int lineno = 0;
    for (std::string line; std::getline(in, line);) {
        ++lineno;
        const std::string where = path + ":" + std::to_string(lineno) + ": ";
        line = line.substr(0, line.find('#'));
        std::istringstream s(line);
        TransferFunction::Point p;
        if (!(s >> p.value)) {
            std::string word;
            if (std::istringstream(line) >> word)
                throw Error(where + "expected 'value r g b a', given '" + line + "'");
            continue;  // blank or comment only
        }
        std::string rest;
        if (!(s >> p.rgba[0] >> p.rgba[1] >> p.rgba[2] >> p.rgba[3]) || (s >> rest) || !std::isfinite(p.value))
            throw Error(where + "expected 'value r g b a', given '" + line + "'");
        for (double c : p.rgba)
            if (!(c >= 0 && c <= 1)) throw Error(where + "expected r, g, b, a in 0..1, given '" + line + "'");
        tf.points.push_back(p);
        line_of.push_back(lineno);
    }
    std::vector<std::size_t> order(tf.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return tf.points[a].value < tf.points[b].value; });
    TransferFunction sorted;
    for (std::size_t i : order) {
        if (!sorted.points.empty() && sorted.points.back().value == tf.points[i].value)
            throw Error(path + ":" + std::to_string(line_of[i]) + ": expected one point per value, given a second at " +
                        std::to_string(tf.points[i].value));
        sorted.points.push_back(tf.points[i]);
    }
    if (sorted.points.size() < 2)
        throw Error("transfer function '" + path + "': expected at least two points, given " +
                    std::to_string(sorted.points.size()));
    return sorted;
}

}  // namespace bcc
