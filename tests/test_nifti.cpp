// NIfTI input (io/nifti.h): files written here with nifticlib itself — its nifti_image_write,
// and its header structs (nifti_make_new_n1_header / _n2_header) where a test needs a field
// that writer will not store (a negative pixdim, big-endian order, NIfTI-2, a damaged header)
// — read back exactly, and every hostile header refused with one line.
#include "file_helpers.h"
#include "cli_helpers.h"

#include <bccvol/io/format.h>
#include <bccvol/io/nifti.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>
#include <nifti2_io.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace bcc;
using bcc::test::message_of;
using bcc::test::TempDir;

namespace {

std::string slurp(const std::string& path) { return bcc::test::slurp(path); }

// The writers below call nifticlib before any read has configured it: keep it quiet and let
// it take the upper-case names the format table accepts.
void quiet_nifticlib() {
    nifti_set_debug_level(0);
    nifti_set_allow_upper_fext(1);
}

void write_bytes(const std::string& path, const std::string& bytes, bool gz) {
    znzFile f = znzopen(path.c_str(), "wb", gz ? 1 : 0);
    REQUIRE(!znz_isnull(f));
    REQUIRE(znzwrite(bytes.data(), 1, bytes.size(), f) == bytes.size());
    znzclose(f);
}

// One accepted datatype: its NIfTI code, size, and values that are exact in the type and in
// float32 (the reader must return exactly float(value)), the type's extremes where float
// holds them exactly.
struct TypeCase {
    int code;
    int bytes;
    std::function<std::string(const std::vector<double>&)> encode;
    std::vector<double> special;
};

template <class T>
std::string encode_as(const std::vector<double>& v) {
    std::string s(v.size() * sizeof(T), '\0');
    for (std::size_t i = 0; i < v.size(); ++i) {
        const T x = T(v[i]);
        std::memcpy(&s[i * sizeof(T)], &x, sizeof(T));
    }
    return s;
}

const std::vector<TypeCase>& type_cases() {
    static const std::vector<TypeCase> cases = {
        {DT_INT8, 1, encode_as<std::int8_t>, {-128, 127}},
        {DT_UINT8, 1, encode_as<std::uint8_t>, {0, 255}},
        {DT_INT16, 2, encode_as<std::int16_t>, {-32768, 32767}},
        {DT_UINT16, 2, encode_as<std::uint16_t>, {0, 65535}},
        {DT_INT32, 4, encode_as<std::int32_t>, {-2147483648.0, 16777215, 1 << 30}},
        {DT_UINT32, 4, encode_as<std::uint32_t>, {4294967040.0, 16777215}},
        {DT_INT64, 8, encode_as<std::int64_t>, {-9223372036854775808.0, std::ldexp(1.0, 40)}},
        {DT_UINT64, 8, encode_as<std::uint64_t>, {std::ldexp(1.0, 63), std::ldexp(1.0, 50)}},
        {DT_FLOAT32, 4, encode_as<float>, {0.1f, -3.4e38f, 1e-40f}},
        {DT_FLOAT64, 8, encode_as<double>, {0.1, -1e-300, 12345.678901234}},
    };
    return cases;
}

// Sample q of a file of this type: small values of the right sign, then the specials.
std::vector<double> values_for(const TypeCase& t, std::size_t count) {
    const bool is_signed = t.code == DT_INT8 || t.code == DT_INT16 || t.code == DT_INT32 || t.code == DT_INT64 ||
                           t.code == DT_FLOAT32 || t.code == DT_FLOAT64;
    std::vector<double> v(count);
    for (std::size_t q = 0; q < count; ++q) v[q] = double(q * 37 % 101) - (is_signed ? 50 : 0);
    for (std::size_t i = 0; i < t.special.size(); ++i) v[i] = t.special[i];
    return v;
}

// A file described field by field. dim/pixdim as stored; 0 vox_offset: right after the header
// and its 4-byte extension flag.
struct NiftiFile {
    int version = 1;
    int datatype = DT_INT16;
    std::array<std::int64_t, 8> dim{3, 3, 4, 5, 1, 1, 1, 1};
    std::array<double, 8> pixdim{1, 0.5, 2, 1.5, 1, 1, 1, 1};
    double slope = 0, inter = 0, vox_offset = 0;
    bool big_endian = false;
    int qform_code = 0, sform_code = 0;
    std::array<double, 6> quatern{0, 0, 0, 0, 0, 0};  // b c d, offsets x y z
    std::array<std::array<double, 4>, 3> srow{};

