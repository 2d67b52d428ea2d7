// I/O: VDB, NRRD and raw volumes, atomic writes, input checks.
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/nrrd.h>
#include <bccvol/io/raw.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/util/error.h>

#include "file_helpers.h"

#include <catch2/catch.hpp>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <csignal>
#include <sys/resource.h>
#include <unistd.h>

using namespace bcc;
using bcc::test::message_of;
using bcc::test::gzip;

namespace {

// A fresh folder per test, removed afterwards, so tests never see each other's files.
struct TempDir {
    std::string path;
    TempDir() {
        char tmpl[] = "/tmp/bccvol-io-XXXXXX";
        REQUIRE(::mkdtemp(tmpl) != nullptr);
        path = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string operator/(const std::string& name) const { return path + "/" + name; }
    std::size_t entries() const {
        return std::size_t(std::distance(std::filesystem::directory_iterator(path), {}));
    }
};

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Replaces every occurrence of a byte string by one of the same length: turns a written
// file into a damaged or foreign one without needing OpenVDB in the tests.
void patch_file(const std::string& path, const std::string& from, const std::string& to) {
    REQUIRE(from.size() == to.size());
    std::string bytes = read_file(path);
    std::size_t at = bytes.find(from);
    REQUIRE(at != std::string::npos);
    for (; at != std::string::npos; at = bytes.find(from, at + to.size())) bytes.replace(at, from.size(), to);
    write_file(path, bytes);
}

// Random bit patterns, every finite float (subnormals, -0 and extremes included), so
// that any conversion on the way would show.
Volume random_bits_volume(LatticeKind kind, const std::string& size, int pad, unsigned seed) {
    Volume v(parse_lattice_size(kind, size, Box{{-1, -2, -0.5}, {1, 3, 0.25}}, pad));
    std::mt19937 rng(seed);
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (float& x : v.coset[c]) {
            do {
                const std::uint32_t b = rng();
                std::memcpy(&x, &b, 4);
            } while (!std::isfinite(x));
        }
    v.holds = Holds::coefficients("cc-tricubic epsilon=0 lambda=0", UnknownMethod{});
    v.meta["bccvol:source"] = "function:ml";
    v.meta["bccvol:command"] = "bccvol resample --lattice x 'quoted arg'";
    v.meta["bccvol:version"] = "0.1.0";
    v.meta["note"] = "line one\nline two";
    return v;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::string floats_le(const std::vector<float>& v) {
    std::string s(v.size() * 4, '\0');
    std::memcpy(&s[0], v.data(), s.size());  // the test machines are little-endian
    return s;
}

const std::vector<float> kRamp = [] {
    std::vector<float> v(4 * 3 * 2);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i) * 0.5f - 3.0f;
    return v;
}();

const char* const kRampHeader =
    "NRRD0004\n"
    "# a comment\n"
    "type: float\n"
    "dimension: 3\n"
    "sizes: 4 3 2\n";

}  // namespace

// ---- VDB ----

TEST_CASE("VDB round trip is bit-exact for CC, padding and metadata included", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::CC, "5x4x3", 2, 1);
    write_vdb(v, dir / "cc.vdb");
    const Volume r = read_vdb(dir / "cc.vdb");
    CHECK(r.spec == v.spec);
    CHECK(r.meta == v.meta);
    CHECK(same_bits(r.coset[0], v.coset[0]));
    CHECK(r.at(0, -2, -2, -2) == v.at(0, -2, -2, -2));
    CHECK(dir.entries() == 1);  // no temporary left behind
}

TEST_CASE("VDB round trip is bit-exact for BCC", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::BCC, "5x4x6", 3, 2);
    write_vdb(v, dir / "bcc.vdb");
    const Volume r = read_vdb(dir / "bcc.vdb");
    CHECK(r.spec == v.spec);
    CHECK(r.meta == v.meta);
    CHECK(same_bits(r.coset[0], v.coset[0]));
    CHECK(same_bits(r.coset[1], v.coset[1]));
}

