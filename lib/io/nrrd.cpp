#include <bccvol/io/nrrd.h>
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/gzip_stream.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/vdb_guard.h>
#include <bccvol/util/echo.h>
#include <bccvol/io/raw.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

namespace bcc {

namespace {

enum class Encoding { Raw, Gzip, Ascii };

struct Header {
    std::string path;  // of the header, for messages and relative data files
    std::map<std::string, std::string> fields;  // canonical field name -> value
    std::map<std::string, std::string> keyvalues;
    bool has_inline_data = false;  // a blank line ended the header; data follow it
};

// Parsed header, ready to read data with.
struct Layout {
    SampleType type = SampleType::Float32;
    std::array<int, 3> sizes{0, 0, 0};
    std::array<double, 3> spacing{1, 1, 1};  // may be negative: that axis is flipped after reading
    std::array<double, 3> origin{0, 0, 0};
    Encoding encoding = Encoding::Raw;
    bool big_endian = false;
    std::string data_path;  // empty: inline
    long long line_skip = 0;
    long long byte_skip = 0;  // -1: the data are the last bytes of the file
    WorldFrame frame;         // space as given; an oblique frame's box starts at 0
    // A BCC file (dimension 4, bccvol_lattice:=bcc): sizes are one coset's stored dims, the
    // two cosets the fourth, slowest axis; the lattice comes from the keys, and the geometry
    // fields, coset 0's, are checked against it instead of read (docs/formats.md).
    bool bcc = false;
    std::vector<std::array<double, 3>> directions;  // as given, for that check
    std::optional<std::array<double, 3>> given_origin;
};

[[noreturn]] void fail(const Header& h, const std::string& what) { throw Error(h.path + ": " + what); }

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    return w;
}

// Field names as the NRRD spec spells them (older spellings without spaces included),
// mapped to one canonical name.
const std::map<std::string, std::string>& known_fields() {
    static const std::map<std::string, std::string> m = {
        {"type", "type"}, {"dimension", "dimension"}, {"sizes", "sizes"}, {"spacings", "spacings"},
        {"space directions", "space directions"}, {"space origin", "space origin"}, {"encoding", "encoding"},
        {"endian", "endian"}, {"data file", "data file"}, {"datafile", "data file"}, {"line skip", "line skip"},
        {"lineskip", "line skip"}, {"byte skip", "byte skip"}, {"byteskip", "byte skip"}, {"space", "space"},
        {"space dimension", "space dimension"},
        // Accepted and ignored: they do not change where samples are or what they hold.
        {"content", "content"}, {"kinds", "kinds"}, {"centers", "centers"}, {"centerings", "centers"},
        {"labels", "labels"}, {"units", "units"}, {"min", "min"}, {"max", "max"}, {"old min", "old min"},
        {"oldmin", "old min"}, {"old max", "old max"}, {"oldmax", "old max"}, {"axis mins", "axis mins"},
        {"axismins", "axis mins"}, {"axis maxs", "axis maxs"}, {"axismaxs", "axis maxs"},
        {"thicknesses", "thicknesses"}, {"sample units", "sample units"}, {"sampleunits", "sample units"},
        {"space units", "space units"}, {"measurement frame", "measurement frame"}, {"number", "number"},
        {"block size", "block size"}, {"blocksize", "block size"},
    };
    return m;
}

// The volume's "bccvol:NAME" entries are the NRRD keys "bccvol_NAME": pynrrd splits a header
// line at its first ':' (so every "bccvol:..." key was its one field "bccvol", and a second
// one a duplicate it refuses), and ITK and teem take either. Files written before still read.
std::string nrrd_key(const std::string& meta) {
    return meta.rfind("bccvol:", 0) == 0 ? "bccvol_" + meta.substr(7) : meta;
}

std::optional<std::string> meta_key(const std::string& key) {
    if (key.rfind("bccvol:", 0) == 0) return key;
    if (key.rfind("bccvol_", 0) == 0) return "bccvol:" + key.substr(7);
    return std::nullopt;
}

// NRRD key/value escapes are exactly "\n" and "\\".
std::string unescape(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\\' && i + 1 < s.size() && (s[i + 1] == 'n' || s[i + 1] == '\\')) {
            out += s[i + 1] == 'n' ? '\n' : '\\';
            ++i;
        } else {
            out += s[i];
        }
    }
    return out;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '\\') out += "\\\\";
        else if (c == '\n') out += "\\n";
        else out += c;
    }
    return out;
}

