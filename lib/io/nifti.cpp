#include <bccvol/io/nifti.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/raw.h>
#include <bccvol/util/error.h>

#include <nifti2_io.h>
#include <zlib.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

namespace bcc {

namespace {

// nifticlib prints its own diagnostics on stderr (debug level 1 is its default); bccvol says
// what is wrong itself, in one line. Upper-case names (.NII) are accepted because the format
// table matches names case-insensitively. nifticlib keeps these in a global: set them once.
void configure_nifticlib() {
    static const bool done = [] {
        nifti_set_debug_level(0);
        nifti_set_allow_upper_fext(1);
        return true;
    }();
    (void)done;
}

// The datatypes that are real scalars. Integers are converted exactly up to 2^24 in
// magnitude (every int8/uint8/int16/uint16 value); beyond that, as every value bccvol holds,
// they are rounded to float32's 24 significant bits, as the NRRD and raw readers do.
struct NiftiType {
    int code;
    const char* name;
    int bytes;
};
constexpr NiftiType kTypes[] = {
    {DT_INT8, "int8", 1},     {DT_UINT8, "uint8", 1},     {DT_INT16, "int16", 2},     {DT_UINT16, "uint16", 2},
    {DT_INT32, "int32", 4},   {DT_UINT32, "uint32", 4},   {DT_INT64, "int64", 8},     {DT_UINT64, "uint64", 8},
    {DT_FLOAT32, "float32", 4}, {DT_FLOAT64, "float64", 8},
};
constexpr const char* kTypeList = "int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32 or float64";

// The header as stored, from either version. nifticlib's nifti_image is no place to check it:
// it quietly replaces a zero or NaN pixdim by 1, a vox_offset inside the header (or NaN) by the
// header size, and a non-finite scl_slope or scl_inter by 0.
struct Header {
    int version = 0;  // 1 or 2
    int header_bytes = 0;
    std::string magic;     // up to the first NUL
    bool magic_tail_ok = true;  // NIfTI-2: the "\r\n\032\n" after "n+2\0" (catches text-mode transfers)
    std::int64_t dim[8] = {};
    double pixdim[8] = {};
    int datatype = 0;
    double vox_offset = 0;
    double slope = 0, inter = 0;
};

template <class H>
Header fields(const H& h, int version, std::size_t magic_size) {
    Header f;
    f.version = version;
    f.header_bytes = h.sizeof_hdr;
    f.magic.assign(h.magic, strnlen(h.magic, magic_size));
    for (int i = 0; i < 8; ++i) {
        f.dim[i] = h.dim[i];
        f.pixdim[i] = h.pixdim[i];
    }
    f.datatype = h.datatype;
    f.vox_offset = double(h.vox_offset);
    f.slope = h.scl_slope;
    f.inter = h.scl_inter;
    return f;
}

std::string printable(const std::string& s) {
    std::string out;
    for (unsigned char c : s) out += std::isprint(c) ? char(c) : '?';
    return out;
}

std::string number(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

bool ends_with_nocase(const std::string& s, const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    if (s.size() < n) return false;
    for (std::size_t i = 0; i < n; ++i)
        if (std::tolower((unsigned char)s[s.size() - n + i]) != suffix[i]) return false;
    return true;
}

// The first bytes of the file as zlib's gzread gives them: decompressed when the file is gzip,
// as they are otherwise.
std::string leading_bytes(const std::string& path, std::size_t n) {
    std::string buf(n, '\0');
    InputFile in;
    try {
        in = open_input_file(path);
    } catch (const Error&) {
        return "";
    }
    const int fd = ::dup(::fileno(in.file.get()));
    gzFile g = fd < 0 ? nullptr : gzdopen(fd, "rb");
    if (!g) {
        if (fd >= 0) ::close(fd);
        return "";
    }
    const int got = gzread(g, &buf[0], unsigned(n));
    gzclose(g);
    buf.resize(got < 0 ? 0 : std::size_t(got));
    return buf;
}

bool starts_gzip(const std::string& path) {
    unsigned char b[2] = {0, 0};
    InputFile in = open_input_file(path);
    return std::fread(b, 1, 2, in.file.get()) == 2 && b[0] == 0x1f && b[1] == 0x8b;
}

std::uint64_t file_size(const std::string& path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

// Reads and identifies the header through nifticlib; anything but a single-file NIfTI-1 or
// NIfTI-2 header is refused here, with what was found.
Header read_header(const std::string& path) {
    // The length first: nifticlib prints its own line, whatever the debug level, for a
    // NIfTI-2 header cut short ("** ERROR (nifti_read_header): short NIFTI-2 header read").
    const std::string head = leading_bytes(path, 540);
    const char* found = starts_gzip(path) ? " bytes after decompression (a truncated or corrupt gzip file?)" : " bytes";
    if (head.size() < 348)
        fail(path, "expected a NIfTI header of 348 (NIfTI-1) or 540 (NIfTI-2) bytes, found " + std::to_string(head.size()) +
                       found);
    if (head.size() < 540 && nifti_header_version(head.data(), head.size()) == 2)
        fail(path, "expected a NIfTI-2 header of 540 bytes (sizeof_hdr 540), found " + std::to_string(head.size()) + found);
    int version = -1;
    std::unique_ptr<void, void (*)(void*)> raw(nifti_read_header(path.c_str(), &version, 0), &std::free);
    if (!raw) fail(path, "expected a NIfTI-1 or NIfTI-2 header (sizeof_hdr 348 or 540, either byte order), found neither");
    // nifti_read_header leaves a big-endian header as it is; the per-version readers swap it.
    Header h;
    int swapped = 0;
    if (version == 2) {
        std::unique_ptr<nifti_2_header, void (*)(void*)> n2(nifti_read_n2_hdr(path.c_str(), &swapped, 0), &std::free);
        if (!n2) fail(path, "expected a NIfTI-2 header of 540 bytes, found a shorter file");
        h = fields(*n2, 2, 8);
        h.magic_tail_ok = std::memcmp(n2->magic + 4, "\r\n\032\n", 4) == 0;
    } else if (version == 0 || version == 1) {
        std::unique_ptr<nifti_1_header, void (*)(void*)> n1(nifti_read_n1_hdr(path.c_str(), &swapped, 0), &std::free);
        if (!n1) fail(path, "expected a NIfTI-1 header of 348 bytes, found a shorter file");
        h = fields(*n1, 1, 4);
    } else {
        fail(path, "expected a NIfTI-1 or NIfTI-2 header (sizeof_hdr 348 or 540, either byte order), found neither");
    }
    const std::string single = h.version == 1 ? "n+1" : "n+2", pair = h.version == 1 ? "ni1" : "ni2";
    const std::string where = h.version == 1 ? "byte 344" : "byte 4";
    if (h.magic == pair)
        fail(path, "expected a single-file NIfTI-" + std::to_string(h.version) + " (magic '" + single + "'), found '" +
                       pair + "' (a .hdr/.img pair, which bccvol does not read)");
    if (h.magic != single)
        fail(path, "expected the NIfTI-" + std::to_string(h.version) + " magic '" + single + "' at " + where +
                       ", found '" + printable(h.magic) + "'" + (h.version == 1 ? " (an ANALYZE 7.5 header?)" : ""));
    if (!h.magic_tail_ok)
        fail(path, "expected the NIfTI-2 magic 'n+2\\0\\r\\n\\032\\n', found its last 4 bytes changed (a text-mode "
                   "transfer?)");
    return h;
}

const NiftiType& check_type(const std::string& path, int code) {
    for (const NiftiType& t : kTypes)
        if (t.code == code) return t;
    fail(path, std::string("datatype: expected a real scalar type (") + kTypeList + "), given " +
                   nifti_datatype_string(code) + " (code " + std::to_string(code) + ")");
}

struct Geometry {
    std::array<int, 3> n{0, 0, 0};
    std::array<double, 3> spacing{0, 0, 0};  // as stored: negative flips the axis
};

Geometry check_geometry(const std::string& path, const Header& h) {
    const std::int64_t nd = h.dim[0];
    if (nd < 1 || nd > 7) fail(path, "dim[0]: expected 3..7 dimensions, given " + std::to_string(nd));
    std::string dims;
    for (int a = 1; a <= nd; ++a) dims += (a > 1 ? "x" : "") + std::to_string(h.dim[a]);
    if (nd < 3) fail(path, "expected a 3-D volume, given " + std::to_string(nd) + "-D data (dim " + dims + ")");
    Geometry g;
    for (int a = 0; a < 3; ++a) {
        const std::int64_t n = h.dim[a + 1];
        if (n < 2 || n > 1000000)
            fail(path, "dim: expected 2..1000000 samples on each spatial axis, given " + dims);
        g.n[a] = int(n);
    }
    if (nd >= 4 && h.dim[4] != 1)
        fail(path, "expected one volume (nt = dim[4] = 1), given nt = " + std::to_string(h.dim[4]) + " (dim " + dims +
                       "; extract one volume first)");
    for (int a = 5; a <= nd; ++a)
        if (h.dim[a] != 1)
            fail(path, "expected scalar samples (dim[5..7] = 1), given dim[" + std::to_string(a) +
                           "] = " + std::to_string(h.dim[a]) + " (dim " + dims + ")");
    for (int a = 0; a < 3; ++a) {
        const double s = h.pixdim[a + 1];
        if (!std::isfinite(s) || s == 0)
            fail(path, "pixdim: expected a finite, non-zero spacing on every axis, given " + number(h.pixdim[1]) + " " +
                           number(h.pixdim[2]) + " " + number(h.pixdim[3]));
        g.spacing[a] = s;
    }
    return g;
}

// The standard: scl_slope 0 means no scaling. A non-finite slope is read as none too (nibabel
// writes NaN for "unset"); a finite slope with a non-finite intercept is refused rather than
// guessed (nifticlib would take it as 0).
bool check_scaling(const std::string& path, const Header& h) {
    const bool scaled = std::isfinite(h.slope) && h.slope != 0;
    if (scaled && !std::isfinite(h.inter))
        fail(path, "scl_inter: expected a finite intercept with scl_slope " + number(h.slope) + ", given " +
                       number(h.inter));
    return scaled;
}

// Checked before anything is allocated: the data the header claims must fit in the file
// (in a gzip file, in what deflate can expand its bytes to: at most 1032:1).
std::uint64_t check_size(const std::string& path, const Header& h, const Geometry& g, const NiftiType& t, bool gz) {
    const double off = h.vox_offset;
    if (!std::isfinite(off) || off != std::floor(off) || off < h.header_bytes || off > 9.0e18)
        fail(path, "vox_offset: expected a whole byte offset >= " + std::to_string(h.header_bytes) +
                       " (after the header), given " + number(off));
    const std::uint64_t offset = std::uint64_t(off);
    std::uint64_t count = 1, bytes = 0, need = 0;
    bool overflow = false;
    for (int n : g.n) overflow |= __builtin_mul_overflow(count, std::uint64_t(n), &count);
    overflow |= __builtin_mul_overflow(count, std::uint64_t(t.bytes), &bytes);
    overflow |= __builtin_add_overflow(bytes, offset, &need);
    const std::uint64_t size = file_size(path);
    const std::string claim = std::to_string(g.n[0]) + "x" + std::to_string(g.n[1]) + "x" + std::to_string(g.n[2]) +
                              " " + t.name;
    if (!gz && (overflow || need > size))
        fail(path, "expected " + std::to_string(bytes) + " bytes of " + t.name + " data (" + claim +
                       ") after vox_offset " + std::to_string(offset) + ", found " +
                       std::to_string(size > offset ? size - offset : 0));
    std::uint64_t most = 0;
    if (gz && (overflow || __builtin_mul_overflow(size, std::uint64_t(1032), &most) || need > most))
        fail(path, "expected at most " + std::to_string(most) + " bytes from a " + std::to_string(size) +
                       "-byte gzip file (deflate expands at most 1032:1), given a header claiming " +
                       std::to_string(need) + " (" + claim + ")");
    return offset;
}

std::uint64_t check_bytes(const Geometry& g, const NiftiType& t) {
    return std::uint64_t(g.n[0]) * std::uint64_t(g.n[1]) * std::uint64_t(g.n[2]) * std::uint64_t(t.bytes);
}

std::string xform_name(int code) {
    std::string s = nifti_xform_string(code);
    for (char& c : s) c = c == ' ' ? '_' : char(std::tolower((unsigned char)c));
    return s;
}

// "scanner_anat 0.5 0 0 -10 0 2 0 -20 0 0 1.5 0": the code's name, then the 3x4 matrix row by
// row, world = row . (i,j,k,1). NIfTI-1 stores floats (9 digits round-trip them), NIfTI-2 doubles.
std::string xform_text(int code, const nifti_dmat44& m, int version) {
    std::string s = xform_name(code);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
            char buf[40];
            std::snprintf(buf, sizeof buf, version == 1 ? " %.9g" : " %.17g", m.m[r][c]);
            s += buf;
        }
    return s;
}

// Oblique or permuted: an off-diagonal term of the 3x3 part that is not negligible next to
// its column (a flipped axis, a negative diagonal term, is not oblique).
bool oblique(const nifti_dmat44& m) {
    for (int c = 0; c < 3; ++c) {
        const double norm = std::sqrt(m.m[0][c] * m.m[0][c] + m.m[1][c] * m.m[1][c] + m.m[2][c] * m.m[2][c]);
        for (int r = 0; r < 3; ++r)
            if (r != c && std::fabs(m.m[r][c]) > 1e-6 * norm) return true;
    }
    return false;
}

void record_transforms(Volume& v, const nifti_image& nim, int version, const std::string& path,
                       const Geometry& g, bool warn) {
    std::vector<std::string> skewed;
    if (nim.qform_code > 0) {
        v.meta["bccvol:nifti_qform"] = xform_text(nim.qform_code, nim.qto_xyz, version);
        if (oblique(nim.qto_xyz)) skewed.push_back("qform");
    }
    if (nim.sform_code > 0) {
        v.meta["bccvol:nifti_sform"] = xform_text(nim.sform_code, nim.sto_xyz, version);
        if (oblique(nim.sto_xyz)) skewed.push_back("sform");
    }
    // An oblique transform is no longer dropped: it becomes the volume's world frame
    // (nifti_frame), so there is nothing to warn about.
    (void)path, (void)g, (void)warn, (void)skewed;
}

// Where file sample 0, 1, 2, ... (x fastest) goes in the volume: axes with a negative pixdim
// reversed, so that the world position of every sample is the one the file gives it.
class Placement {
public:
    Placement(const Geometry& g, float* data) : n_(g.n), data_(data) {
        for (int a = 0; a < 3; ++a) flip_[a] = g.spacing[a] < 0;
    }
    void put(float x) {
        const std::size_t i = flip_[0] ? n_[0] - 1 - i_ : i_;
        const std::size_t j = flip_[1] ? n_[1] - 1 - j_ : j_;
        const std::size_t k = flip_[2] ? n_[2] - 1 - k_ : k_;
        data_[(k * n_[1] + j) * n_[0] + i] = x;
        if (++i_ < std::size_t(n_[0])) return;
        i_ = 0;
        if (++j_ < std::size_t(n_[1])) return;
        j_ = 0;
        ++k_;
    }

private:
    std::array<int, 3> n_;
    std::array<bool, 3> flip_{};
    float* data_;
    std::size_t i_ = 0, j_ = 0, k_ = 0;
};

template <class T>
void convert(const unsigned char* p, std::size_t n, bool scaled, double slope, double inter, Placement& out) {
    for (std::size_t s = 0; s < n; ++s) {
        T x;
        std::memcpy(&x, p + s * sizeof(T), sizeof(T));
        out.put(scaled ? float(slope * double(x) + inter) : float(x));
    }
}

void convert(int code, const unsigned char* p, std::size_t n, bool scaled, double slope, double inter,
             Placement& out) {
    switch (code) {
        case DT_INT8: convert<std::int8_t>(p, n, scaled, slope, inter, out); break;
        case DT_UINT8: convert<std::uint8_t>(p, n, scaled, slope, inter, out); break;
        case DT_INT16: convert<std::int16_t>(p, n, scaled, slope, inter, out); break;
        case DT_UINT16: convert<std::uint16_t>(p, n, scaled, slope, inter, out); break;
        case DT_INT32: convert<std::int32_t>(p, n, scaled, slope, inter, out); break;
        case DT_UINT32: convert<std::uint32_t>(p, n, scaled, slope, inter, out); break;
        case DT_INT64: convert<std::int64_t>(p, n, scaled, slope, inter, out); break;
        case DT_UINT64: convert<std::uint64_t>(p, n, scaled, slope, inter, out); break;
        case DT_FLOAT32: convert<float>(p, n, scaled, slope, inter, out); break;
        case DT_FLOAT64: convert<double>(p, n, scaled, slope, inter, out); break;
    }
}

// The samples, through nifticlib's file layer (znzlib) but not its nifti_image_load: that one
// sets every NaN and Inf of float data to 0 without a word, and allocates the whole image in
// the file's type on top of bccvol's float copy. Here they stream, 1 MiB at a time.
void read_samples(const std::string& path, const nifti_image& nim, const NiftiType& t, const Header& h,
                  bool scaled, const Geometry& g, Volume& v) {
    znzFile f = znzopen(nim.iname, "rb", nifti_is_gzfile(nim.iname));
    if (znz_isnull(f)) throw Error("cannot read '" + path + "': " + std::strerror(errno));
    std::unique_ptr<znzFile, void (*)(znzFile*)> guard(&f, [](znzFile* p) { Xznzclose(p); });
    const std::uint64_t want = v.coset[0].size() * std::uint64_t(t.bytes);
    std::uint64_t got = 0;
    if (znzseek(f, znz_off_t(nim.iname_offset), SEEK_SET) < 0)
        throw Error(path + ": expected " + std::to_string(want) + " bytes of " + t.name + " data after vox_offset " +
                    std::to_string(nim.iname_offset) + ", found 0");
    const bool swap = t.bytes > 1 && nim.byteorder != nifti_short_order();
    Placement out(g, v.coset[0].data());
    std::vector<unsigned char> buf(std::size_t(1) << 20);  // a whole number of samples of every type
    while (got < want) {
        const std::size_t ask = std::size_t(std::min<std::uint64_t>(buf.size(), want - got));
        const std::size_t n = znzread(buf.data(), 1, ask, f);
        // znzread hands on gzread's -1 (a damaged gzip stream: bad CRC, bad deflate data)
        // as (size_t)-1; anything above what was asked is that error, never a byte count.
        if (n > ask)
            throw Error(path + ": damaged gzip data after " + std::to_string(got) + " of the " +
                        std::to_string(want) + " bytes of " + t.name + " data (expected a complete gzip stream)");
        const std::size_t whole = n / std::size_t(t.bytes);
        if (swap) nifti_swap_Nbytes(std::int64_t(whole), t.bytes, buf.data());
        convert(t.code, buf.data(), whole, scaled, h.slope, h.inter, out);
        got += n;
        if (n < ask) break;
    }
    if (got < want)
        throw Error(path + ": expected " + std::to_string(want) + " bytes of " + t.name + " data after vox_offset " +
                    std::to_string(nim.iname_offset) + ", found " + std::to_string(got));
}

// The box is file index times the signed pixdim (the flips above), so the sform (else the
// qform) is that box scaled back to indices, then the file's matrix. Neither: pixdim only,
// the box is the world already.
WorldFrame nifti_frame(const nifti_image& nim, const Geometry& g) {
    WorldFrame f;
    f.sform_code = nim.sform_code;
    f.qform_code = nim.qform_code;
    if (nim.sform_code <= 0 && nim.qform_code <= 0) return f;
    const nifti_dmat44& m = nim.sform_code > 0 ? nim.sto_xyz : nim.qto_xyz;
    f.space = "right-anterior-superior";
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) f.matrix[r][c] = m.m[r][c] / g.spacing[c];
        f.offset[r] = m.m[r][3];
    }
    return f;
}

int nifti_datatype(const std::string& type) {
    if (type == "uint8") return DT_UINT8;
    if (type == "int16") return DT_INT16;
    if (type == "uint16") return DT_UINT16;
    return DT_FLOAT32;
}

}  // namespace