TEST_CASE("VDB keeps zeros, -0 and NaN as active voxels with their exact bits", "[io]") {
    TempDir dir;
    Volume v(parse_lattice_size(LatticeKind::BCC, "9x9x18", Box{}, 1));  // leaf-sized blocks of zeros
    v.at(0, -1, -1, -1) = -0.0f;
    v.at(1, 3, 4, 5) = std::numeric_limits<float>::quiet_NaN();
    v.at(1, 9, 9, 9) = std::numeric_limits<float>::infinity();
    write_vdb(v, dir / "z.vdb");
    const Volume r = read_vdb(dir / "z.vdb");
    CHECK(same_bits(r.coset[0], v.coset[0]));
    CHECK(same_bits(r.coset[1], v.coset[1]));
    CHECK(std::signbit(r.at(0, -1, -1, -1)));
}

TEST_CASE("vdb_print -m shows the bccvol metadata", "[io]") {
    if (::access("/usr/bin/vdb_print", X_OK) != 0) {
        WARN("skipped: /usr/bin/vdb_print is missing (Debian package libopenvdb-tools)");
        return;
    }
    TempDir dir;
    Volume v = random_bits_volume(LatticeKind::BCC, "3x3x4", 1, 3);
    v.holds = Holds::coefficients("bcc-quintic epsilon=0.01", UnknownMethod{});
    write_vdb(v, dir / "m.vdb");
    std::FILE* p = ::popen(("/usr/bin/vdb_print -m '" + (dir / "m.vdb") + "' 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    const int rc = ::pclose(p);
    INFO(out);
    CHECK(rc == 0);
    CHECK(out.find("bccvol:lattice") != std::string::npos);
    CHECK(out.find("bcc-quintic epsilon=0.01") != std::string::npos);
    CHECK(out.find("bccvol:coefficients") != std::string::npos);
    CHECK(out.find("primary") != std::string::npos);
    CHECK(out.find("secondary") != std::string::npos);
}

TEST_CASE("truncated and garbage VDB files give bcc::Error", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::BCC, "6x6x8", 1, 4);
    write_vdb(v, dir / "t.vdb");
    const std::string bytes = read_file(dir / "t.vdb");
    for (std::size_t keep : {bytes.size() / 2, bytes.size() - 4, std::size_t(100), std::size_t(8), std::size_t(0)}) {
        INFO("kept " << keep << " of " << bytes.size() << " bytes");
        write_file(dir / "cut.vdb", bytes.substr(0, keep));
        const std::string msg = message_of([&] { read_vdb(dir / "cut.vdb"); });
        CHECK(msg.find(dir / "cut.vdb") != std::string::npos);
        CHECK(msg.find("no bcc::Error") == std::string::npos);
    }
    std::mt19937 rng(5);
    std::string garbage(4096, '\0');
    for (char& c : garbage) c = char(rng());
    write_file(dir / "g.vdb", garbage);
    CHECK_THROWS_AS(read_vdb(dir / "g.vdb"), Error);
    CHECK_THROWS_AS(read_volume(dir / "g.vdb"), Error);
    // The magic number followed by garbage gets past the first check.
    write_file(dir / "g2.vdb", bytes.substr(0, 8) + garbage);
    CHECK_THROWS_AS(read_vdb(dir / "g2.vdb"), Error);
}

TEST_CASE("VDB files inconsistent with their metadata are rejected", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::BCC, "5x4x6", 1, 6);
    write_vdb(v, dir / "a.vdb");
    const std::string good = read_file(dir / "a.vdb");

    patch_file(dir / "a.vdb", "secondary", "secondarz");
    std::string msg = message_of([&] { read_vdb(dir / "a.vdb"); });
    CHECK_THAT(msg, Catch::Contains("expected grid 'secondary'") && Catch::Contains("'secondarz'") &&
                        Catch::Contains(dir / "a.vdb"));

    write_file(dir / "a.vdb", good);
    patch_file(dir / "a.vdb", "5x4x6", "5x4x4");
    msg = message_of([&] { read_vdb(dir / "a.vdb"); });
    CHECK_THAT(msg, Catch::Contains("expected 168 active voxels") && Catch::Contains("found 210"));

    write_file(dir / "a.vdb", good);
    patch_file(dir / "a.vdb", "5x4x6", "5y4x6");
    msg = message_of([&] { read_vdb(dir / "a.vdb"); });
    CHECK_THAT(msg, Catch::Contains("unparsable metadata") && Catch::Contains("5y4x6"));
}