    std::int64_t count() const { return dim[1] * dim[2] * dim[3]; }

    template <class Field, class Value>
    static void set(Field& field, Value v) {
        field = Field(v);
    }

    template <class H>
    void fill(H& h) const {
        for (int i = 0; i < 8; ++i) {
            set(h.dim[i], dim[i]);
            set(h.pixdim[i], pixdim[i]);
        }
        set(h.datatype, datatype);
        set(h.scl_slope, slope);
        set(h.scl_inter, inter);
        set(h.qform_code, qform_code);
        set(h.sform_code, sform_code);
        set(h.quatern_b, quatern[0]);
        set(h.quatern_c, quatern[1]);
        set(h.quatern_d, quatern[2]);
        set(h.qoffset_x, quatern[3]);
        set(h.qoffset_y, quatern[4]);
        set(h.qoffset_z, quatern[5]);
        for (int c = 0; c < 4; ++c) {
            set(h.srow_x[c], srow[0][c]);
            set(h.srow_y[c], srow[1][c]);
            set(h.srow_z[c], srow[2][c]);
        }
    }

    // Header (from nifticlib's own header maker), extension flag, then `data` (native order,
    // swapped here for a big-endian file).
    std::string bytes(std::string data) const {
        quiet_nifticlib();
        int nbyper = 0, swapsize = 0;
        nifti_datatype_sizes(datatype, &nbyper, &swapsize);
        std::string head;
        const std::int64_t dims[8] = {3, 2, 2, 2, 1, 1, 1, 1};  // fill() sets the real ones, hostile or not
        if (version == 1) {
            std::unique_ptr<nifti_1_header, void (*)(void*)> h(nifti_make_new_n1_header(dims, DT_UINT8), &std::free);
            REQUIRE(h);
            fill(*h);
            h->bitpix = short(8 * nbyper);
            h->vox_offset = float(vox_offset ? vox_offset : 352);
            if (big_endian) swap_nifti_header(h.get(), 1);
            head.assign(reinterpret_cast<const char*>(h.get()), sizeof(nifti_1_header));
        } else {
            std::unique_ptr<nifti_2_header, void (*)(void*)> h(nifti_make_new_n2_header(dims, DT_UINT8), &std::free);
            REQUIRE(h);
            fill(*h);
            h->bitpix = short(8 * nbyper);
            h->vox_offset = std::int64_t(vox_offset ? vox_offset : 544);
            if (big_endian) swap_nifti_header(h.get(), 2);
            head.assign(reinterpret_cast<const char*>(h.get()), sizeof(nifti_2_header));
        }
        if (big_endian && swapsize > 1) nifti_swap_Nbytes(std::int64_t(data.size() / swapsize), swapsize, &data[0]);
        // The data start at vox_offset where that lies after the header (and not absurdly far),
        // else right after it: a hostile vox_offset still comes with a whole header.
        std::string out = head + std::string(4, '\0');
        if (vox_offset >= double(out.size()) && vox_offset < 1e6) out.resize(std::size_t(vox_offset), '\0');
        return out + data;
    }

    void write(const std::string& path, const std::string& data, bool gz = false) const {
        write_bytes(path, bytes(data), gz);
    }
};

// The file's sample (i,j,k), x fastest, as the volume must hold it (no flip).
float file_value(const std::vector<double>& v, const NiftiFile& f, int i, int j, int k) {
    return float(v[std::size_t((std::int64_t(k) * f.dim[2] + j) * f.dim[1] + i)]);
}

void require_same(const Volume& v, const NiftiFile& f, const std::vector<double>& values,
                  const std::function<float(double)>& expect) {
    REQUIRE(v.spec.kind == LatticeKind::CC);
    REQUIRE(v.spec.size == std::array<int, 3>{int(f.dim[1]), int(f.dim[2]), int(f.dim[3])});
    REQUIRE(v.spec.pad == 0);
    int wrong = 0;
    for (int k = 0; k < f.dim[3]; ++k)
        for (int j = 0; j < f.dim[2]; ++j)
            for (int i = 0; i < f.dim[1]; ++i) {
                const float want = expect(values[std::size_t((std::int64_t(k) * f.dim[2] + j) * f.dim[1] + i)]);
                const float got = v.at(0, i, j, k);
                if (std::memcmp(&want, &got, 4) != 0 && ++wrong <= 3) FAIL_CHECK("(" << i << "," << j << "," << k << "): " << got << " != " << want);
            }
    CHECK(wrong == 0);
}

const auto as_float = [](double x) { return float(x); };

// What a user sees for a bad file: exit 1, nothing on stdout, and exactly one line on stderr,
// bccvol's (nifticlib prints its own diagnostics unless told not to).
void check_cli_refuses(const TempDir& t, const std::string& path, const std::string& message) {
    const auto r = bcc::test::bccvol(t, "info '" + path + "'");
    CHECK(r.code == 1);
    CHECK(r.out.empty());
    CHECK(r.err == "bccvol: error: " + message + "\n");
}

}  // namespace

