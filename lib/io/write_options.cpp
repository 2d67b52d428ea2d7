#include <bccvol/io/write_options.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstring>

namespace bcc {

namespace {

template <class T>
void encode(const std::vector<float>& x, double slope, double inter, double lo, double hi, unsigned char* out,
            std::uint64_t& clamped) {
    for (std::size_t i = 0; i < x.size(); ++i) {
        double v = slope != 0 ? (double(x[i]) - inter) / slope : double(x[i]);
        if (std::isnan(v)) {
            v = 0;
            ++clamped;
        }
        v = std::round(v);
        if (v < lo || v > hi) {
            v = v < lo ? lo : hi;
            ++clamped;
        }
        const T t = T(v);
        std::memcpy(out + i * sizeof(T), &t, sizeof(T));  // little-endian hosts (Debian's amd64, arm64)
    }
}

}  // namespace

const char* output_type_names() { return "uint8|int16|uint16|float32"; }

void check_output_type(const std::string& t) {
    if (t != "uint8" && t != "int16" && t != "uint16" && t != "float32")
        throw UsageError(std::string("--output-type: expected ") + output_type_names() + ", given '" + t + "'");
}

int sample_bytes(const std::string& type) { return type == "uint8" ? 1 : type == "int16" || type == "uint16" ? 2 : 4; }

std::vector<float> quantize_samples(const std::vector<float>& x, const WriteOptions& o, std::uint64_t& clamped) {
    if (o.is_float()) return x;
    const std::vector<unsigned char> bytes = encode_samples(x, o, clamped);
    std::vector<float> out(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        double v = 0;
        if (o.type == "uint8") v = bytes[i];
        else if (o.type == "int16") {
            std::int16_t t;
            std::memcpy(&t, &bytes[2 * i], 2);
            v = t;
        } else {
            std::uint16_t t;
            std::memcpy(&t, &bytes[2 * i], 2);
            v = t;
        }
        out[i] = float(o.slope != 0 ? o.slope * v + o.inter : v);
    }
    return out;
}

std::vector<unsigned char> encode_samples(const std::vector<float>& x, const WriteOptions& o, std::uint64_t& clamped) {
    std::vector<unsigned char> out(x.size() * std::size_t(sample_bytes(o.type)));
    if (o.is_float()) {
        std::memcpy(out.data(), x.data(), out.size());
    } else if (o.type == "uint8") {
        encode<std::uint8_t>(x, o.slope, o.inter, 0, 255, out.data(), clamped);
    } else if (o.type == "int16") {
        encode<std::int16_t>(x, o.slope, o.inter, -32768, 32767, out.data(), clamped);
    } else if (o.type == "uint16") {
        encode<std::uint16_t>(x, o.slope, o.inter, 0, 65535, out.data(), clamped);
    } else {
        check_output_type(o.type);
    }
    return out;
}

}  // namespace bcc