TEST_CASE("a foreign VDB reads as a CC volume over its active voxels", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::CC, "5x4x3", 1, 7);
    write_vdb(v, dir / "f.vdb");
    // Without bccvol:lattice the file is someone else's: one FloatGrid and a transform.
    patch_file(dir / "f.vdb", "bccvol:lattice", "foreign:attrib");
    const Volume r = read_vdb(dir / "f.vdb");
    CHECK(r.spec.kind == LatticeKind::CC);
    CHECK(r.spec.size == std::array<int, 3>{7, 6, 5});
    CHECK(r.spec.pad == 0);
    const Vec3 h = v.spec.step();
    for (int a = 0; a < 3; ++a) {
        CHECK(r.spec.box.lo[a] == Approx(v.spec.box.lo[a] - h[a]).epsilon(1e-12));
        CHECK(r.spec.box.hi[a] == Approx(v.spec.box.hi[a] + h[a]).epsilon(1e-12));
    }
    CHECK(same_bits(r.coset[0], v.coset[0]));
    CHECK(r.meta.at("bccvol:source") == "vdb:" + (dir / "f.vdb") + ":cc");
}

// ---- NRRD ----

TEST_CASE("NRRD inline raw float", "[io]") {
    TempDir dir;
    write_file(dir / "a.nrrd", std::string(kRampHeader) +
                                   "spacings: 0.5 1 2\nencoding: raw\nendian: little\n\n" + floats_le(kRamp));
    const Volume v = read_nrrd(dir / "a.nrrd");
    CHECK(v.spec.kind == LatticeKind::CC);
    CHECK(v.spec.size == std::array<int, 3>{4, 3, 2});
    CHECK(v.spec.box.lo == Vec3{0, 0, 0});
    CHECK(v.spec.box.hi == Vec3{1.5, 2, 2});
    CHECK(v.coset[0] == kRamp);
    CHECK(v.at(0, 3, 2, 1) == kRamp.back());
    CHECK(v.meta.at("bccvol:source") == "nrrd:" + (dir / "a.nrrd"));
    // Both key forms come back as bccvol:NAME: bccvol_NAME (written now) and bccvol:NAME
    // (written before); other readers' keys stay out.
    write_file(dir / "k.nrrd", std::string(kRampHeader) +
                                   "encoding: raw\nendian: little\nbccvol_coefficients:=cc-tricubic\n"
                                   "bccvol:epsilon:=0.01\nother:=x\n\n" + floats_le(kRamp));
    const Volume k = read_nrrd(dir / "k.nrrd");
    CHECK(holds_keys(k.holds).at("bccvol:coefficients") == "cc-tricubic");
    CHECK(holds_keys(k.holds).at("bccvol:epsilon") == "0.01");
    CHECK(k.meta.count("other") == 0);
    CHECK(k.meta.count("bccvol_coefficients") == 0);
}

TEST_CASE("NRRD detached header with a relative data file, line and byte skip", "[io]") {
    TempDir dir;
    std::filesystem::create_directory(dir / "sub");
    std::string bytes;
    for (int i = 0; i < 24; ++i) bytes += char(i * 10);
    write_file(dir / "sub/a.raw", "junk line\nXY" + bytes);
    write_file(dir / "sub/a.nhdr",
               "NRRD0005\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
               "data file: a.raw\nline skip: 1\nbyte skip: 2\n");
    const Volume v = read_volume(dir / "sub/a.nhdr");
    REQUIRE(v.coset[0].size() == 24);
    for (int i = 0; i < 24; ++i) CHECK(v.coset[0][i] == float((unsigned char)(i * 10)));

    // byte skip -1: the data are the file's last bytes.
    write_file(dir / "sub/b.nhdr",
               "NRRD0005\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nencoding: raw\ndatafile: a.raw\nbyte skip: -1\n");
    CHECK(read_nrrd(dir / "sub/b.nhdr").coset[0] == v.coset[0]);
}