TEST_CASE("NIfTI: every accepted datatype reads back exactly, NIfTI-1 and -2, plain and gzip, both byte orders",
          "[io][nifti]") {
    TempDir t;
    for (const TypeCase& tc : type_cases())
        for (int version : {1, 2})
            for (bool gz : {false, true})
                for (bool big : {false, true}) {
                    NiftiFile f;
                    f.version = version;
                    f.datatype = tc.code;
                    f.big_endian = big;
                    const auto values = values_for(tc, std::size_t(f.count()));
                    const std::string path = t / (std::string("t") + nifti_datatype_string(tc.code) + "-v" +
                                                  std::to_string(version) + (big ? "-be" : "") + (gz ? ".nii.gz" : ".nii"));
                    INFO(path);
                    f.write(path, tc.encode(values), gz);
                    const Volume v = read_nifti(path);
                    require_same(v, f, values, as_float);
                    CHECK(v.spec.box.lo == Vec3{0, 0, 0});
                    CHECK(v.spec.box.hi == Vec3{2 * 0.5, 3 * 2.0, 4 * 1.5});
                    CHECK(v.meta.at("bccvol:source") == "nifti:" + path);
                    CHECK(v.holds.name() == "samples");
                }
}

TEST_CASE("NIfTI: nifticlib's own writer, .nii and .nii.gz, 3-D and 4-D with one volume", "[io][nifti]") {
    TempDir t;
    for (int ndim : {3, 4})
        for (const char* ext : {".nii", ".nii.gz", ".NII.GZ"}) {
            quiet_nifticlib();
            const std::int64_t dims[8] = {ndim, 5, 3, 4, 1, 1, 1, 1};
            std::unique_ptr<nifti_image, void (*)(nifti_image*)> nim(nifti_make_new_nim(dims, DT_INT16, 1),
                                                                    &nifti_image_free);
            REQUIRE(nim);
            auto* d = static_cast<std::int16_t*>(nim->data);
            std::vector<double> values(std::size_t(nim->nvox));
            for (std::size_t q = 0; q < values.size(); ++q) d[q] = std::int16_t(values[q] = double(int(q) * 91 % 613 - 300));
            nim->pixdim[1] = nim->dx = 0.75;
            nim->pixdim[2] = nim->dy = 1.25;
            nim->pixdim[3] = nim->dz = 3;
            const std::string path = t / ("w" + std::to_string(ndim) + ext);
            INFO(path);
            REQUIRE(nifti_set_filenames(nim.get(), path.c_str(), 0, 1) == 0);
            nifti_image_write(nim.get());
            NiftiFile f;
            f.dim = {ndim, 5, 3, 4, 1, 1, 1, 1};
            const Volume v = read_volume(path);
            require_same(v, f, values, as_float);
            CHECK(v.spec.box.hi == Vec3{4 * 0.75, 2 * 1.25, 3 * 3.0});
        }
}

