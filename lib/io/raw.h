#pragma once
// Headerless CC volumes (`--dims/--type/--spacing`), and the sample decoding that NRRD
// shares: the one place that turns typed, byte-ordered samples into floats.
#include <bccvol/lattice/volume.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace bcc {

struct RawLayout {
    std::array<int, 3> dims;
    std::string type;  // int8 uint8 int16 uint16 int32 uint32 float32 float64
    std::array<double, 3> spacing{1, 1, 1};
    std::array<double, 3> origin{0, 0, 0};
    bool big_endian = false;
    std::uint64_t byte_skip = 0;
};

// Parses the command-line spellings: dims "256x256x108", type as above (float and double
// accepted as aliases), spacing "0.957,0.957,1.5" or "1" (all axes), endian little|big
// ("" = little). Throws bcc::UsageError naming what was expected and given.
RawLayout parse_raw_layout(const std::string& dims, const std::string& type, const std::string& spacing,
                           const std::string& endian);

// Reads a CC volume; the file (a regular file: io/input_file.h) must hold exactly byte_skip +
// the samples' bytes, checked before anything is allocated.
Volume read_raw(const std::string& path, const RawLayout& layout);
// The fuzzing entry point: the same over `size` bytes in memory (`name` in messages).
Volume read_raw_bytes(const void* data, std::size_t size, const RawLayout& layout,
                      const std::string& name = "<memory>");

// ---- shared with the NRRD reader ----

enum class SampleType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

// Canonical names ("int16", "float32"); parse also takes float/double. Throws bcc::Error
// listing the accepted names.
SampleType parse_sample_type(const std::string& s);
const char* sample_type_name(SampleType t);
std::size_t sample_size(SampleType t);

// Turns a byte stream that may arrive in arbitrary chunks (file reads, inflate output)
// into float samples; a sample split across chunks is carried over.
class SampleDecoder {
public:
    SampleDecoder(SampleType type, bool big_endian, float* out, std::uint64_t count);
    // Consumes at most the bytes still needed; returns how many of `n` it used.
    std::size_t feed(const unsigned char* bytes, std::size_t n);
    bool done() const { return seen_ == needed_; }
    std::uint64_t bytes_seen() const { return seen_; }
    std::uint64_t bytes_needed() const { return needed_; }
    // "FILE: expected N bytes of int16 data, found M" for the reader to throw.
    std::string truncation_message(const std::string& file) const;

private:
    void decode(const unsigned char* p, std::size_t samples);
    SampleType type_;
    bool swap_;
    std::size_t size_;
    float* out_;
    std::uint64_t needed_, seen_ = 0;
    unsigned char carry_[8];
    std::size_t carried_ = 0;
};

// A zeroed CC volume over origin + [0, dims-1] * spacing per axis, with no padding.
// Negative spacings are not accepted (the reader flips such axes itself); errors name `file`.
Volume make_cc_volume(const std::array<int, 3>& dims, const std::array<double, 3>& spacing,
                      const std::array<double, 3>& origin, const std::string& file);

// Strict whole-string number parsing (no trailing junk, finite), for both headers.
bool parse_number(const std::string& s, double& out);
bool parse_integer(const std::string& s, long long& out);

// Feeds the decoder from `f` at its current position until done or end of file.
void decode_from_file(std::FILE* f, SampleDecoder& dec);

}  // namespace bcc