TEST_CASE("NRRD gzip encoding, with byte skip in the decompressed data", "[io]") {
    TempDir dir;
    write_file(dir / "g.nrrd", std::string(kRampHeader) + "encoding: gzip\nendian: little\n\n" + gzip(floats_le(kRamp)));
    CHECK(read_nrrd(dir / "g.nrrd").coset[0] == kRamp);

    write_file(dir / "g2.nrrd", std::string(kRampHeader) + "encoding: gz\nendian: little\nbyte skip: 3\n\n" +
                                    gzip("abc" + floats_le(kRamp)));
    CHECK(read_nrrd(dir / "g2.nrrd").coset[0] == kRamp);

    const std::string z = gzip(floats_le(kRamp));
    write_file(dir / "cut.nrrd", std::string(kRampHeader) + "encoding: gzip\nendian: little\n\n" + z.substr(0, z.size() / 2));
    CHECK_THAT(message_of([&] { read_nrrd(dir / "cut.nrrd"); }), Catch::Contains("expected 96 bytes of float32 data"));

    std::string bad = z;
    for (std::size_t i = 12; i < bad.size() - 8; ++i) bad[i] = char(bad[i] ^ 0x5a);
    write_file(dir / "bad.nrrd", std::string(kRampHeader) + "encoding: gzip\nendian: little\n\n" + bad);
    CHECK_THAT(message_of([&] { read_nrrd(dir / "bad.nrrd"); }),
               Catch::Contains("bad.nrrd") && (Catch::Contains("gzip") || Catch::Contains("expected 96 bytes")));
}

TEST_CASE("NRRD ascii encoding", "[io]") {
    TempDir dir;
    std::ostringstream data;
    for (float x : kRamp) data << x << (x > 0 ? "\n" : " ");
    write_file(dir / "t.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: text\n\n" + data.str());
    CHECK(read_nrrd(dir / "t.nrrd").coset[0] == kRamp);
    write_file(dir / "t2.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: ascii\n\n1 2 3\n");
    CHECK_THAT(message_of([&] { read_nrrd(dir / "t2.nrrd"); }), Catch::Contains("expected 24 ascii samples, found 3"));
}

TEST_CASE("NRRD big-endian int16", "[io]") {
    TempDir dir;
    std::string bytes;
    std::vector<float> want;
    for (int i = 0; i < 24; ++i) {
        const std::int16_t x = std::int16_t(i * 1000 - 12000);
        const std::uint16_t u = std::uint16_t(x);
        bytes += char(u >> 8);
        bytes += char(u & 0xff);
        want.push_back(float(x));
    }
    write_file(dir / "be.nrrd",
               "NRRD0004\ntype: signed short int\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nendian: big\n\n" + bytes);
    CHECK(read_nrrd(dir / "be.nrrd").coset[0] == want);
    // Multi-byte raw data without a byte order is ambiguous.
    write_file(dir / "ne.nrrd", "NRRD0004\ntype: int16\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n" + bytes);
    CHECK_THAT(message_of([&] { read_nrrd(dir / "ne.nrrd"); }), Catch::Contains("'endian'"));
}