// Reads one line without its '\n'; false at end of file. A cap keeps a binary file
// that happens to start with the magic from being swallowed whole as "one line".
bool read_line(std::FILE* f, std::string& line, const Header& h) {
    line.clear();
    int c;
    while ((c = std::fgetc(f)) != EOF && c != '\n') {
        line += char(c);
        if (line.size() > (1u << 16)) fail(h, "expected header lines of at most 64 KiB, found a longer one");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return c != EOF || !line.empty();
}

Header read_header(std::FILE* f, const std::string& path) {
    Header h;
    h.path = path;
    std::string line;
    if (!read_line(f, line, h) || line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' ||
        line[7] > '9')
        fail(h, "expected the NRRD magic 'NRRD000N' on the first line, found '" + line.substr(0, 16) + "'");
    while (read_line(f, line, h)) {
        if (line.empty()) {
            h.has_inline_data = true;
            break;
        }
        if (line[0] == '#') continue;
        const auto kv = line.find(":=");
        const auto fv = line.find(": ");
        if (kv != std::string::npos && (fv == std::string::npos || kv < fv)) {
            h.keyvalues[unescape(line.substr(0, kv))] = unescape(line.substr(kv + 2));
            continue;
        }
        if (fv == std::string::npos)
            fail(h, "expected header lines 'field: value', '# comment' or 'key:=value', found '" + line + "'");
        const std::string name = line.substr(0, fv);
        const auto known = known_fields().find(name);
        if (known == known_fields().end()) fail(h, "unknown NRRD field '" + name + "'");
        if (!h.fields.emplace(known->second, trim(line.substr(fv + 2))).second)
            fail(h, "field '" + name + "' given twice");
    }
    return h;
}

const std::string& required(const Header& h, const std::string& field, const char* example) {
    auto it = h.fields.find(field);
    if (it == h.fields.end()) fail(h, "missing field '" + field + "' (expected e.g. '" + field + ": " + example + "')");
    return it->second;
}

const std::string* optional_field(const Header& h, const std::string& field) {
    auto it = h.fields.find(field);
    return it == h.fields.end() ? nullptr : &it->second;
}

SampleType parse_type(const Header& h) {
    static const std::map<std::string, SampleType> spellings = {
        {"signed char", SampleType::Int8},      {"int8", SampleType::Int8},
        {"int8_t", SampleType::Int8},           {"uchar", SampleType::UInt8},
        {"unsigned char", SampleType::UInt8},   {"uint8", SampleType::UInt8},
        {"uint8_t", SampleType::UInt8},         {"short", SampleType::Int16},
        {"short int", SampleType::Int16},       {"signed short", SampleType::Int16},
        {"signed short int", SampleType::Int16}, {"int16", SampleType::Int16},
        {"int16_t", SampleType::Int16},         {"ushort", SampleType::UInt16},
        {"unsigned short", SampleType::UInt16}, {"unsigned short int", SampleType::UInt16},
        {"uint16", SampleType::UInt16},         {"uint16_t", SampleType::UInt16},
        {"int", SampleType::Int32},             {"signed int", SampleType::Int32},
        {"int32", SampleType::Int32},           {"int32_t", SampleType::Int32},
        {"uint", SampleType::UInt32},           {"unsigned int", SampleType::UInt32},
        {"uint32", SampleType::UInt32},         {"uint32_t", SampleType::UInt32},
        {"float", SampleType::Float32},         {"double", SampleType::Float64},
    };
    const std::string& t = required(h, "type", "float");
    auto it = spellings.find(t);
    if (it == spellings.end())
        fail(h, "type: expected int8, uint8, int16, uint16, int32, uint32, float or double, given '" + t + "'");
    return it->second;
}

std::array<double, 3> parse_three_numbers(const Header& h, const std::string& field, const std::string& value) {
    const auto w = words(value);
    std::array<double, 3> v{};
    if (w.size() != 3) fail(h, field + ": expected 3 numbers, given '" + value + "'");
    for (int a = 0; a < 3; ++a)
        if (!parse_number(w[a], v[a])) fail(h, field + ": expected 3 finite numbers, given '" + value + "'");
    return v;
}

// "(1,0,0) (0,1,0)" -> vectors; "none" is rejected, as every axis of a scalar volume is spatial.
std::vector<std::array<double, 3>> parse_vectors(const Header& h, const std::string& field, const std::string& value) {
    std::vector<std::array<double, 3>> out;
    std::size_t i = 0;
    const std::string expected = field + ": expected 3D vectors '(x,y,z)', given '" + value + "'";
    while ((i = value.find_first_not_of(" \t", i)) != std::string::npos) {
        if (value[i] != '(') fail(h, expected);
        const auto close = value.find(')', i);
        if (close == std::string::npos) fail(h, expected);
        std::string inner = value.substr(i + 1, close - i - 1);
        std::replace(inner.begin(), inner.end(), ',', ' ');
        const auto w = words(inner);
        std::array<double, 3> v{};
        if (w.size() != 3) fail(h, expected);
        for (int a = 0; a < 3; ++a)
            if (!parse_number(w[a], v[a])) fail(h, expected);
        out.push_back(v);
        i = close + 1;
    }
    return out;
}

std::string folder_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

bool has_dotdot(const std::string& path) {
    for (std::size_t b = 0; b <= path.size();) {
        const std::size_t e = std::min(path.find('/', b), path.size());
        if (path.compare(b, e - b, "..") == 0 && e - b == 2) return true;
        b = e + 1;
    }
    return false;
}

// A header names its own data: a file in its folder (or below), unless --allow-external-data.
// Whether a symbolic link leads outside is checked once the file is open (check_inside).
std::string parse_data_file(const Header& h, const std::string& value) {
    const auto w = words(value);
    // The multi-file forms ("LIST", "fmt min max step") split one volume over many files.
    if (w.empty() || w[0] == "LIST" || (w.size() >= 3 && value.find('%') != std::string::npos))
        fail(h, "data file: expected one file name (multi-file data is not supported), given '" + value + "'");
    const bool absolute = value[0] == '/';
    if ((absolute || has_dotdot(value)) && !options().allow_external_data)
        fail(h, "data file: expected a file in the header's folder, given '" + value + "' (" +
                    (absolute ? "an absolute path" : "a path through '..'") +
                    "; use --allow-external-data to read it)");
    if (absolute) return value;
    return folder_of(h.path) + "/" + value;
}

void check_inside(const Header& h, std::FILE* data, const std::string& data_path) {
    if (options().allow_external_data) return;
    const std::string folder = resolved_path(nullptr, folder_of(h.path));
    const std::string file = resolved_path(data, data_path);
    const std::string prefix = folder == "/" ? folder : folder + "/";
    if (folder.empty() || file.compare(0, prefix.size(), prefix) != 0)
        fail(h, "data file: expected a file in the header's folder, given '" + data_path + "', which resolves to '" +
                    file + "' (use --allow-external-data to read it)");
}

long long parse_skip(const Header& h, const std::string& field, long long min) {
    const std::string* v = optional_field(h, field);
    long long n = 0;
    if (v && (!parse_integer(*v, n) || n < min))
        fail(h, field + ": expected an integer >= " + std::to_string(min) + ", given '" + *v + "'");
    return n;
}

// An axis of an oblique frame: its unit direction is column `a` of the frame, its length the
// box's spacing (positive: nothing is flipped).
double oblique_axis(const std::array<double, 3>& d, int a, WorldFrame& f) {
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int r = 0; r < 3; ++r) f.matrix[r][a] = n > 0 ? d[r] / n : 0;
    return n;
}