TEST_CASE("NIfTI: scl_slope and scl_inter are applied, and slope 0 (or NaN) means none", "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    f.datatype = DT_UINT8;
    const auto values = values_for(type_cases()[1], std::size_t(f.count()));
    const std::string data = encode_as<std::uint8_t>(values);
    struct Scale {
        double slope, inter;
        bool applied;
    };
    for (const Scale s : {Scale{2.5, -10, true}, Scale{-0.25, 0, true}, Scale{0, 7, false},
                          Scale{std::nan(""), 7, false}, Scale{std::numeric_limits<double>::infinity(), 7, false}})
        for (int version : {1, 2}) {
            INFO("slope " << s.slope << " inter " << s.inter << " NIfTI-" << version);
            f.version = version;
            f.slope = s.slope;
            f.inter = s.inter;
            f.write(t / "s.nii", data);
            const Volume v = read_nifti(t / "s.nii");
            require_same(v, f, values, [&](double x) { return s.applied ? float(s.slope * x + s.inter) : float(x); });
        }
    // Floats are scaled too; the intercept alone is never applied.
    f.datatype = DT_FLOAT32;
    f.slope = 2;
    f.inter = 0.5;
    const auto fv = values_for(type_cases()[8], std::size_t(f.count()));
    f.write(t / "f.nii", encode_as<float>(fv));
    require_same(read_nifti(t / "f.nii"), f, fv, [](double x) { return float(2 * double(float(x)) + 0.5); });
}

TEST_CASE("NIfTI: a negative pixdim flips that axis as the NRRD reader does: every sample keeps its position",
          "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    f.pixdim = {1, -0.5, 2, -1.5, 1, 1, 1, 1};
    const auto values = values_for(type_cases()[2], std::size_t(f.count()));
    for (int version : {1, 2}) {
        f.version = version;
        f.write(t / "n.nii", encode_as<std::int16_t>(values));
        const Volume v = read_nifti(t / "n.nii");
        const int nx = int(f.dim[1]), ny = int(f.dim[2]), nz = int(f.dim[3]);
        CHECK(v.spec.box.lo == Vec3{-(nx - 1) * 0.5, 0, -(nz - 1) * 1.5});
        CHECK(v.spec.box.hi == Vec3{0, (ny - 1) * 2.0, 0});
        CHECK(v.spec.step() == Vec3{0.5, 2, 1.5});
        int wrong = 0;
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    // File sample (i,j,k) lies at (i*-0.5, j*2, k*-1.5): find it there.
                    const Vec3 world{i * -0.5, j * 2.0, k * -1.5};
                    const Vec3 at = v.spec.to_lattice(world);
                    const int ii = int(std::lround(at[0])), jj = int(std::lround(at[1])), kk = int(std::lround(at[2]));
                    if (v.at(0, ii, jj, kk) != file_value(values, f, i, j, k)) ++wrong;
                }
        CHECK(wrong == 0);
    }
}

TEST_CASE("NIfTI: NaN and Inf float samples arrive as they are (nifticlib's loader would make them 0)",
          "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    f.datatype = DT_FLOAT32;
    std::vector<double> values(std::size_t(f.count()), 1.5);
    values[7] = std::nan("");
    values[8] = -std::numeric_limits<double>::infinity();
    f.write(t / "nan.nii.gz", encode_as<float>(values), true);
    const Volume v = read_nifti(t / "nan.nii.gz");
    CHECK(std::isnan(v.coset[0][7]));
    CHECK(v.coset[0][8] == -std::numeric_limits<float>::infinity());
    CHECK(v.coset[0][9] == 1.5f);
    CHECK_THROWS_WITH(check_finite(v, "nan.nii.gz"), Catch::Contains("2 non-finite samples"));
}