TEST_CASE("NRRD spacings and space directions give the same box", "[io]") {
    TempDir dir;
    const std::string tail = "encoding: raw\nendian: little\n\n" + floats_le(kRamp);
    write_file(dir / "s.nrrd", std::string(kRampHeader) + "spacings: 0.25 0.5 4\n" + tail);
    write_file(dir / "d.nrrd", std::string(kRampHeader) +
                                   "space: right-anterior-superior\nspace directions: (0.25,0,0) (0,0.5,0) (0,0,4)\n"
                                   "space origin: (0,0,0)\n" + tail);
    const Volume s = read_nrrd(dir / "s.nrrd"), d = read_nrrd(dir / "d.nrrd");
    CHECK(s.spec.box == d.spec.box);
    CHECK(s.spec.box.hi == Vec3{0.75, 1, 4});
    CHECK(s.coset[0] == d.coset[0]);

    write_file(dir / "o.nrrd", std::string(kRampHeader) +
                                   "space dimension: 3\nspace directions: ( 1, 0, 0) (0,2,0) (0,0,-1)\n"
                                   "space origin: (10, 20, 30)\n" + tail);
    const Volume o = read_nrrd(dir / "o.nrrd");
    CHECK(o.spec.box.lo == Vec3{10, 20, 29});
    CHECK(o.spec.box.hi == Vec3{13, 24, 30});
    CHECK(o.at(0, 1, 2, 0) == kRamp[12 + 4 * 2 + 1]);  // the z axis is flipped

    // Permuted (or oblique) directions are carried as the world frame, the box from 0.
    write_file(dir / "r.nrrd", std::string(kRampHeader) + "space directions: (0,1,0) (1,0,0) (0,0,1)\n" + tail);
    const Volume r = read_nrrd(dir / "r.nrrd");
    CHECK(r.frame.oblique());
    CHECK(r.frame.apply(r.spec.sample_world(0, 1, 0, 0)) == Vec3{0, 1, 0});
    CHECK(r.frame.apply(r.spec.sample_world(0, 0, 1, 0)) == Vec3{1, 0, 0});
}

TEST_CASE("NRRD errors name the file, what was expected and what was found", "[io]") {
    TempDir dir;
    const std::string raw = "encoding: raw\nendian: little\n\n";
    write_file(dir / "cut.nrrd", std::string(kRampHeader) + raw + floats_le(kRamp).substr(0, 90));
    CHECK_THAT(message_of([&] { read_nrrd(dir / "cut.nrrd"); }),
               Catch::Contains(dir / "cut.nrrd") && Catch::Contains("expected 96 bytes of float32 data, found 90"));

    write_file(dir / "dim.nrrd", "NRRD0004\ntype: float\ndimension: 4\nsizes: 1 4 3 2\n" + raw + floats_le(kRamp));
    CHECK_THAT(message_of([&] { read_nrrd(dir / "dim.nrrd"); }), Catch::Contains("dimension: expected 3"));

    write_file(dir / "enc.nrrd", std::string(kRampHeader) + "encoding: bzip2\nendian: little\n\n");
    CHECK_THAT(message_of([&] { read_nrrd(dir / "enc.nrrd"); }), Catch::Contains("given 'bzip2'"));

    write_file(dir / "typ.nrrd", "NRRD0004\ntype: int64\ndimension: 3\nsizes: 4 3 2\n" + raw);
    CHECK_THAT(message_of([&] { read_nrrd(dir / "typ.nrrd"); }), Catch::Contains("given 'int64'"));

    write_file(dir / "unk.nrrd", std::string(kRampHeader) + "colour: blue\n" + raw + floats_le(kRamp));
    CHECK_THAT(message_of([&] { read_nrrd(dir / "unk.nrrd"); }), Catch::Contains("unknown NRRD field 'colour'"));

    write_file(dir / "miss.nrrd", "NRRD0004\ntype: float\ndimension: 3\n" + raw + floats_le(kRamp));
    CHECK_THAT(message_of([&] { read_nrrd(dir / "miss.nrrd"); }), Catch::Contains("missing field 'sizes'"));

    write_file(dir / "magic.nrrd", "NRRX0004\n");
    CHECK_THAT(message_of([&] { read_nrrd(dir / "magic.nrrd"); }), Catch::Contains("NRRD000N"));

    write_file(dir / "det.nhdr", std::string(kRampHeader) + "encoding: raw\nendian: little\ndata file: nope.raw\n");
    CHECK_THAT(message_of([&] { read_nrrd(dir / "det.nhdr"); }),
               Catch::Contains("cannot read '" + (dir / "nope.raw") + "'"));
}