void parse_geometry(const Header& h, Layout& l) {
    const std::string* spacings = optional_field(h, "spacings");
    const std::string* directions = optional_field(h, "space directions");
    if (spacings && directions) fail(h, "expected 'spacings' or 'space directions', given both");
    if (const std::string* sd = optional_field(h, "space dimension"); sd && *sd != "3")
        fail(h, "space dimension: expected 3, given '" + *sd + "'");
    if (spacings) l.spacing = parse_three_numbers(h, "spacings", *spacings);
    if (directions) {
        const auto d = parse_vectors(h, "space directions", *directions);
        if (d.size() != 3) fail(h, "space directions: expected 3 vectors, given '" + *directions + "'");
        // A named space is a scanner frame: a reversed axis goes into the frame as well, so the
        // samples keep the file's order and an export like this file has its very grid.
        const bool scanner = optional_field(h, "space") != nullptr;
        bool diagonal = true;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) diagonal = diagonal && (a == b || d[a][b] == 0) && (!scanner || d[a][a] >= 0);
        for (int a = 0; a < 3; ++a) l.spacing[a] = diagonal ? d[a][a] : oblique_axis(d[a], a, l.frame);
    }
    if (const std::string* sp = optional_field(h, "space")) l.frame.space = *sp;
    for (int a = 0; a < 3; ++a)
        if (l.spacing[a] == 0) fail(h, "expected a non-zero spacing on every axis, given 0 on axis " + std::to_string(a));
    if (const std::string* o = optional_field(h, "space origin")) {
        const auto v = parse_vectors(h, "space origin", *o);
        if (v.size() != 1) fail(h, "space origin: expected one vector '(x,y,z)', given '" + *o + "'");
        l.origin = v[0];
    }
    if (l.frame.is_identity()) return;
    // Oblique: the box is index times |direction| from 0; the origin goes to the frame.
    l.frame.offset = l.origin;
    l.origin = {0, 0, 0};
}