std::uint64_t write_nifti(const Volume& v, const std::string& path, const WriteOptions& o) {
    if (v.spec.kind != LatticeKind::CC)
        throw Error(path + ": NIfTI output expected a cc volume, given " + std::string(to_string(v.spec.kind)) +
                    " (bccvol resample IN --like SCAN -o " + path + " makes one)");
    // NIfTI has no place for what the values are: coefficients written there would come back
    // as samples and be reconstructed, or prefiltered again, as if they were the scan.
    if (!v.holds.is_samples())
        throw Error(path + ": NIfTI output expected samples, given " + v.holds.name() +
                    " coefficients (keep them as .vdb or .nrrd, or make samples: bccvol resample IN --like SCAN -o " +
                    path + ")");
    configure_nifticlib();
    const auto d = v.spec.stored_dims();
    const std::int64_t dims[8] = {3, d[0], d[1], d[2], 1, 1, 1, 1};
    const int dtype = nifti_datatype(o.is_float() ? "float32" : o.type);
    std::unique_ptr<nifti_1_header, void (*)(void*)> h(nifti_make_new_n1_header(dims, dtype), &std::free);
    if (!h) throw Error("cannot write '" + path + "': nifticlib could not make a header");

    // Stored sample (0,0,0) is at index -pad; NIfTI is RAS whatever space the frame names.
    const WorldFrame ras = v.frame.to_ras();
    const IndexMap im = index_to_scanner(ras, v.spec, 0);
    const int p = v.spec.pad;
    nifti_dmat44 m{};
    for (int r = 0; r < 3; ++r) {
        double o0 = im.origin[r];
        for (int c = 0; c < 3; ++c) {
            m.m[r][c] = im.matrix[r][c];
            o0 -= p * im.matrix[r][c];
        }
        m.m[r][3] = o0;
    }
    m.m[3][3] = 1;
    double qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
    nifti_dmat44_to_quatern(m, &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
    // A frame from anything but NIfTI has no codes: it is the scanner's own space.
    int scode = v.frame.sform_code, qcode = v.frame.qform_code;
    if (scode <= 0 && qcode <= 0) scode = qcode = NIFTI_XFORM_SCANNER_ANAT;
    h->pixdim[0] = float(qfac);
    h->pixdim[1] = float(dx);
    h->pixdim[2] = float(dy);
    h->pixdim[3] = float(dz);
    h->qform_code = short(std::max(qcode, 0));
    h->sform_code = short(std::max(scode, 0));
    h->quatern_b = float(qb);
    h->quatern_c = float(qc);
    h->quatern_d = float(qd);
    h->qoffset_x = float(qx);
    h->qoffset_y = float(qy);
    h->qoffset_z = float(qz);
    for (int c = 0; c < 4; ++c) {
        h->srow_x[c] = float(m.m[0][c]);
        h->srow_y[c] = float(m.m[1][c]);
        h->srow_z[c] = float(m.m[2][c]);
    }
    h->xyzt_units = NIFTI_UNITS_MM;
    WriteOptions enc = o;
    if (o.is_float()) enc.slope = enc.inter = 0;
    h->scl_slope = float(enc.slope);
    h->scl_inter = float(enc.slope != 0 ? enc.inter : 0);
    std::snprintf(h->descrip, sizeof h->descrip, "bccvol");
    h->vox_offset = 352;

    std::uint64_t clamped = 0;
    const std::vector<unsigned char> data = encode_samples(v.coset[0], enc, clamped);
    AtomicFile out(path);
    // gzip by name, as nifticlib and every other NIfTI reader decide it.
    gzFile f = gzopen(out.path().c_str(), ends_with_nocase(path, ".gz") ? "wb6" : "wbT");
    if (!f) throw Error("cannot write '" + path + "': " + std::strerror(errno));
    const char extender[4] = {0, 0, 0, 0};
    bool ok = gzwrite(f, h.get(), sizeof(nifti_1_header)) == int(sizeof(nifti_1_header)) &&
              gzwrite(f, extender, 4) == 4;
    for (std::size_t at = 0; ok && at < data.size();) {
        const unsigned n = unsigned(std::min<std::size_t>(data.size() - at, std::size_t(1) << 30));
        ok = gzwrite(f, data.data() + at, n) == int(n);
        at += n;
    }
    ok = gzclose(f) == Z_OK && ok;
    if (!ok) throw Error("cannot write '" + path + "': " + std::strerror(errno ? errno : EIO));
    out.commit();
    return clamped;
}

bool looks_like_nifti(const std::string& path) {
    configure_nifticlib();
    const std::string head = leading_bytes(path, 540);
    return head.size() >= 348 && nifti_header_version(head.data(), head.size()) >= 1;
}

Volume read_nifti(const std::string& path, bool warn) {
    configure_nifticlib();
    check_input_file(path);
    if (!ends_with_nocase(path, ".nii") && !ends_with_nocase(path, ".nii.gz"))
        fail(path, "expected a name ending in .nii or .nii.gz for NIfTI data (nifticlib opens no other names; "
                   "rename the file)");
    const bool gz = nifti_is_gzfile(path.c_str());
    if (!gz && starts_gzip(path))
        fail(path, "expected uncompressed NIfTI under a .nii name, found gzip data (rename it to .nii.gz)");

    const Header h = read_header(path);
    const NiftiType& t = check_type(path, h.datatype);
    const Geometry g = check_geometry(path, h);
    const bool scaled = check_scaling(path, h);
    const std::uint64_t offset = check_size(path, h, g, t, gz);

    // A gzip file whose header claims far more than its bytes suggest is counted through first
    // (issue 17): the volume is allocated only once the data are known to be there.
    if (gz && gzip_claim_suspect(offset + check_bytes(g, t), file_size(path))) {
        const std::uint64_t need = offset + check_bytes(g, t);
        InputFile in = open_input_file(path);
        const std::uint64_t found = gzip_length_upto(in.file.get(), need);
        if (found < need)
            fail(path, "expected " + std::to_string(check_bytes(g, t)) + " bytes of " + t.name +
                           " data after vox_offset " + std::to_string(offset) + ", found " +
                           std::to_string(found > offset ? found - offset : 0) + " in the gzip stream");
    }
    // The image description from the header alone: nifti_image_read would also read the
    // extensions (bccvol uses none), up to vox_offset, 1 GiB of them past --max-memory.
    int version = -1;
    std::unique_ptr<void, void (*)(void*)> raw(nifti_read_header(path.c_str(), &version, 0), &std::free);
    if (!raw) fail(path, "nifticlib refused the header on a second read (was the file changed?)");
    std::unique_ptr<nifti_image, void (*)(nifti_image*)> nim(
        version == 2 ? nifti_convert_n2hdr2nim(*static_cast<nifti_2_header*>(raw.get()), path.c_str())
                     : nifti_convert_n1hdr2nim(*static_cast<nifti_1_header*>(raw.get()), path.c_str()),
        &nifti_image_free);
    if (!nim) fail(path, "nifticlib refused the header (its dims, datatype or sizes are inconsistent)");
    if (!nim->iname) nim->iname = nifti_strdup(path.c_str());
    if (std::uint64_t(nim->iname_offset) != offset || nim->nbyper != t.bytes)
        fail(path, "nifticlib reads data at byte " + std::to_string(nim->iname_offset) + " as " +
                       std::to_string(nim->nbyper) + "-byte samples, expected vox_offset " + std::to_string(offset) +
                       " and " + std::to_string(t.bytes) + "-byte " + t.name);

    std::array<double, 3> spacing, origin;
    for (int a = 0; a < 3; ++a) {
        spacing[a] = std::fabs(g.spacing[a]);
        // A flipped axis is described from its other end: file sample 0 stays at the origin.
        origin[a] = g.spacing[a] < 0 ? double(g.n[a] - 1) * g.spacing[a] : 0.0;
    }
    Volume v = make_cc_volume(g.n, spacing, origin, path);
    read_samples(path, *nim, t, h, scaled, g, v);
    record_transforms(v, *nim, h.version, path, g, warn);
    v.frame = nifti_frame(*nim, g);
    v.stored.type = t.name;
    if (scaled) {
        v.stored.slope = h.slope;
        v.stored.inter = h.inter;
    }
    v.meta["bccvol:source"] = "nifti:" + path;
    return v;
}

Volume read_nifti_bytes(const void* data, std::size_t size, bool gzip) {
    const char* dir = std::getenv("TMPDIR");
    const char* suffix = gzip ? ".nii.gz" : ".nii";
    std::string name = std::string(dir && *dir ? dir : "/tmp") + "/bccvol-nifti-XXXXXX" + suffix;
    const int fd = mkstemps(&name[0], int(std::strlen(suffix)));
    if (fd < 0) throw Error("cannot create a temporary file '" + name + "': " + std::strerror(errno));
    std::unique_ptr<const char, void (*)(const char*)> remove(name.c_str(), [](const char* p) { unlink(p); });
    const char* p = static_cast<const char*>(data);
    for (std::size_t left = size; left > 0;) {
        const ssize_t n = write(fd, p, left);
        if (n <= 0) {
            close(fd);
            throw Error("cannot write '" + name + "': " + std::strerror(errno));
        }
        p += n;
        left -= std::size_t(n);
    }
    if (close(fd) != 0) throw Error("cannot write '" + name + "': " + std::strerror(errno));
    return read_nifti(name, false);
}

}  // namespace bcc