TEST_CASE("NIfTI: the qform and sform are recorded, and only an oblique one is called oblique", "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    const auto values = values_for(type_cases()[2], std::size_t(f.count()));
    const std::string data = encode_as<std::int16_t>(values);
    f.qform_code = NIFTI_XFORM_SCANNER_ANAT;
    f.quatern = {0, 0, 0, -10, 20.5, 3};  // identity rotation, offsets
    f.sform_code = NIFTI_XFORM_MNI_152;
    f.srow = {{{-0.5, 0, 0, 90}, {0, 2, 0, -126}, {0, 0, 1.5, -72}}};  // axis-aligned, x flipped: not oblique
    f.write(t / "x.nii", data);
    Volume v = read_nifti(t / "x.nii");
    CHECK(v.meta.at("bccvol:nifti_qform") == "scanner_anat 0.5 0 0 -10 0 2 0 20.5 0 0 1.5 3");
    CHECK(v.meta.at("bccvol:nifti_sform") == "mni_152 -0.5 0 0 90 0 2 0 -126 0 0 1.5 -72");
    require_same(v, f, values, as_float);  // the grid is pixdim's; the sform is the world frame
    CHECK(v.frame.sform_code == NIFTI_XFORM_MNI_152);
    CHECK(v.frame.qform_code == NIFTI_XFORM_SCANNER_ANAT);
    for (const auto& ijk : {std::array<int, 3>{0, 0, 0}, std::array<int, 3>{3, 1, 2}}) {
        const Vec3 w = v.frame.apply(v.spec.sample_world(0, ijk[0], ijk[1], ijk[2]));
        for (int r = 0; r < 3; ++r)
            CHECK(w[r] == Approx(f.srow[r][0] * ijk[0] + f.srow[r][1] * ijk[1] + f.srow[r][2] * ijk[2] + f.srow[r][3]));
    }

    f.qform_code = f.sform_code = 0;
    f.write(t / "none.nii", data);
    v = read_nifti(t / "none.nii");
    CHECK(v.meta.count("bccvol:nifti_qform") == 0);
    CHECK(v.meta.count("bccvol:nifti_sform") == 0);

    // Through the CLI, as a user sees it: an oblique frame is carried (no warning), and info says so.
    f.sform_code = NIFTI_XFORM_SCANNER_ANAT;
    const double c = std::cos(0.3), s = std::sin(0.3);
    f.srow = {{{0.5 * c, -2 * s, 0, 0}, {0.5 * s, 2 * c, 0, 0}, {0, 0, 1.5, 0}}};
    f.write(t / "oblique.nii", data);
    auto r = bcc::test::bccvol(t, "info --json '" + (t / "oblique.nii") + "'");
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    CHECK_THAT(r.out, Catch::Contains("\"frame_oblique\": true"));
    CHECK_THAT(r.out, Catch::Contains("\"bccvol:nifti_sform\""));
    r = bcc::test::bccvol(t, "info '" + (t / "x.nii") + "'");
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    CHECK_THAT(r.out, Catch::Contains("source        nifti:"));
}

TEST_CASE("NIfTI: hostile and unsupported files give one line naming the file, expected and given",
          "[io][nifti]") {
    TempDir t;
    const NiftiFile good;
    const auto values = values_for(type_cases()[2], std::size_t(good.count()));
    const std::string data = encode_as<std::int16_t>(values);
    struct Case {
        const char* what;
        std::function<void(NiftiFile&)> edit;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"nt > 1", [](NiftiFile& f) { f.dim = {4, 3, 4, 5, 3, 1, 1, 1}; },
         "expected one volume (nt = dim[4] = 1), given nt = 3"},
        {"nt = 0", [](NiftiFile& f) { f.dim = {4, 3, 4, 5, 0, 1, 1, 1}; }, "given nt = 0"},
        {"vectors", [](NiftiFile& f) { f.dim = {5, 3, 4, 5, 1, 3, 1, 1}; },
         "expected scalar samples (dim[5..7] = 1), given dim[5] = 3"},
        {"2-D", [](NiftiFile& f) { f.dim = {2, 3, 4, 1, 1, 1, 1, 1}; }, "expected a 3-D volume, given 2-D data"},
        {"one slice", [](NiftiFile& f) { f.dim = {3, 3, 4, 1, 1, 1, 1, 1}; },
         "dim: expected 2..1000000 samples on each spatial axis, given 3x4x1"},
        {"zero spacing", [](NiftiFile& f) { f.pixdim[2] = 0; },
         "pixdim: expected a finite, non-zero spacing on every axis, given 0.5 0 1.5"},
        {"NaN spacing", [](NiftiFile& f) { f.pixdim[3] = std::nan(""); }, "given 0.5 2 nan"},
        {"Inf spacing", [](NiftiFile& f) { f.pixdim[1] = std::numeric_limits<double>::infinity(); }, "given inf 2 1.5"},
        {"complex", [](NiftiFile& f) { f.datatype = DT_COMPLEX64; },
         "datatype: expected a real scalar type (int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32 "
         "or float64), given COMPLEX64 (code 32)"},
        {"RGB", [](NiftiFile& f) { f.datatype = DT_RGB24; }, "given RGB24 (code 128)"},
        {"RGBA", [](NiftiFile& f) { f.datatype = DT_RGBA32; }, "given RGBA32 (code 2304)"},
        {"float128", [](NiftiFile& f) { f.datatype = DT_FLOAT128; }, "given FLOAT128 (code 1536)"},
        {"complex128", [](NiftiFile& f) { f.datatype = DT_COMPLEX128; }, "given COMPLEX128 (code 1792)"},
        {"binary", [](NiftiFile& f) { f.datatype = DT_BINARY; }, "given BINARY (code 1)"},
        {"no type", [](NiftiFile& f) { f.datatype = 0; }, "(code 0)"},
        {"bad intercept", [](NiftiFile& f) { f.slope = 2, f.inter = std::nan(""); },
         "scl_inter: expected a finite intercept with scl_slope 2, given nan"},
        {"offset in the header", [](NiftiFile& f) { f.vox_offset = 100; },
         "vox_offset: expected a whole byte offset >= 348 (after the header), given 100"},
        {"fractional offset", [](NiftiFile& f) { f.vox_offset = 352.5; }, "given 352.5"},
        {"offset past the end", [](NiftiFile& f) { f.vox_offset = 1e9; },
         "expected 120 bytes of int16 data (3x4x5 int16) after vox_offset 1000000000, found 0"},
    };
    for (int version : {1, 2})
        for (const Case& c : cases) {
            if (version == 2 && std::string(c.what) == "fractional offset") continue;  // int64 in NIfTI-2
            NiftiFile f;
            f.version = version;
            c.edit(f);
            std::string msg = c.message;
            if (version == 2) {
                const auto at = msg.find(">= 348");
                if (at != std::string::npos) msg.replace(at, 6, ">= 540");
            }
            INFO(c.what << ", NIfTI-" << version);
            f.write(t / "bad.nii", data);
            const std::string m = message_of([&] { read_volume(t / "bad.nii"); });
            CHECK_THAT(m, Catch::StartsWith(t / "bad.nii: ") && Catch::Contains(msg));
            if (version == 1) check_cli_refuses(t, t / "bad.nii", m);
        }
}