Layout parse_layout(const Header& h) {
    Layout l;
    l.type = parse_type(h);
    const std::string& dim = required(h, "dimension", "3");
    const auto lattice = h.keyvalues.find(nrrd_key("bccvol:lattice"));
    l.bcc = dim == "4" && lattice != h.keyvalues.end() && lattice->second == "bcc";
    if (dim != "3" && !l.bcc)
        fail(h, "dimension: expected 3 (a scalar 3D volume), or 4 with bccvol_lattice:=bcc (a BCC volume's cosets), given " +
                    dim);
    const std::size_t axes = l.bcc ? 4 : 3;
    const std::string& sizes = required(h, "sizes", "256 256 108");
    const auto w = words(sizes);
    long long n[4] = {0, 0, 0, 0};
    bool ok = w.size() == axes;
    for (std::size_t a = 0; ok && a < axes; ++a) ok = parse_integer(w[a], n[a]);
    if (!ok) fail(h, "sizes: expected " + std::to_string(axes) + " integers, given '" + sizes + "'");
    for (int a = 0; a < 3; ++a) {
        if (n[a] < 2 || n[a] > 1000000) fail(h, "sizes: expected 2..1000000 per axis, given '" + sizes + "'");
        l.sizes[a] = int(n[a]);
    }
    if (l.bcc && n[3] != 2) fail(h, "sizes: expected 2 cosets on the fourth axis of a BCC volume, given '" + sizes + "'");
    if (l.bcc) {
        if (optional_field(h, "spacings")) fail(h, "expected 'space directions' for a BCC volume, given 'spacings'");
        std::string d = required(h, "space directions", "(2,0,0) (0,2,0) (0,0,2) none");
        const auto none = d.rfind("none");
        if (none == std::string::npos || trim(d.substr(none + 4)) != "")
            fail(h, "space directions: expected 3 vectors and 'none' (the cosets' axis), given '" + d + "'");
        l.directions = parse_vectors(h, "space directions", d.substr(0, none));
        if (l.directions.size() != 3) fail(h, "space directions: expected 3 vectors and 'none', given '" + d + "'");
        if (const std::string* o = optional_field(h, "space origin")) {
            const auto v = parse_vectors(h, "space origin", *o);
            if (v.size() != 1) fail(h, "space origin: expected one vector '(x,y,z)', given '" + *o + "'");
            l.given_origin = v[0];
        }
        if (const std::string* sp = optional_field(h, "space")) l.frame.space = *sp;
    } else {
        parse_geometry(h, l);
    }
    // An axis of colour, vectors or a list is not space (issue 17: `kinds: RGB-color domain
    // domain`, a 2-D colour image, was read as a 3-D volume). Unknown kinds (`???`, `none`) pass;
    // a BCC volume's fourth axis, its cosets, is a list.
    if (const std::string* kinds = optional_field(h, "kinds")) {
        const auto k = words(*kinds);
        if (k.size() != axes) fail(h, "kinds: expected " + std::to_string(axes) + " axis kinds, given " + std::to_string(k.size()));
        for (int a = 0; a < 3; ++a)
            if (k[a] != "domain" && k[a] != "space" && k[a] != "???" && k[a] != "none")
                fail(h, "kinds: expected 3 spatial axes (domain or space), given '" + echo(k[a]) + "' on axis " +
                            std::to_string(a) + " (not a scalar 3D volume)");
        if (l.bcc && k[3] != "list" && k[3] != "???" && k[3] != "none")
            fail(h, "kinds: expected 'list' (the cosets) on axis 3 of a BCC volume, given '" + echo(k[3]) + "'");
    }

    const std::string& enc = required(h, "encoding", "raw");
    if (enc == "raw") l.encoding = Encoding::Raw;
    else if (enc == "gzip" || enc == "gz") l.encoding = Encoding::Gzip;
    else if (enc == "ascii" || enc == "txt" || enc == "text") l.encoding = Encoding::Ascii;
    else fail(h, "encoding: expected raw, gzip or ascii, given '" + enc + "'");

    const std::string* endian = optional_field(h, "endian");
    if (endian && *endian != "little" && *endian != "big")
        fail(h, "endian: expected little or big, given '" + *endian + "'");
    if (!endian && l.encoding != Encoding::Ascii && sample_size(l.type) > 1)
        fail(h, std::string("missing field 'endian' (expected little or big for ") + sample_type_name(l.type) +
                    " data)");
    l.big_endian = endian && *endian == "big";

    if (const std::string* df = optional_field(h, "data file")) l.data_path = parse_data_file(h, *df);
    else if (!h.has_inline_data)
        fail(h, "expected data after a blank line ending the header, or a 'data file' field; found neither");
    l.line_skip = parse_skip(h, "line skip", 0);
    l.byte_skip = parse_skip(h, "byte skip", -1);
    if (l.byte_skip < 0 && l.encoding != Encoding::Raw)
        fail(h, "byte skip: expected >= 0 with " + enc + " encoding, given -1 (only raw data can be found from the end)");
    return l;
}

void skip_lines(std::FILE* f, long long n, const std::string& data_name) {
    for (long long i = 0; i < n; ++i) {
        int c;
        while ((c = std::fgetc(f)) != EOF && c != '\n') {
        }
        if (c == EOF)
            throw Error(data_name + ": expected " + std::to_string(n) + " lines to skip ('line skip'), found " +
                        std::to_string(i));
    }
}

// deflate's largest expansion: 258 bytes out of one length/distance pair of 2 bits' worth.
constexpr std::uint64_t kGzipMaxRatio = 1032;

