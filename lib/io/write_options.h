#pragma once
// What a writer is asked for beyond the volume (resample --output-type, --compress, --like), and
// the one conversion of float samples to a stored integer type every writer shares.
#include <cstdint>
#include <string>
#include <vector>

namespace bcc {

struct WriteOptions {
    std::string type;             // "" or "float32": float samples; else uint8|int16|uint16 (rounded, clamped)
    double slope = 0, inter = 0;  // stored = (value - inter) / slope for an integer type (NIfTI); 0: none
    bool compress = false;        // NRRD: encoding gzip; VDB: OpenVDB's own compression
    bool is_float() const { return type.empty() || type == "float32"; }
};

const char* output_type_names();  // "uint8|int16|uint16|float32"
// Throws bcc::UsageError "--output-type: expected uint8|int16|uint16|float32, given 'x'".
void check_output_type(const std::string& t);

// The samples in o.type (little-endian bytes): (x - inter) / slope when slope != 0, rounded
// half away from zero, clamped to the type's range; NaN stores 0. `clamped` counts both.
std::vector<unsigned char> encode_samples(const std::vector<float>& x, const WriteOptions& o, std::uint64_t& clamped);
int sample_bytes(const std::string& type);  // 1, 2 or 4
// The same rounding and clamping, kept as float (a format whose grids are float, VDB): the
// values an integer file would hold, whose zero low mantissa bits then compress.
std::vector<float> quantize_samples(const std::vector<float>& x, const WriteOptions& o, std::uint64_t& clamped);

}  // namespace bcc