TEST_CASE("write_nrrd and read_nrrd round trip", "[io]") {
    TempDir dir;
    const Volume v = random_bits_volume(LatticeKind::CC, "5x4x3", 0, 8);
    write_nrrd(v, dir / "w.nrrd");
    const Volume r = read_volume(dir / "w.nrrd");
    CHECK(same_bits(r.coset[0], v.coset[0]));
    CHECK(r.spec.size == v.spec.size);
    for (int a = 0; a < 3; ++a) {
        CHECK(r.spec.box.lo[a] == v.spec.box.lo[a]);
        CHECK(r.spec.box.hi[a] == Approx(v.spec.box.hi[a]).epsilon(1e-14));
    }
    CHECK(holds_keys(r.holds).at("bccvol:coefficients") == holds_keys(v.holds).at("bccvol:coefficients"));
    CHECK(r.meta.at("bccvol:source") == "nrrd:" + (dir / "w.nrrd"));
    // The bccvol keys are bccvol_NAME: no ':' before the ':=', so pynrrd sees one field a key
    // (the one other entry, "note", is written as it is named).
    std::ifstream in(dir / "w.nrrd", std::ios::binary);
    int keys = 0;
    for (std::string line; std::getline(in, line) && !line.empty();) {
        if (line.find(":=") == std::string::npos) continue;
        ++keys;
        CHECK((line.rfind("bccvol_", 0) == 0 || line.rfind("note:=", 0) == 0));
        CHECK(line.find(':') == line.find(":="));
    }
    CHECK(keys == int(v.meta.size() + holds_keys(v.holds).size()));  // provenance, then what it holds
    CHECK(dir.entries() == 1);
}

TEST_CASE("BCC NRRD: both cosets bit-exact, uint8 gzip sample-exact, metadata, pad and frame kept", "[io]") {
    TempDir dir;
    // Float bits, padding and every metadata string, through raw and gzip.
    Volume v = random_bits_volume(LatticeKind::BCC, "5x4x6", 2, 9);
    v.frame.matrix = {{{0, -1.5, 0}, {1.5, 0, 0}, {0, 0, 2}}};  // a rotation and scale: not the box's
    v.frame.offset = {-90, 125.5, -71.25};
    v.frame.space = "left-posterior-superior";
    v.frame.sform_code = 1;
    for (const bool gz : {false, true}) {
        INFO("gzip " << gz);
        WriteOptions o;
        o.compress = gz;
        const std::string path = dir / (gz ? "bz.nrrd" : "b.nrrd");
        write_nrrd(v, path, o);
        const Volume r = read_volume(path);
        CHECK(r.spec == v.spec);
        CHECK(same_bits(r.coset[0], v.coset[0]));
        CHECK(same_bits(r.coset[1], v.coset[1]));
        CHECK(r.frame == v.frame);
        CHECK(r.frame.space == v.frame.space);
        CHECK(r.frame.sform_code == 1);
        for (const auto& [key, value] : v.meta)  // bccvol's keys: an NRRD reader keeps only those
            if (key.rfind("bccvol:", 0) == 0 && key != "bccvol:source") CHECK(r.meta.at(key) == value);
        CHECK(r.meta.count("bccvol:frame") == 0);  // the frame is Volume::frame, not metadata
        CHECK(r.meta.count("bccvol:lattice") == 0);
    }
    // uint8 samples (a scan's levels) come back as the very values, and gzip makes them small.
    Volume u = v;
    std::mt19937 rng(3);
    for (int c = 0; c < 2; ++c)
        for (float& x : u.coset[c]) x = float(rng() % 40 + (c ? 100 : 0));  // the cosets differ
    u.holds = Holds::samples();
    WriteOptions o;
    o.type = "uint8";
    o.compress = true;
    write_volume(u, dir / "u.nrrd", o);
    const Volume r = read_volume(dir / "u.nrrd");
    CHECK(r.coset[0] == u.coset[0]);
    CHECK(r.coset[1] == u.coset[1]);
    CHECK(r.stored.type == "uint8");
    CHECK(std::filesystem::file_size(dir / "u.nrrd") < std::filesystem::file_size(dir / "bz.nrrd"));
    // An edited header is refused, not misplaced: coset 0's geometry must be the keys' lattice.
    const std::string text = read_file(dir / "b.nrrd");
    const auto at = text.find("bccvol_size:=5x4x6");
    REQUIRE(at != std::string::npos);
    std::string edited = text;
    edited.replace(at, 18, "bccvol_size:=5x4x8");
    write_file(dir / "e.nrrd", edited);
    CHECK_THAT(message_of([&] { read_volume(dir / "e.nrrd"); }), Catch::Contains("sizes: expected"));
    edited = text;
    const auto origin = edited.find("space origin: (");
    REQUIRE(origin != std::string::npos);
    edited.insert(edited.find_first_of("0123456789", origin), "9");  // a digit more: another origin
    write_file(dir / "o.nrrd", edited);
    CHECK_THAT(message_of([&] { read_volume(dir / "o.nrrd"); }), Catch::Contains("space origin: expected coset 0's"));
    edited = text;
    const auto dirs = edited.find("space directions: (");
    REQUIRE(dirs != std::string::npos);
    edited.insert(edited.find_first_of("123456789", dirs), "2");
    write_file(dir / "s.nrrd", edited);
    CHECK_THAT(message_of([&] { read_volume(dir / "s.nrrd"); }),
               Catch::Contains("space directions: expected coset 0's index steps") && Catch::Contains(", given ("));
    edited = text;
    edited.replace(edited.find("dimension: 4"), 12, "dimension: 5");
    write_file(dir / "d.nrrd", edited);
    CHECK_THAT(message_of([&] { read_volume(dir / "d.nrrd"); }), Catch::Contains("dimension: expected 3"));
}