TEST_CASE("NIfTI: truncated, damaged and misnamed files", "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    const auto values = values_for(type_cases()[2], std::size_t(f.count()));
    const std::string whole = f.bytes(encode_as<std::int16_t>(values));  // 352 + 120 bytes
    const std::string bad = t / "bad.nii", badgz = t / "bad.nii.gz";
    // The library's message, checked through the CLI as well.
    auto msg = [&](const std::string& p) {
        const std::string m = message_of([&] { read_volume(p); });
        check_cli_refuses(t, p, m);
        return m;
    };

    write_bytes(bad, whole.substr(0, whole.size() - 10), false);
    CHECK(msg(bad) == bad + ": expected 120 bytes of int16 data (3x4x5 int16) after vox_offset 352, found 110");
    // Compressed, the size is known only once the data run out.
    write_bytes(badgz, whole.substr(0, whole.size() - 11), true);
    CHECK(msg(badgz) == badgz + ": expected 120 bytes of int16 data after vox_offset 352, found 109");
    write_bytes(badgz, whole.substr(0, 200), true);
    CHECK(msg(badgz) == badgz + ": expected a NIfTI header of 348 (NIfTI-1) or 540 (NIfTI-2) bytes, found 200 bytes "
                                "after decompression (a truncated or corrupt gzip file?)");
    write_bytes(bad, whole.substr(0, 200), false);
    CHECK(msg(bad) == bad + ": expected a NIfTI header of 348 (NIfTI-1) or 540 (NIfTI-2) bytes, found 200 bytes");
    // A gzip file cut short inside the deflate stream.
    {
        write_bytes(badgz, whole, true);
        const std::string z = slurp(badgz);
        std::ofstream(badgz, std::ios::binary) << z.substr(0, z.size() / 2);
        CHECK_THAT(msg(badgz), Catch::StartsWith(badgz + ": expected "));
    }
    // A whole gzip stream whose trailer CRC32 is wrong: gzread fails at the end of the data
    // and znzread hands on its -1 as (size_t)-1 (issue 17: read as a byte count, it wrote
    // past the volume). Larger than one 1 MiB read, so the failure comes mid-loop as well.
    {
        NiftiFile big;
        big.dim = {3, 128, 128, 40, 1, 1, 1, 1};
        const auto bv = values_for(type_cases()[2], std::size_t(big.count()));
        std::string z = test::gzip(big.bytes(encode_as<std::int16_t>(bv)));
        z[z.size() - 8] = char(z[z.size() - 8] ^ 0x5a);  // CRC32, first byte
        write_bytes(badgz, z, false);
        CHECK_THAT(msg(badgz), Catch::StartsWith(badgz + ": damaged gzip data after ") &&
                                   Catch::EndsWith("bytes of int16 data (expected a complete gzip stream)"));
    }

    std::string b = whole;
    std::memcpy(&b[344], "\0\0\0\0", 4);
    write_bytes(bad, b, false);
    CHECK(msg(bad) == bad + ": expected the NIfTI-1 magic 'n+1' at byte 344, found '' (an ANALYZE 7.5 header?)");
    std::memcpy(&b[344], "ni1\0", 4);
    write_bytes(bad, b, false);
    CHECK(msg(bad) == bad + ": expected a single-file NIfTI-1 (magic 'n+1'), found 'ni1' (a .hdr/.img pair, which "
                            "bccvol does not read)");
    b = whole;
    b[0] = 7;  // sizeof_hdr
    write_bytes(bad, b, false);
    CHECK(msg(bad) == bad + ": expected a NIfTI-1 or NIfTI-2 header (sizeof_hdr 348 or 540, either byte order), found "
                            "neither");

    NiftiFile f2;
    f2.version = 2;
    b = f2.bytes(encode_as<std::int16_t>(values));
    b[8] = '\n';  // the "\r\n\032\n" after "n+2\0", as a text-mode transfer leaves it
    write_bytes(bad, b, false);
    CHECK_THAT(msg(bad), Catch::StartsWith(bad + ": expected "));

    // The name decides what nifticlib opens: say so instead of failing inside it.
    write_bytes(t / "gz.nii", whole, true);
    CHECK(msg(t / "gz.nii") ==
          t / "gz.nii" + ": expected uncompressed NIfTI under a .nii name, found gzip data (rename it to .nii.gz)");
    write_bytes(t / "scan.dat", whole, false);
    CHECK_THAT(msg(t / "scan.dat"), Catch::StartsWith(t / "scan.dat: expected a name ending in .nii or .nii.gz"));
    write_bytes(t / "plain.nii.gz", whole, false);  // zlib reads an uncompressed file as it is
    require_same(read_volume(t / "plain.nii.gz"), f, values, as_float);
    CHECK_THAT(msg(t / "missing.nii"), Catch::Contains("cannot read"));
}