// Before anything is allocated: the samples the header declares must fit in the bytes the data
// file still holds (`avail`, from its size), in checked 64-bit arithmetic. Raw data need their
// exact bytes, gzip at least 1/1032 of them (deflate's bound), ascii 2 bytes a sample (a digit
// and a separator, the last one's optional).
void check_data_fits(const Layout& l, std::uint64_t count, std::uint64_t avail, const std::string& data_name) {
    const std::uint64_t ss = sample_size(l.type);
    std::uint64_t need = 0, skip = l.byte_skip < 0 ? 0 : std::uint64_t(l.byte_skip), total = 0;
    const bool overflow = __builtin_mul_overflow(count, ss, &need) || __builtin_add_overflow(need, skip, &total);
    const std::string expected = data_name + ": expected " + (overflow ? std::string("more than 2^64") : std::to_string(need)) +
                                 " bytes of " + sample_type_name(l.type) + " data";
    switch (l.encoding) {
        case Encoding::Raw:
            if (l.byte_skip > 0 && skip > avail)
                throw Error(data_name + ": expected " + std::to_string(skip) + " bytes to skip ('byte skip'), found " +
                            std::to_string(avail));
            if (overflow || need > avail - skip) throw Error(expected + ", found " + std::to_string(avail - skip));
            break;
        case Encoding::Gzip:
            if (overflow || total / kGzipMaxRatio > avail)
                throw Error(expected + (skip ? " after " + std::to_string(skip) + " skipped" : std::string()) +
                            ", found " + std::to_string(avail) + " bytes of gzip data (which hold at most " +
                            std::to_string(kGzipMaxRatio) + " times as many)");
            break;
        case Encoding::Ascii:
            if (2 * count - 1 > avail)  // count <= 10^18: no overflow
                throw Error(data_name + ": expected " + std::to_string(count) + " ascii samples, found " +
                            std::to_string(avail) + " bytes (at least 2 a sample)");
            break;
    }
}

void read_raw_data(std::FILE* f, const Layout& l, SampleDecoder& dec, std::uint64_t size, const std::string& data_name) {
    const std::uint64_t here = std::uint64_t(ftello(f));
    // check_data_fits made sure the bytes are there: -1, the data are the file's last bytes.
    const std::uint64_t start = l.byte_skip < 0 ? size - dec.bytes_needed() : here + std::uint64_t(l.byte_skip);
    if (fseeko(f, off_t(start), SEEK_SET) != 0) throw Error("cannot read '" + data_name + "': " + std::strerror(errno));
    decode_from_file(f, dec);
    if (!dec.done()) throw Error(dec.truncation_message(data_name));
}

// Byte skip with gzip applies to the decompressed stream (as in teem).
void read_gzip_data(std::FILE* f, const Layout& l, SampleDecoder& dec, const std::string& data_name) {
    std::uint64_t to_skip = std::uint64_t(l.byte_skip);
    if (!dec.done()) {
        const InflateResult r = inflate_gzip(f, [&](const unsigned char* p, std::size_t n) {
            const std::size_t skipped = std::size_t(std::min<std::uint64_t>(to_skip, n));
            to_skip -= skipped;
            dec.feed(p + skipped, n - skipped);
            return !dec.done();
        });
        if (r.end == InflateEnd::Corrupt)
            throw Error(data_name + ": expected gzip-compressed data, found corrupt data (zlib: " + r.message + ")");
        if (r.end == InflateEnd::Stuck)
            throw Error(data_name + ": expected gzip-compressed data, found data zlib cannot continue");
    }
    if (!dec.done()) throw Error(dec.truncation_message(data_name));
}

// `out` null: only counts (and checks) the samples, for the message of a file too short.
void read_ascii_data(std::FILE* f, std::uint64_t count, float* out, const std::string& data_name) {
    std::uint64_t found = 0;
    std::string token;
    auto flush = [&] {
        if (token.empty()) return;
        double v = 0;
        char* end = nullptr;
        v = std::strtod(token.c_str(), &end);  // nan and inf are legal ascii samples
        if (end != token.c_str() + token.size())
            throw Error(data_name + ": ascii data: expected a number, found '" + token.substr(0, 32) + "' (sample " +
                        std::to_string(found) + ")");
        if (out) out[found] = float(v);
        ++found;
        token.clear();
    };
    int c;
    while (found < count && (c = std::fgetc(f)) != EOF) {
        if (std::isspace(c) || c == ',') {
            flush();
        } else {
            token += char(c);
            // No number needs more: a long run is not a sample, and must not grow without bound.
            if (token.size() > 512)
                throw Error(data_name + ": ascii data: expected a number, found '" + token.substr(0, 32) +
                            "...' of more than 512 characters (sample " + std::to_string(found) + ")");
        }
    }
    if (found < count) flush();
    if (found < count)
        throw Error(data_name + ": expected " + std::to_string(count) + " ascii samples, found " + std::to_string(found));
}

// Negative directions are legal NRRD but a Box needs lo < hi: such an axis is described
// from its other end, and its samples are reversed once read (flip_axes).
std::array<bool, 3> make_directions_positive(Layout& l) {
    std::array<bool, 3> flip{false, false, false};
    for (int a = 0; a < 3; ++a) {
        if (l.spacing[a] > 0) continue;
        flip[a] = true;
        l.origin[a] += double(l.sizes[a] - 1) * l.spacing[a];
        l.spacing[a] = -l.spacing[a];
    }
    return flip;
}