// ---- raw ----

TEST_CASE("raw volumes: layout parsing, reading and exact size", "[io]") {
    TempDir dir;
    RawLayout l = parse_raw_layout("4x3x2", "float", "0.5,1,2", "little");
    CHECK(l.dims == std::array<int, 3>{4, 3, 2});
    CHECK(l.type == "float32");
    CHECK(l.spacing == std::array<double, 3>{0.5, 1, 2});
    CHECK(parse_raw_layout("4x3x2", "uint16", "1.5", "big").spacing == std::array<double, 3>{1.5, 1.5, 1.5});
    CHECK(parse_raw_layout("4x3x2", "uint16", "1.5", "big").big_endian);
    CHECK_THROWS_AS(parse_raw_layout("4x3", "float", "1", ""), UsageError);
    CHECK_THROWS_AS(parse_raw_layout("4x3x2", "float16", "1", ""), UsageError);
    CHECK_THROWS_AS(parse_raw_layout("4x3x2", "float", "1,2", ""), UsageError);
    CHECK_THROWS_AS(parse_raw_layout("4x3x2", "float", "1", "middle"), UsageError);

    write_file(dir / "a.dat", floats_le(kRamp));
    const Volume v = read_volume(dir / "a.dat", &l);
    CHECK(v.coset[0] == kRamp);
    CHECK(v.spec.box.hi == Vec3{1.5, 2, 2});

    write_file(dir / "b.dat", floats_le(kRamp) + "x");
    CHECK_THAT(message_of([&] { read_raw(dir / "b.dat", l); }),
               Catch::Contains(dir / "b.dat") && Catch::Contains("expected 96 bytes") && Catch::Contains("found 97"));
    l.byte_skip = 1;
    CHECK(read_raw(dir / "b.dat", l).coset[0].size() == 24);
}

// ---- files and checks ----

TEST_CASE("AtomicFile removes its temporary and leaves the target alone unless committed", "[io]") {
    TempDir dir;
    write_file(dir / "out.vdb", "old contents");
    {
        AtomicFile f(dir / "out.vdb");
        CHECK(f.path().rfind(dir.path + "/.out.vdb.bccvol.tmp.", 0) == 0);
        write_file(f.path(), "new contents");
        CHECK(dir.entries() == 2);
    }
    CHECK(dir.entries() == 1);
    CHECK(read_file(dir / "out.vdb") == "old contents");
    {
        AtomicFile f(dir / "out.vdb");
        write_file(f.path(), "new contents");
        f.commit();
    }
    CHECK(read_file(dir / "out.vdb") == "new contents");
    CHECK(dir.entries() == 1);
    // A writer that fails half-way leaves nothing new behind.
    Volume bad = random_bits_volume(LatticeKind::CC, "3x3x3", 0, 10);
    bad.coset[0].resize(5);
    CHECK_THROWS_AS(write_vdb(bad, dir / "out.vdb"), Error);
    CHECK(read_file(dir / "out.vdb") == "new contents");
    CHECK(dir.entries() == 1);
}