TEST_CASE("NIfTI: a header claiming huge dims on a tiny file fails on its size, before anything is allocated",
          "[io][nifti]") {
    TempDir t;
    NiftiFile f;
    f.datatype = DT_FLOAT64;
    const std::string data(64, '\0');
    // NIfTI-1 dims are int16: 30000^3 doubles are 216 TB; NIfTI-2's int64 allow 10^6 per axis.
    f.dim = {3, 30000, 30000, 30000, 1, 1, 1, 1};
    f.write(t / "huge.nii", data);
    CHECK(message_of([&] { read_volume(t / "huge.nii"); }) ==
          t / "huge.nii" + ": expected 216000000000000 bytes of float64 data (30000x30000x30000 float64) after "
                           "vox_offset 352, found 64");
    f.write(t / "huge.nii.gz", data, true);
    CHECK_THAT(message_of([&] { read_volume(t / "huge.nii.gz"); }),
               Catch::Contains("-byte gzip file (deflate expands at most 1032:1), given a header claiming "
                               "216000000000352 (30000x30000x30000 float64)"));
    f.version = 2;
    f.dim = {3, 1000000, 1000000, 1000000, 1, 1, 1, 1};
    f.write(t / "huge2.nii", data);
    CHECK_THAT(message_of([&] { read_volume(t / "huge2.nii"); }),
               Catch::Contains("expected 8000000000000000000 bytes of float64 data (1000000x1000000x1000000 float64)"));
    f.dim = {3, 1000001, 2, 2, 1, 1, 1, 1};
    f.write(t / "huge2.nii", data);
    CHECK_THAT(message_of([&] { read_volume(t / "huge2.nii"); }),
               Catch::Contains("dim: expected 2..1000000 samples on each spatial axis, given 1000001x2x2"));
    f.dim = {3, -5, 2, 2, 1, 1, 1, 1};
    f.write(t / "huge2.nii", data);
    CHECK_THAT(message_of([&] { read_volume(t / "huge2.nii"); }), Catch::Contains("given -5x2x2"));
}