void flip_axes(Volume& v, const std::array<bool, 3>& flip) {
    const auto n = v.spec.stored_dims();
    float* d = v.coset[0].data();
    for (int a = 0; a < 3; ++a) {
        if (!flip[a]) continue;
        const std::size_t stride = a == 0 ? 1 : a == 1 ? std::size_t(n[0]) : std::size_t(n[0]) * n[1];
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    const int idx[3] = {i, j, k};
                    if (idx[a] >= n[a] / 2) continue;
                    const std::size_t p = (std::size_t(k) * n[1] + j) * n[0] + i;
                    std::swap(d[p], d[p + std::size_t(n[a] - 1 - 2 * idx[a]) * stride]);
                }
    }
}

const std::string& bcc_key(const Header& h, const char* meta) {
    const auto it = h.keyvalues.find(nrrd_key(meta));
    if (it == h.keyvalues.end()) fail(h, std::string("expected the key ") + nrrd_key(meta) + ":= of a BCC volume, found none");
    return it->second;
}

// A BCC file's lattice, from its bccvol_size, _box and _pad keys (as a VDB file's metadata
// gives it), and its frame from bccvol_frame; the file's own sizes and geometry fields must be
// what they imply for coset 0, so that a reader that knows only NRRD places coset 0 right and
// an edited header is refused rather than misplaced.
LatticeSpec bcc_spec(const Header& h, Layout& l, std::map<std::string, std::string>& keys) {
    LatticeSpec s;
    long long pad = 0;
    const std::string& pad_text = bcc_key(h, "bccvol:pad");
    try {
        s = parse_lattice_size(LatticeKind::BCC, bcc_key(h, "bccvol:size"), Box::parse(bcc_key(h, "bccvol:box")), 0, false);
    } catch (const Error& e) {
        fail(h, std::string("unparsable BCC keys: ") + e.what());
    }
    if (!parse_integer(pad_text, pad) || pad < 0 || pad > 64)
        fail(h, nrrd_key("bccvol:pad") + ": expected 0..64, given '" + pad_text + "'");
    s.pad = int(pad);
    if (s.stored_dims() != l.sizes)
        fail(h, "sizes: expected " + std::to_string(s.stored_dims()[0]) + " " + std::to_string(s.stored_dims()[1]) + " " +
                    std::to_string(s.stored_dims()[2]) + " 2 for BCC " + s.size_string() + " pad " + pad_text +
                    ", given " + std::to_string(l.sizes[0]) + " " + std::to_string(l.sizes[1]) + " " +
                    std::to_string(l.sizes[2]) + " 2");
    const std::string space = l.frame.space;
    try {
        l.frame = take_frame_keys(keys);
    } catch (const Error& e) {
        fail(h, e.what());
    }
    if (space != l.frame.space)
        fail(h, "space: expected '" + l.frame.space + "' (" + nrrd_key("bccvol:frame_space") + "), given '" + space + "'");
    const IndexMap m = index_to_scanner(l.frame, s, 0);
    Vec3 o = m.origin;
    double scale = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            o[r] -= s.pad * m.matrix[r][c];
            scale = std::max(scale, std::fabs(m.matrix[r][c]));
        }
    // %.17g both ways: only an edit (or another writer's rounding) differs by more than this.
    const double tol = 1e-9 * scale;
    auto vec = [](double x, double y, double z) {
        char b[96];
        std::snprintf(b, sizeof b, "(%.9g,%.9g,%.9g)", x, y, z);
        return std::string(b);
    };
    for (int a = 0; a < 3; ++a)
        for (int r = 0; r < 3; ++r)
            if (std::fabs(l.directions[a][r] - m.matrix[r][a]) > tol)
                fail(h, "space directions: expected coset 0's index steps of the bccvol_* lattice and frame, " +
                            vec(m.matrix[0][a], m.matrix[1][a], m.matrix[2][a]) + " on axis " + std::to_string(a) +
                            ", given " + vec(l.directions[a][0], l.directions[a][1], l.directions[a][2]));
    if (l.given_origin) {
        const auto& g = *l.given_origin;
        double scale_o = 0;
        for (int r = 0; r < 3; ++r) scale_o = std::max(scale_o, std::fabs(o[r]));
        for (int r = 0; r < 3; ++r)
            if (std::fabs(g[r] - o[r]) > tol + 1e-12 * scale_o)
                fail(h, "space origin: expected coset 0's first stored sample of the bccvol_* lattice and frame, " +
                            vec(o[0], o[1], o[2]) + ", given " + vec(g[0], g[1], g[2]));
    }
    validate_spec(s);
    return s;
}

