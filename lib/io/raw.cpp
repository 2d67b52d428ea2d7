#include <bccvol/io/raw.h>
#include <cstdio>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/input_file.h>
#include <bccvol/util/error.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <vector>

namespace bcc {

namespace {

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

struct TypeInfo {
    SampleType type;
    const char* name;
    std::size_t size;
};
constexpr TypeInfo kTypes[] = {
    {SampleType::Int8, "int8", 1},     {SampleType::UInt8, "uint8", 1},     {SampleType::Int16, "int16", 2},
    {SampleType::UInt16, "uint16", 2}, {SampleType::Int32, "int32", 4},     {SampleType::UInt32, "uint32", 4},
    {SampleType::Float32, "float32", 4}, {SampleType::Float64, "float64", 8},
};

const TypeInfo& info(SampleType t) {
    for (const auto& i : kTypes)
        if (i.type == t) return i;
    return kTypes[0];
}

template <typename T>
float load(const unsigned char* p, bool swap) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (swap)
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return float(v);
}

template <typename T>
void decode_as(const unsigned char* p, std::size_t n, bool swap, float* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = load<T>(p + i * sizeof(T), swap);
}

std::vector<std::string> split_list(const std::string& s, const char* seps) {
    std::vector<std::string> parts;
    std::string cur;
    for (char c : s) {
        if (std::strchr(seps, c)) {
            parts.push_back(cur);
            cur.clear();
        } else if (c != ' ' && c != '\t') {
            cur += c;
        }
    }
    parts.push_back(cur);
    return parts;
}

std::string dims_string(const std::array<int, 3>& d) {
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

SampleType parse_sample_type(const std::string& s) {
    for (const auto& i : kTypes)
        if (s == i.name) return i.type;
    if (s == "float") return SampleType::Float32;
    if (s == "double") return SampleType::Float64;
    throw Error("sample type: expected int8, uint8, int16, uint16, int32, uint32, float32 or float64, given '" + s +
                "'");
}

const char* sample_type_name(SampleType t) { return info(t).name; }
std::size_t sample_size(SampleType t) { return info(t).size; }

bool parse_number(const std::string& s, double& out) {
    if (s.empty() || std::isspace((unsigned char)s[0])) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && errno == 0 && std::isfinite(out);
}

bool parse_integer(const std::string& s, long long& out) {
    if (s.empty() || std::isspace((unsigned char)s[0])) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtoll(s.c_str(), &end, 10);
    return end == s.c_str() + s.size() && errno == 0;
}

// ---- SampleDecoder ----

SampleDecoder::SampleDecoder(SampleType type, bool big_endian, float* out, std::uint64_t count)
    : type_(type), swap_(big_endian != kHostBigEndian && sample_size(type) > 1), size_(sample_size(type)),
      out_(out), needed_(count * sample_size(type)) {}

void SampleDecoder::decode(const unsigned char* p, std::size_t n) {
    float* dst = out_ + (seen_ / size_);
    switch (type_) {
        case SampleType::Int8: decode_as<std::int8_t>(p, n, swap_, dst); break;
        case SampleType::UInt8: decode_as<std::uint8_t>(p, n, swap_, dst); break;
        case SampleType::Int16: decode_as<std::int16_t>(p, n, swap_, dst); break;
        case SampleType::UInt16: decode_as<std::uint16_t>(p, n, swap_, dst); break;
        case SampleType::Int32: decode_as<std::int32_t>(p, n, swap_, dst); break;
        case SampleType::UInt32: decode_as<std::uint32_t>(p, n, swap_, dst); break;
        case SampleType::Float32: decode_as<float>(p, n, swap_, dst); break;
        case SampleType::Float64: decode_as<double>(p, n, swap_, dst); break;
    }
    seen_ += n * size_;
}

std::size_t SampleDecoder::feed(const unsigned char* bytes, std::size_t n) {
    const std::size_t take = std::size_t(std::min<std::uint64_t>(n, needed_ - seen_ - carried_));
    std::size_t used = 0;
    if (carried_ > 0) {  // complete the sample split across the previous chunk
        const std::size_t more = std::min(size_ - carried_, take);
        std::memcpy(carry_ + carried_, bytes, more);
        carried_ += more;
        used = more;
        if (carried_ < size_) return used;
        carried_ = 0;
        decode(carry_, 1);
    }
    const std::size_t whole = (take - used) / size_;
    decode(bytes + used, whole);
    used += whole * size_;
    carried_ = take - used;
    std::memcpy(carry_, bytes + used, carried_);
    return take;
}

std::string SampleDecoder::truncation_message(const std::string& file) const {
    return file + ": expected " + std::to_string(needed_) + " bytes of " + sample_type_name(type_) + " data, found " +
           std::to_string(seen_ + carried_);
}

void decode_from_file(std::FILE* f, SampleDecoder& dec) {
    std::vector<unsigned char> buf(std::size_t(1) << 20);
    while (!dec.done()) {
        const std::size_t n = std::fread(buf.data(), 1, buf.size(), f);
        if (n == 0) break;
        dec.feed(buf.data(), n);
    }
}

namespace {
std::string printf_g(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}
}  // namespace

Volume make_cc_volume(const std::array<int, 3>& dims, const std::array<double, 3>& spacing,
                      const std::array<double, 3>& origin, const std::string& file) {
    LatticeSpec spec;
    spec.kind = LatticeKind::CC;
    spec.size = dims;
    for (int a = 0; a < 3; ++a) {
        // Denormal spacings come from no scanner, and their reciprocals overflow (issue 17).
        if (!(std::isfinite(spacing[a]) && spacing[a] >= 1e-30))
            throw Error(file + ": expected a positive spacing of at least 1e-30 on axis " + std::to_string(a) +
                        ", given " + printf_g(spacing[a]));
        if (!std::isfinite(origin[a]))
            throw Error(file + ": expected a finite origin, given " + std::to_string(origin[a]));
        spec.box.lo[a] = origin[a];
        spec.box.hi[a] = origin[a] + double(dims[a] - 1) * spacing[a];
    }
    try {
        return Volume(spec);
    } catch (const Error& e) {
        throw Error(file + ": " + e.what());
    }
}

// ---- raw files ----

RawLayout parse_raw_layout(const std::string& dims, const std::string& type, const std::string& spacing,
                           const std::string& endian) {
    RawLayout l;
    const auto d = split_list(dims, "xX,");
    long long v[3] = {0, 0, 0};
    if (d.size() != 3 || !parse_integer(d[0], v[0]) || !parse_integer(d[1], v[1]) || !parse_integer(d[2], v[2]))
        throw UsageError("--dims: expected nx x ny x nz (e.g. 256x256x108), given '" + dims + "'");
    for (int a = 0; a < 3; ++a) {
        if (v[a] < 2 || v[a] > 1000000)
            throw UsageError("--dims: expected 2..1000000 samples per axis, given '" + dims + "'");
        l.dims[a] = int(v[a]);
    }
    try {
        l.type = sample_type_name(parse_sample_type(type));
    } catch (const Error& e) {
        throw UsageError(std::string("--type: ") + (e.what() + std::strlen("sample type: ")));
    }
    const auto s = split_list(spacing.empty() ? "1" : spacing, ",");
    if (s.size() != 1 && s.size() != 3)
        throw UsageError("--spacing: expected one number or three 'sx,sy,sz', given '" + spacing + "'");
    for (int a = 0; a < 3; ++a) {
        double h = 0;
        if (!parse_number(s[s.size() == 1 ? 0 : a], h) || h <= 0)
            throw UsageError("--spacing: expected positive numbers 'sx,sy,sz' or 's', given '" + spacing + "'");
        l.spacing[a] = h;
    }
    if (endian == "big")
        l.big_endian = true;
    else if (endian != "little" && !endian.empty())
        throw UsageError("--endian: expected little or big, given '" + endian + "'");
    return l;
}

namespace {

// `found` bytes from position 0 of `f`; the size is checked before anything is allocated.
Volume read_raw_from(std::FILE* f, std::uint64_t found, const std::string& path, const RawLayout& layout) {
    const SampleType type = parse_sample_type(layout.type);
    for (int d : layout.dims)
        if (d < 2 || d > 1000000)
            throw Error(path + ": expected 2..1000000 samples per axis, given " + dims_string(layout.dims));
    const std::uint64_t count = std::uint64_t(layout.dims[0]) * layout.dims[1] * layout.dims[2];  // <= 10^18
    std::uint64_t expected = 0;
    const bool overflow = __builtin_mul_overflow(count, std::uint64_t(sample_size(type)), &expected) ||
                          __builtin_add_overflow(expected, layout.byte_skip, &expected);
    // An exact size is the only check a headerless file allows against wrong dims or type.
    if (overflow || found != expected) {
        std::ostringstream msg;
        msg << path << ": expected ";
        if (overflow) msg << "more than 2^64";
        else msg << expected;
        msg << " bytes (" << dims_string(layout.dims) << " " << layout.type;
        if (layout.byte_skip) msg << " after " << layout.byte_skip << " skipped";
        msg << "), found " << found;
        throw Error(msg.str());
    }
    Volume v = make_cc_volume(layout.dims, layout.spacing, layout.origin, path);
    v.meta["bccvol:source"] = "raw:" + path;
    if (fseeko(f, off_t(layout.byte_skip), SEEK_SET) != 0)
        throw Error("cannot read '" + path + "': " + std::strerror(errno));
    SampleDecoder dec(type, layout.big_endian, v.coset[0].data(), count);
    decode_from_file(f, dec);
    if (!dec.done()) throw Error(dec.truncation_message(path));
    return v;
}

}  // namespace

Volume read_raw(const std::string& path, const RawLayout& layout) {
    InputFile in = open_input_file(path);
    return read_raw_from(in.file.get(), in.size, path, layout);
}

Volume read_raw_bytes(const void* data, std::size_t size, const RawLayout& layout, const std::string& name) {
    // fmemopen refuses a zero size; an empty file is a size mismatch like any other.
    static const char empty = 0;
    FilePtr f(fmemopen(const_cast<void*>(size ? data : &empty), size ? size : 1, "rb"), &std::fclose);
    if (!f) throw Error("cannot read '" + name + "' from memory: " + std::strerror(errno));
    return read_raw_from(f.get(), size, name, layout);
}

}  // namespace bcc