TEST_CASE("NIfTI: the format table reads .nii and .nii.gz by name and by content, and never writes them",
          "[io][nifti][format]") {
    TempDir t;
    NiftiFile f;
    const auto values = values_for(type_cases()[2], std::size_t(f.count()));
    f.write(t / "a.nii", encode_as<std::int16_t>(values));
    f.write(t / "a.nii.gz", encode_as<std::int16_t>(values), true);
    const VolumeFormat* nifti = format_by_extension("x.nii", false);
    REQUIRE(nifti != nullptr);
    CHECK(std::string(nifti->name) == "NIfTI");
    CHECK(format_by_extension("X.NII.GZ", false) == nifti);
    CHECK(format_by_content(t / "a.nii") == nifti);
    CHECK(format_by_content(t / "a.nii.gz") == nifti);
    write_bytes(t / "junk.nii.gz", std::string(1000, 'x'), true);
    CHECK(format_by_content(t / "junk.nii.gz") == nullptr);
    CHECK(nifti->magic.empty());
    CHECK(nifti->detect != nullptr);
    CHECK(nifti->write != nullptr);  // CC only (test_world_frame.cpp writes them)
    CHECK_THAT(readable_formats(false), Catch::Contains(".nii, .nii.gz"));
    CHECK_THAT(writable_formats(), Catch::Contains(".nii/.nii.gz for cc"));
    CHECK(format_by_extension("out.NII", true) == nifti);
    CHECK(format_by_extension("out.nii.gz", true) == nifti);
    CHECK_NOTHROW(check_volume_name("out.nii", LatticeKind::CC));
    CHECK_THROWS_AS(check_volume_name("out.nii.gz", LatticeKind::BCC), UsageError);
    require_same(read_volume(t / "a.nii.gz"), f, values, as_float);
}

TEST_CASE("NIfTI: the fuzzing entry point reads bytes in memory and leaves no file behind", "[io][nifti]") {
    TempDir t, tmp;
    NiftiFile f;
    const auto values = values_for(type_cases()[2], std::size_t(f.count()));
    f.write(t / "a.nii", encode_as<std::int16_t>(values));
    f.write(t / "a.nii.gz", encode_as<std::int16_t>(values), true);
    const char* old = std::getenv("TMPDIR");
    const std::string saved = old ? old : "";
    setenv("TMPDIR", tmp.path.c_str(), 1);
    const std::string plain = slurp(t / "a.nii"), gz = slurp(t / "a.nii.gz");
    require_same(read_nifti_bytes(plain.data(), plain.size(), false), f, values, as_float);
    require_same(read_nifti_bytes(gz.data(), gz.size(), true), f, values, as_float);
    CHECK_THAT(message_of([&] { read_nifti_bytes(plain.data(), 300, false); }), Catch::Contains("found 300 bytes"));
    const auto left = tmp.files();
    if (old) setenv("TMPDIR", saved.c_str(), 1);
    else unsetenv("TMPDIR");
    CHECK(left.empty());
}

TEST_CASE("cli: a NIfTI scan resamples to BCC, and a bad one gives one line and exit 1", "[cli][nifti]") {
    TempDir t;
    NiftiFile f;
    f.dim = {4, 9, 8, 7, 1, 1, 1, 1};
    f.pixdim = {1, 1, 1, 1.25, 1, 1, 1, 1};
    f.datatype = DT_UINT16;
    const auto values = values_for(type_cases()[3], std::size_t(f.count()));
    f.write(t / "scan.nii.gz", encode_as<std::uint16_t>(values), true);
    auto r = bcc::test::bccvol(t, "resample '" + (t / "scan.nii.gz") + "' --kernel cc-trilinear --lattice bcc "
                                  "--samples-ratio 0.7 -o '" + (t / "s.vdb") + "'");
    INFO(r.err);
    REQUIRE(r.code == 0);
    r = bcc::test::bccvol(t, "info '" + (t / "s.vdb") + "'");
    CHECK_THAT(r.out, Catch::Contains("nifti:" + (t / "scan.nii.gz")));
    f.dim = {4, 9, 8, 7, 2, 1, 1, 1};
    f.write(t / "series.nii", encode_as<std::uint16_t>(values));
    r = bcc::test::bccvol(t, "info '" + (t / "series.nii") + "'");
    CHECK(r.code == 1);
    CHECK(r.err == "bccvol: error: " + (t / "series.nii") +
                       ": expected one volume (nt = dim[4] = 1), given nt = 2 (dim 9x8x7x2; extract one volume first)\n");
    CHECK(r.out.empty());
}