// The reader over an open header: `hsize` bytes from position 0. `in_memory`: the header came
// from bytes (the fuzzer's entry point), so a detached data file is refused after its checks.
Volume read_nrrd_from(std::FILE* hf, std::uint64_t hsize, const std::string& path, bool in_memory) {
    const Header h = read_header(hf, path);
    Layout l = parse_layout(h);

    InputFile data;
    std::FILE* f = hf;
    std::uint64_t size = hsize;
    std::string data_name = path;
    if (!l.data_path.empty()) {
        if (in_memory) fail(h, "data file: expected the data after the header (a header in memory has no folder)");
        data = open_input_file(l.data_path);
        check_inside(h, data.file.get(), l.data_path);
        f = data.file.get();
        size = data.size;
        data_name = l.data_path;
    }
    skip_lines(f, l.line_skip, data_name);
    const long long here = ftello(f);
    const std::uint64_t avail = here < 0 || std::uint64_t(here) > size ? 0 : size - std::uint64_t(here);
    std::map<std::string, std::string> keys;  // the bccvol:* pairs, as Volume::meta names them
    for (const auto& [key, value] : h.keyvalues)
        if (auto meta = meta_key(key)) keys[*meta] = value;
    LatticeSpec bcc;
    if (l.bcc) bcc = bcc_spec(h, l, keys);
    const std::uint64_t count =
        std::uint64_t(l.sizes[0]) * std::uint64_t(l.sizes[1]) * std::uint64_t(l.sizes[2]) * (l.bcc ? 2 : 1);
    // Too short for ascii samples: count what is there (no allocation; it cannot be enough), so
    // the message says how many were found, as it does for a file that runs out while reading.
    if (l.encoding == Encoding::Ascii && 2 * count - 1 > avail) read_ascii_data(f, count, nullptr, data_name);
    check_data_fits(l, count, avail, data_name);
    // Far more claimed than the gzip bytes suggest (issue 17): counted through before the
    // volume is allocated, so 100 bytes claiming 1000^3 samples never cost 4 GB.
    if (l.encoding == Encoding::Gzip) {
        const std::uint64_t bytes = count * sample_size(l.type), skip = l.byte_skip < 0 ? 0 : std::uint64_t(l.byte_skip);
        if (gzip_claim_suspect(bytes + skip, avail)) {
            const std::uint64_t found = gzip_length_upto(f, bytes + skip);
            if (found < bytes + skip)
                throw Error(data_name + ": expected " + std::to_string(bytes) + " bytes of " + sample_type_name(l.type) +
                            " data" + (skip ? " after " + std::to_string(skip) + " skipped" : std::string()) +
                            ", found " + std::to_string(found > skip ? found - skip : 0) + " in the gzip data");
        }
    }

    // Allocate only once the header is known good and the file can hold what it declares.
    const auto flip = l.bcc ? std::array<bool, 3>{false, false, false} : make_directions_positive(l);
    Volume v;
    std::vector<float> samples;
    if (l.bcc) {
        samples.resize(count);  // both cosets, split below
        v.spec = bcc;
    } else {
        v = make_cc_volume(l.sizes, l.spacing, l.origin, path);
    }
    float* out = l.bcc ? samples.data() : v.coset[0].data();
    if (l.encoding == Encoding::Ascii) {
        read_ascii_data(f, count, out, data_name);
    } else {
        SampleDecoder dec(l.type, l.big_endian, out, count);
        if (l.encoding == Encoding::Raw) read_raw_data(f, l, dec, size, data_name);
        else read_gzip_data(f, l, dec, data_name);
    }
    if (l.bcc) {
        v.coset[1].assign(samples.begin() + std::ptrdiff_t(count / 2), samples.end());
        samples.resize(count / 2);
        samples.shrink_to_fit();
        v.coset[0] = std::move(samples);
    }
    flip_axes(v, flip);
    // A volume's own lattice, size, pad and box are never metadata (docs/DESIGN.md §files): keys
    // claiming them are the file's forgery and dropped (issue 17), and a BCC file's were read.
    for (const auto& [key, value] : keys)
        if (key != "bccvol:lattice" && key != "bccvol:size" && key != "bccvol:pad" && key != "bccvol:box")
            v.meta[key] = value;
    check_metadata_size(v.meta, path, 1);
    v.frame = l.frame;
    try {
        take_code_keys(v.meta, v.frame);
        v.holds = take_holds_keys(v.meta);
    } catch (const Error& e) {
        fail(h, e.what());
    }
    v.stored.type = sample_type_name(l.type);
    v.meta["bccvol:source"] = "nrrd:" + path;
    return v;
}

}  // namespace

Volume read_nrrd(const std::string& path) {
    InputFile in = open_input_file(path);
    return read_nrrd_from(in.file.get(), in.size, path, false);
}

Volume read_nrrd_bytes(const void* data, std::size_t size, const std::string& name) {
    if (size == 0) throw Error(name + ": expected the NRRD magic 'NRRD000N' on the first line, found ''");
    FilePtr f(fmemopen(const_cast<void*>(data), size, "rb"), &std::fclose);
    if (!f) throw Error("cannot read '" + name + "' from memory: " + std::strerror(errno));
    return read_nrrd_from(f.get(), size, name, true);
}