TEST_CASE("a write that fails part-way reports it and publishes nothing", "[io]") {
    TempDir dir;
    write_file(dir / "out.vdb", "old contents");
    write_file(dir / "out.nrrd", "old contents");
    Volume v = random_bits_volume(LatticeKind::CC, "40", 0, 13);
    // A file size limit stands in for a full disk: writes fail with EFBIG part-way.
    rlimit saved{};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
    rlimit small = saved;
    small.rlim_cur = 50000;
    auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    const std::string vdb_msg = message_of([&] { write_vdb(v, dir / "out.vdb"); });
    const std::string nrrd_msg = message_of([&] { write_nrrd(v, dir / "out.nrrd"); });
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, old_handler);
    CHECK_THAT(vdb_msg, Catch::StartsWith("cannot write '" + (dir / "out.vdb") + "'"));
    CHECK_THAT(nrrd_msg, Catch::StartsWith("cannot write '" + (dir / "out.nrrd") + "'"));
    CHECK(read_file(dir / "out.vdb") == "old contents");
    CHECK(read_file(dir / "out.nrrd") == "old contents");
    CHECK(dir.entries() == 2);
}

TEST_CASE("check_writable and check_readable fail early with the path and the reason", "[io]") {
    TempDir dir;
    CHECK_THAT(message_of([&] { check_writable(dir / "no/x.vdb"); }),
               Catch::Equals("cannot write '" + (dir / "no/x.vdb") + "': No such file or directory (folder '" +
                             (dir / "no") + "')"));
    CHECK_THAT(message_of([&] { check_writable(dir.path); }), Catch::Contains("Is a directory"));
    CHECK_NOTHROW(check_writable(dir / "fine.vdb"));
    CHECK_THROWS_AS(write_vdb(random_bits_volume(LatticeKind::CC, "3", 0, 11), dir / "no/x.vdb"), Error);
    CHECK_THAT(message_of([&] { read_volume(dir / "x.nrrd"); }),
               Catch::Equals("cannot read '" + (dir / "x.nrrd") + "': No such file or directory"));
    write_file(dir / "x.png", "not a volume");
    CHECK_THAT(message_of([&] { read_volume(dir / "x.png"); }), Catch::Contains(".vdb, .nrrd, .nhdr"));
}

TEST_CASE("read_volume dispatches by content before extension", "[io]") {
    TempDir dir;
    write_vdb(random_bits_volume(LatticeKind::CC, "3", 0, 12), dir / "really-a-vdb.nrrd");
    CHECK(read_volume(dir / "really-a-vdb.nrrd").spec.size == std::array<int, 3>{3, 3, 3});
    write_file(dir / "really-a-nrrd.vdb",
               std::string(kRampHeader) + "encoding: raw\nendian: little\n\n" + floats_le(kRamp));
    CHECK(read_volume(dir / "really-a-nrrd.vdb").coset[0] == kRamp);
}

TEST_CASE("check_finite reports NaN and Inf with the first position", "[io]") {
    Volume v(parse_lattice_size(LatticeKind::BCC, "4x4x6", Box{}, 1));
    CHECK_NOTHROW(check_finite(v, "v.vdb"));
    v.at(1, 2, 3, 1) = std::numeric_limits<float>::quiet_NaN();
    v.at(1, 3, 3, 1) = -std::numeric_limits<float>::infinity();
    v.at(0, -1, 0, 0) = std::numeric_limits<float>::infinity();
    CHECK_THAT(message_of([&] { check_finite(v, "v.vdb"); }),
               Catch::Equals("v.vdb: 3 non-finite samples (first +Inf at coset 0 index (-1,0,0)); expected finite "
                             "data (use --allow-nonfinite to accept)"));
    v.at(0, -1, 0, 0) = 0;
    v.at(1, 3, 3, 1) = 0;
    CHECK_THAT(message_of([&] { check_finite(v, "v.vdb"); }),
               Catch::StartsWith("v.vdb: 1 non-finite sample (first NaN at coset 1 index (2,3,1))"));
}