namespace {

// The header's geometry: each stored axis's step and the position of stored sample 0 in the
// frame's space (named by a `space` line when it has one), oblique or not; of coset 0 for BCC,
// whose fourth axis (the cosets) has no direction.
std::string geometry_lines(const Volume& v) {
    const IndexMap m = index_to_scanner(v.frame, v.spec, 0);
    const int p = v.spec.pad;
    Vec3 o = m.origin;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) o[r] -= p * m.matrix[r][c];
    char buf[512];
    std::string s = v.frame.space.empty() ? "space dimension: 3\n" : "space: " + v.frame.space + "\n";
    s += "space directions:";
    for (int c = 0; c < 3; ++c) {
        std::snprintf(buf, sizeof buf, " (%.17g,%.17g,%.17g)", m.matrix[0][c], m.matrix[1][c], m.matrix[2][c]);
        s += buf;
    }
    if (v.spec.kind == LatticeKind::BCC) s += " none";
    std::snprintf(buf, sizeof buf, "\nspace origin: (%.17g,%.17g,%.17g)\n", o[0], o[1], o[2]);
    return s + buf;
}

const char* nrrd_type(const WriteOptions& o) {
    if (o.type == "uint8") return "uchar";
    if (o.type == "int16") return "short";
    if (o.type == "uint16") return "ushort";
    return "float";
}

}  // namespace

std::uint64_t write_nrrd(const Volume& v, const std::string& path, const WriteOptions& o) {
    const bool bcc = v.spec.kind == LatticeKind::BCC;
    validate_spec(v.spec);
    check_metadata_size(v.meta, "cannot write '" + path + "'");  // what the readers would refuse
    WriteOptions enc = o;
    enc.slope = enc.inter = 0;  // NRRD has no scaling: integer samples are the values
    std::uint64_t clamped = 0;
    std::vector<unsigned char> data = encode_samples(v.coset[0], enc, clamped);
    if (bcc) {  // coset 1 after coset 0: one gzip stream of both (docs/formats.md)
        const std::vector<unsigned char> second = encode_samples(v.coset[1], enc, clamped);
        data.insert(data.end(), second.begin(), second.end());
    }
    AtomicFile out(path);
    FilePtr f(std::fopen(out.path().c_str(), "wb"), &std::fclose);
    if (!f) throw Error("cannot write '" + path + "': " + std::strerror(errno));

    const auto d = v.spec.stored_dims();
    char buf[512];
    std::string head = std::string("NRRD0005\n# written by bccvol\ntype: ") + nrrd_type(enc) + "\ndimension: " +
                       (bcc ? "4" : "3") + "\n";
    std::snprintf(buf, sizeof buf, "sizes: %d %d %d%s\n", d[0], d[1], d[2], bcc ? " 2" : "");
    head += buf;
    if (bcc) head += "kinds: space space space list\n";
    head += geometry_lines(v);
    head += std::string("encoding: ") + (o.compress ? "gzip" : "raw") + "\nendian: little\n";
    std::map<std::string, std::string> keys = v.meta;
    if (bcc) {  // the lattice, as a VDB file's metadata gives it, and the whole frame
        for (const char* k : {"bccvol:lattice", "bccvol:size", "bccvol:box", "bccvol:pad"}) keys.erase(k);
        keys["bccvol:lattice"] = "bcc";
        keys["bccvol:size"] = v.spec.size_string();
        keys["bccvol:box"] = v.spec.box.to_string();
        keys["bccvol:pad"] = std::to_string(v.spec.pad);
        put_frame_keys(v.frame, keys);
    } else {
        put_code_keys(v.frame, keys);
    }
    put_holds_keys(v.holds, keys);
    for (const auto& [key, value] : keys) head += escape(nrrd_key(key)) + ":=" + escape(value) + "\n";
    head += "\n";

    bool ok = std::fwrite(head.data(), 1, head.size(), f.get()) == head.size();
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "encode_samples writes the host's byte order");
    if (!o.compress) ok = ok && std::fwrite(data.data(), 1, data.size(), f.get()) == data.size();
    ok = (std::fclose(f.release()) == 0) && ok;
    if (ok && o.compress) {  // one gzip member after the header, as teem writes it
        gzFile g = gzopen(out.path().c_str(), "ab6");
        ok = g != nullptr;
        for (std::size_t at = 0; ok && at < data.size();) {
            const unsigned n = unsigned(std::min<std::size_t>(data.size() - at, std::size_t(1) << 30));
            ok = gzwrite(g, data.data() + at, n) == int(n);
            at += n;
        }
        ok = g && gzclose(g) == Z_OK && ok;
    }
    if (!ok) throw Error("cannot write '" + path + "': " + std::strerror(errno ? errno : EIO));
    out.commit();
    return clamped;
}

}  // namespace bcc
