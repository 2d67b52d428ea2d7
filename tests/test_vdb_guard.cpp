// Hostile VDB files (issue 11): the guarded reader's child contains OpenVDB's crashes,
// sizes are checked before anything is allocated, and every refusal is one line, fast and
// small. The files are made here, with OpenVDB, from what bccvol writes; the crash
// reproducers found by flipping single bytes are fixtures in tests/fuzz/regressions/vdb/.
#include "file_helpers.h"
#include "cli_helpers.h"
#include "hostile_helpers.h"

#include <bccvol/io/vdb_file.h>
#include <bccvol/io/vdb_guard.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/util/error.h>
#include <bccvol/util/json.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/options.h>

#include <catch2/catch.hpp>
#include <openvdb/openvdb.h>

#include <chrono>
#include <climits>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>

using namespace bcc;
using bcc::test::message_of;
using bcc::test::write_bytes;
using bcc::test::TempDir;
using bcc::test::check_refused;

namespace {

std::string read_bytes(const std::string& path) { return bcc::test::slurp(path); }

// A length-prefixed string of a VDB file (u32 length, the bytes) replaced by another of
// any length: how an edited or hostile file says something else.
void replace_vdb_string(const std::string& path, const std::string& from, const std::string& to) {
    auto prefixed = [](const std::string& s) {
        const std::uint32_t n = std::uint32_t(s.size());
        return std::string(reinterpret_cast<const char*>(&n), 4) + s;
    };
    std::string bytes = read_bytes(path);
    const std::size_t at = bytes.find(prefixed(from));
    REQUIRE(at != std::string::npos);
    bytes.replace(at, from.size() + 4, prefixed(to));
    write_bytes(path, bytes);
}

// A FloatGrid file written by OpenVDB itself, as another tool would.
void write_openvdb(const std::string& path, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& meta = {}) {
    openvdb::initialize();
    openvdb::io::File f(path);
    f.setGridStatsMetadataEnabled(false);  // its statistics overflow int32 for the extreme boxes below
    f.write(grids, meta);
    f.close();
}

openvdb::FloatGrid::Ptr grid_with(const std::string& name, const std::vector<openvdb::Coord>& on, float value = 1.0f) {
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName(name);
    auto acc = g->getAccessor();
    for (const auto& c : on) acc.setValueOn(c, value);
    return g;
}

const std::string kFixtures = std::string(BCCVOL_SOURCE_DIR) + "/tests/fuzz/regressions/vdb";

std::vector<std::string> fixtures() {
    std::vector<std::string> v;
    for (const auto& e : std::filesystem::directory_iterator(kFixtures))
        if (e.path().extension() == ".vdb") v.push_back(e.path().string());
    std::sort(v.begin(), v.end());
    return v;
}

// The options as they are, with this memory budget or densify: for a ScopedOptions, which puts
// back what was there, so that no test leaves its options to the next.
LibraryOptions with_budget(std::uint64_t b) {
    LibraryOptions o = options();
    o.max_memory = b;
    return o;
}
LibraryOptions with_densify() {
    LibraryOptions o = options();
    o.vdb_densify = true;
    return o;
}

Volume small_volume(LatticeKind kind, const std::string& size, int pad = 0) {
    Volume v(parse_lattice_size(kind, size, Box{}, pad));
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (std::size_t i = 0; i < v.coset[c].size(); ++i) v.coset[c][i] = float(i % 7) - 2.5f * float(c);
    v.holds = Holds::samples();
    return v;
}

}  // namespace

// ---- the guard ----

TEST_CASE("vdb guard: OpenVDB's crashes on damaged files are one error, not a dead process", "[vdb][guard]") {
    const auto files = fixtures();
    REQUIRE(files.size() >= 3);
    TempDir t;
    for (const auto& f : files) {
        INFO(f);
        // In this process: without the guard the first of these aborts the test binary.
        const std::string msg = message_of([&] { read_vdb(f); });
        CHECK_THAT(msg, Catch::Contains(f) && Catch::Contains("damaged"));
        CHECK(msg.find('\n') == std::string::npos);
        check_refused(t, {"info", f}, "damaged OpenVDB file");
    }
}

TEST_CASE("vdb guard: a crash reports the signal and the reader's last words", "[vdb][guard]") {
    // The fixtures named *sigabrt* make Debian's OpenVDB 10.0.1 overrun a heap buffer.
    int seen = 0;
    for (const auto& f : fixtures()) {
        if (f.find("sigabrt") == std::string::npos) continue;
        ++seen;
        const std::string msg = message_of([&] { read_vdb(f); });
        INFO(msg);
        CHECK_THAT(msg, Catch::Contains(": damaged OpenVDB file (the reader died: SIGABRT"));
    }
    CHECK(seen >= 2);
}

namespace {

// A fake reader: a shell script standing in for bccvol-vdb-reader, to show that the parent
// trusts nothing the child sends.
std::string fake_reader(const TempDir& t, const std::string& name, const std::string& body) {
    const std::string p = t / name;
    write_bytes(p, "#!/bin/bash\n" + body + "\n");
    REQUIRE(::chmod(p.c_str(), 0755) == 0);
    return p;
}

// printf text for a little-endian u32/i32.
std::string u32(std::uint32_t v) {
    char b[32];
    std::snprintf(b, sizeof b, "\\x%02x\\x%02x\\x%02x\\x%02x", v & 0xff, (v >> 8) & 0xff, (v >> 16) & 0xff, v >> 24);
    return b;
}

std::string f64(double d) {
    unsigned char c[8];
    std::memcpy(c, &d, 8);
    std::string s;
    char b[8];
    for (unsigned char x : c) {
        std::snprintf(b, sizeof b, "\\x%02x", x);
        s += b;
    }
    return s;
}

// The header of a CC volume of the given size, box [-1,1]^3, pad 0, no metadata.
std::string header(int nx, int ny, int nz) {
    std::string h = "BCCVDB1\\x00" + u32(0) + u32(0) + u32(std::uint32_t(nx)) + u32(std::uint32_t(ny)) +
                    u32(std::uint32_t(nz));
    for (double x : {-1.0, -1.0, -1.0, 1.0, 1.0, 1.0}) h += f64(x);
    return h + u32(0) + u32(0);
}

Volume guarded(const std::string& file, const std::string& reader, double seconds = 5) {
    VdbGuard g;
    g.reader = reader;
    g.seconds = seconds;
    return read_vdb_guarded(file, g);
}

}  // namespace

TEST_CASE("vdb guard: the parent trusts no size, length or byte count of the child", "[vdb][guard]") {
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "2x2x2"), t / "any.vdb");
    const std::string file = t / "any.vdb";
    auto msg_for = [&](const std::string& name, const std::string& body, double seconds = 5) {
        return message_of([&] { guarded(file, fake_reader(t, name, body), seconds); });
    };
    // A working fake first: the protocol as the tests write it is the real one.
    std::string eight_floats;
    for (int i = 0; i < 8; ++i) eight_floats += f64(0).substr(0, 16);  // 4 zero bytes each
    const Volume ok = guarded(file, fake_reader(t, "ok", "printf '" + header(2, 2, 2) + eight_floats + "BCCEND1\\x00' >&3"));
    CHECK(ok.spec.size == std::array<int, 3>{2, 2, 2});

    // A claimed size beyond the budget is refused before the samples are allocated.
    CHECK_THAT(msg_for("huge", "printf '" + header(1000000, 1000000, 1000000) + "' >&3; sleep 5"),
               Catch::Contains(file) && Catch::Contains("needs") && Catch::Contains("--max-memory is"));
    // Sizes no lattice has.
    CHECK_THAT(msg_for("negative", "printf '" + header(-2, 2, 2) + "' >&3"),
               Catch::Contains("expected at least 2 samples per axis, given -2x2x2"));
    // Fewer samples than announced, then a clean exit.
    CHECK_THAT(msg_for("short", "printf '" + header(2, 2, 2) + "\\x00\\x00\\x00\\x00' >&3"),
               Catch::Contains(file + ": the OpenVDB reader failed (its output ended early"));
    // More than announced.
    CHECK_THAT(msg_for("long", "printf '" + header(2, 2, 2) + eight_floats + "BCCEND1\\x00junk' >&3"),
               Catch::Contains("malformed output: more output than announced"));
    // Not the protocol at all.
    CHECK_THAT(msg_for("garbage", "printf 'hello world' >&3"), Catch::Contains("malformed output: no greeting"));
    // A metadata length beyond the cap.
    CHECK_THAT(msg_for("metalen", "printf 'BCCVDB1\\x00" + u32(1) + u32(0xffffffffu) + "' >&3"),
               Catch::Contains("malformed output: a message of 4294967295 bytes"));
    // The child's message is one line of ours, whatever bytes it holds.
    const std::string two = msg_for("lines", "printf 'BCCVDB1\\x00" + u32(1) + u32(11) + "line\\none\\r\\x1b[' >&3");
    CHECK(two == "line one  [");
    // A signal, with a megabyte of stderr first (the parent drains it, never deadlocks).
    CHECK_THAT(msg_for("segv", "head -c 1000000 /dev/zero | tr '\\0' x >&2; printf '\\nlast words\\n' >&2; kill -SEGV $$"),
               Catch::Contains(file + ": damaged OpenVDB file (the reader died: SIGSEGV, 'last words')"));
    // Under a budget below what the file could need, a crash may be the memory limit: said.
    write_bytes(t / "big.bin", std::string(64 * 1024, 'x'));
    {
        const ScopedOptions b(with_budget(std::uint64_t(1) << 20));
        CHECK_THAT(message_of([&] { guarded(t / "big.bin", fake_reader(t, "oom", "kill -SEGV $$")); }),
                   Catch::Contains("big.bin: damaged OpenVDB file, or one that needs more memory than the reader may "
                                   "use (--max-memory is 1.0 MiB; the reader died: SIGSEGV)"));
    }
    // An exit status.
    CHECK_THAT(msg_for("exit", "echo oops >&2; exit 7"), Catch::Contains("it exited with status 7, 'oops'"));
    // The time limit.
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_THAT(msg_for("hang", "exec sleep 30", 0.5), Catch::Contains("ran past its time limit of 0.5 s"));
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);
    // No reader at all.
    CHECK_THAT(message_of([&] { guarded(file, t / "missing"); }), Catch::Contains("cannot start the OpenVDB reader"));
}

TEST_CASE("vdb guard: output over a cap stops the reader at once, naming the cap", "[vdb][guard][hostile]") {
    // Issue 17: receive() threw at its cap while the child blocked on the full pipe, and
    // failure() waited for it: 60 s, then a message about the time limit.
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "2x2x2"), t / "any.vdb");
    const std::string h = header(2, 2, 2);
    const std::string over = h.substr(0, h.size() - 16) + u32(70000);  // the metadata count
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = message_of(
        [&] { guarded(t / "any.vdb", fake_reader(t, "meta", "printf '" + over + "' >&3; exec cat /dev/zero >&3"), 30); });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK_THAT(m, Catch::Contains("malformed output: 70000 metadata entries"));
    CHECK(s < 5);
}

TEST_CASE("vdb guard: no descriptor for the pipes is one line, not a damaged file", "[vdb][guard][hostile][cli]") {
    // Issue 17: under a low open-files limit fcntl's -1 became the child's pipe.
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "2x2x2"), t / "any.vdb");
    const std::string cmd = "ulimit -n 10; exec " + std::string(BCCVOL_BINARY) + " info " + t / "any.vdb" +
                            " >/dev/null 2>" + t / "err";
    const int st = std::system(("bash -c '" + cmd + "'").c_str());
    const std::string err = bcc::test::slurp(t / "err");
    INFO(err);
    CHECK((WIFEXITED(st) && WEXITSTATUS(st) == 1));
    CHECK(bcc::test::lines(err) == 1);
    CHECK_THAT(err, Catch::Contains("cannot start the OpenVDB reader: no file descriptor for its pipes"));
}

TEST_CASE("vdb guard: the reader is found next to the program and refuses to run by hand", "[vdb][guard]") {
    const std::string r = vdb_reader_path();
    CHECK(r.size() > 18);
    CHECK(r.substr(r.size() - 18) == "/bccvol-vdb-reader");
    TempDir t;
    // With a pipe on fd 3 but without the protocol argument it writes nothing there.
    const std::string out = t / "fd3";
    const int st = std::system(("'" + r + "' x.vdb 2>'" + (t / "err") + "' 3>'" + out + "'").c_str());
    CHECK(WEXITSTATUS(st) == 2);
    CHECK_THAT(read_bytes(t / "err"), Catch::Contains("not for use by hand"));
    CHECK(read_bytes(out).empty());
}

// ---- validate before allocating ----

TEST_CASE("vdb: a file claiming a size its grids do not have fails at once", "[vdb]") {
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "8x8x8"), t / "bomb.vdb");
    replace_vdb_string(t / "bomb.vdb", "8x8x8", "1000x1000x2000");
    CHECK(read_bytes(t / "bomb.vdb").size() < 20000);
    const std::string msg = message_of([&] { read_vdb(t / "bomb.vdb"); });
    CHECK_THAT(msg, Catch::Contains("expected 2000000000 active voxels over [0,0,0]..[999,999,1999]") &&
                        Catch::Contains("found 512 over [0,0,0]..[7,7,7]"));
    check_refused(t, {"info", t / "bomb.vdb"}, "expected 2000000000 active voxels");
}

TEST_CASE("vdb: a damaged length field fails at once, not after gigabytes", "[vdb][guard]") {
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "8x8x8"), t / "len.vdb");
    // bccvol:coefficients' value, "samples", now claims 3 GiB: OpenVDB allocates that much
    // before it finds the file too short. The reader's child may allocate only what a file
    // of this size can need.
    std::string bytes = read_bytes(t / "len.vdb");
    const std::string v = std::string("\x07\0\0\0", 4) + "samples";
    const std::size_t at = bytes.find(v);
    REQUIRE(at != std::string::npos);
    bytes[at + 3] = '\xc0';
    write_bytes(t / "len.vdb", bytes);
    check_refused(t, {"info", t / "len.vdb"}, "damaged OpenVDB file (it asks for more than the");
}

TEST_CASE("vdb: a grid whose tiles do hold the claimed size meets the memory budget first", "[vdb]") {
    TempDir t;
    // One active tile of 4096^3 voxels: a few KiB of file, 512 GiB as a dense volume.
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName("density");
    g->tree().addTile(3, openvdb::Coord(0), 1.0f, true);
    write_openvdb(t / "tile.vdb", {g});
    CHECK(read_bytes(t / "tile.vdb").size() < 100000);
    CHECK_THAT(message_of([&] { read_vdb(t / "tile.vdb"); }),
               Catch::Contains("needs 512 GiB") && Catch::Contains("--max-memory is"));
    check_refused(t, {"info", t / "tile.vdb"}, "needs 512 GiB");
    // The same as a bccvol file claiming 4096^3.
    openvdb::MetaMap m;
    m.insertMeta("bccvol:lattice", openvdb::StringMetadata("cc"));
    m.insertMeta("bccvol:size", openvdb::StringMetadata("4096x4096x4096"));
    m.insertMeta("bccvol:box", openvdb::StringMetadata("-1 -1 -1 1 1 1"));
    m.insertMeta("bccvol:pad", openvdb::Int32Metadata(0));
    g->setName("cc");
    g->setTransform(openvdb::math::Transform::createLinearTransform(2.0 / 4095));
    g->transform().postTranslate(openvdb::Vec3d(-1));
    write_openvdb(t / "tile-bccvol.vdb", {g}, m);
    check_refused(t, {"info", t / "tile-bccvol.vdb"}, "needs 512 GiB");
}

TEST_CASE("vdb: a sparse foreign grid is refused with its fill fraction, or read with --densify", "[vdb]") {
    TempDir t;
    // Two active voxels far apart: today's dense read would be 1260^3 floats (7.4 GiB).
    write_openvdb(t / "sparse.vdb", {grid_with("density", {openvdb::Coord(0), openvdb::Coord(1259)})});
    CHECK(read_bytes(t / "sparse.vdb").size() < 20000);
    const std::string msg = message_of([&] { read_vdb(t / "sparse.vdb"); });
    CHECK_THAT(msg, Catch::Contains("grid 'density': its 2 active voxels fill 1e-09 of their bounding box "
                                    "[0,0,0]..[1259,1259,1259] (1260x1260x1260)") &&
                        Catch::Contains("or --densify"));
    check_refused(t, {"info", t / "sparse.vdb"}, "fill 1e-09 of their bounding box");
    check_refused(t, {"resample", t / "sparse.vdb", "--lattice", "cc", "--size", "8", "-o", t / "out.vdb"},
                  "fill 1e-09");
    // --densify reads it if the budget allows, and says what it would need when not.
    check_refused(t, {"info", "--densify", "--max-memory", "64M", t / "sparse.vdb"}, "--max-memory is 64 MiB");
    // A small sparse grid: 2 of 64 voxels, refused, then read densely with the background.
    write_openvdb(t / "small.vdb", {grid_with("d", {openvdb::Coord(0), openvdb::Coord(3)}, 5.0f)});
    CHECK_THAT(message_of([&] { read_vdb(t / "small.vdb"); }), Catch::Contains("fill 0.031"));
    Volume v;
    {
        const ScopedOptions densify(with_densify());
        CHECK_NOTHROW(v = read_vdb(t / "small.vdb"));
    }
    CHECK(v.spec.size == std::array<int, 3>{4, 4, 4});
    CHECK(v.at(0, 0, 0, 0) == 5.0f);
    CHECK(v.at(0, 3, 3, 3) == 5.0f);
    CHECK(v.at(0, 1, 2, 3) == 0.0f);
    const bcc::test::Run r = bcc::test::bccvol(t, "info --densify " + (t / "small.vdb"));
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    // At 1/16 exactly a grid is dense enough: 4 of 64.
    write_openvdb(t / "edge.vdb",
                  {grid_with("d", {openvdb::Coord(0), openvdb::Coord(3), openvdb::Coord(1, 2, 3), openvdb::Coord(2)})});
    CHECK_NOTHROW(read_vdb(t / "edge.vdb"));
}

TEST_CASE("vdb: the reader's slabs put every voxel of an unaligned foreign box in its place", "[vdb][guard]") {
    TempDir t;
    // z from 3 to 23: slabs end at the leaf boundaries 8, 16 and 24, not at multiples of 8
    // of the stored index.
    auto g = openvdb::FloatGrid::create(-7.0f);
    g->setName("d");
    auto acc = g->getAccessor();
    auto value = [](int i, int j, int k) { return float(i * 10000 + j * 100 + k); };
    for (int k = 3; k <= 23; ++k)
        for (int j = -2; j <= 3; ++j)
            for (int i = 5; i <= 9; ++i) acc.setValueOn(openvdb::Coord(i, j, k), value(i, j, k));
    write_openvdb(t / "block.vdb", {g});
    const Volume v = read_vdb(t / "block.vdb");
    REQUIRE(v.spec.size == std::array<int, 3>{5, 6, 21});
    int wrong = 0;
    for (int k = 0; k < 21; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 5; ++i) wrong += v.at(0, i, j, k) != value(i + 5, j - 2, k + 3);
    CHECK(wrong == 0);
    CHECK(v.meta.at("bccvol:source") == "vdb:" + (t / "block.vdb") + ":d");
}

TEST_CASE("vdb: two grids of one name are refused, naming it", "[vdb]") {
    TempDir t;
    openvdb::MetaMap m;
    m.insertMeta("bccvol:lattice", openvdb::StringMetadata("cc"));
    m.insertMeta("bccvol:size", openvdb::StringMetadata("2x2x2"));
    m.insertMeta("bccvol:box", openvdb::StringMetadata("0 0 0 1 1 1"));
    m.insertMeta("bccvol:pad", openvdb::Int32Metadata(0));
    std::vector<openvdb::Coord> box;
    for (int i = 0; i < 8; ++i) box.emplace_back(i & 1, (i >> 1) & 1, i >> 2);
    write_openvdb(t / "two.vdb", {grid_with("cc", box, 1.0f), grid_with("cc", box, 2.0f)}, m);
    CHECK_THAT(message_of([&] { read_vdb(t / "two.vdb"); }), Catch::Contains("two grids named 'cc'"));
    check_refused(t, {"info", t / "two.vdb"}, "two grids named 'cc'");
    // A foreign file too: which grid is "the first FloatGrid" must not depend on the writer.
    write_openvdb(t / "two-foreign.vdb", {grid_with("d", box), grid_with("d", box)});
    CHECK_THAT(message_of([&] { read_vdb(t / "two-foreign.vdb"); }), Catch::Contains("two grids named 'd'"));
}

TEST_CASE("vdb: coordinates at the ends of the 32-bit range give the right numbers", "[vdb]") {
    TempDir t;
    // Active voxels at INT_MIN and INT_MAX on x: OpenVDB's bbox.dim() overflows to -2.
    write_openvdb(t / "ends.vdb", {grid_with("d", {openvdb::Coord(INT_MIN, 0, 0), openvdb::Coord(INT_MAX, 1, 1)})});
    const std::string msg = message_of([&] { read_vdb(t / "ends.vdb"); });
    CHECK_THAT(msg, Catch::Contains("[-2147483648,0,0]..[2147483647,1,1] (4294967296x2x2)"));
    CHECK(msg.find("-2x") == std::string::npos);
    check_refused(t, {"info", t / "ends.vdb"}, "4294967296x2x2");
    {
        const ScopedOptions densify(with_densify());
        CHECK_THAT(message_of([&] { read_vdb(t / "ends.vdb"); }),
                   Catch::Contains("expected at most 1000000 voxels per axis, found an active bounding box of 4294967296x2x2"));
    }
    // OpenVDB's dense copy steps past INT_MAX (and never ends): a block that touches the
    // last root tile is refused, one just inside is read as the 3x2x2 volume it is.
    auto block_at = [](int x0) {
        std::vector<openvdb::Coord> b;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 2; ++j)
                for (int k = 0; k < 2; ++k) b.emplace_back(x0 + i, j, -k);
        return grid_with("d", b, 3.0f);
    };
    write_openvdb(t / "top.vdb", {block_at(INT_MAX - 2)});
    check_refused(t, {"info", t / "top.vdb"}, "found active voxels over [2147483645,0,-1]..[2147483647,1,0]");
    write_openvdb(t / "inside.vdb", {block_at(INT_MAX - 4096 - 2)});
    Volume v;
    CHECK_NOTHROW(v = read_vdb(t / "inside.vdb"));
    CHECK(v.spec.size == std::array<int, 3>{3, 2, 2});
    CHECK(v.coset[0] == std::vector<float>(12, 3.0f));
    write_openvdb(t / "bottom.vdb", {block_at(INT_MIN + 4096)});
    CHECK_NOTHROW(v = read_vdb(t / "bottom.vdb"));
    CHECK(v.coset[0] == std::vector<float>(12, 3.0f));
}

TEST_CASE("vdb: a valid file over the budget is refused before the dense read", "[vdb]") {
    TempDir t;
    write_vdb(small_volume(LatticeKind::BCC, "64x64x128"), t / "big.vdb");  // 4 MiB as a volume
    {
        const ScopedOptions b(with_budget(std::uint64_t(2) << 20));
        CHECK_THAT(message_of([&] { read_vdb(t / "big.vdb"); }),
                   Catch::Contains("bcc size 64x64x128: needs 4.0 MiB") && Catch::Contains("--max-memory is 2.0 MiB"));
    }
    CHECK_NOTHROW(read_vdb(t / "big.vdb"));
    check_refused(t, {"info", "--max-memory", "2M", t / "big.vdb"}, "--max-memory is 2.0 MiB");
    CHECK(bcc::test::bccvol(t, "info " + (t / "big.vdb") + " --max-memory 64M").code == 0);
}

// ---- smaller ----

TEST_CASE("vdb: OpenVDB's warnings never reach stderr before the error line", "[vdb]") {
    TempDir t;
    write_vdb(small_volume(LatticeKind::CC, "8x8x8"), t / "w.vdb");
    std::string bytes = read_bytes(t / "w.vdb");
    // The tree's buffer count, the first int32 of its topology, right after the transform
    // (a UniformScaleTranslateMap or ScaleTranslateMap: six Vec3d either way).
    std::size_t count = std::string::npos;
    for (const std::string map : {"UniformScaleTranslateMap", "ScaleTranslateMap"}) {
        const std::uint32_t n = std::uint32_t(map.size());
        const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&n), 4) + map);
        if (at != std::string::npos) count = at + 4 + map.size() + 6 * 3 * 8;
    }
    REQUIRE(count != std::string::npos);
    REQUIRE(bytes.substr(count, 4) == std::string("\x01\0\0\0", 4));
    bytes[count] = 2;
    write_bytes(t / "w.vdb", bytes);
    // OpenVDB prints "multi-buffer trees are no longer supported" here; bccvol does not.
    const bcc::test::Run r = bcc::test::bccvol(t, "info " + (t / "w.vdb"));
    INFO(r.err);
    CHECK(r.err.find("multi-buffer") == std::string::npos);
    CHECK(r.err.find("WARNING") == std::string::npos);
    CHECK(bcc::test::lines(r.err) <= 1);
    // And the damaged files' crashes print nothing of OpenVDB's or glibc's but the one line.
    for (const auto& f : fixtures()) {
        const bcc::test::Run d = bcc::test::bccvol(t, "info " + f);
        CHECK(bcc::test::lines(d.err) == 1);
        CHECK(d.err.rfind("bccvol: error: ", 0) == 0);
    }
}

TEST_CASE("json: any bytes make valid JSON", "[json]") {
    using J = JsonObject;
    CHECK(J::quote("plain") == "\"plain\"");
    CHECK(J::quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
    CHECK(J::quote(std::string("\x01\n\x1f\x7f", 4)) == "\"\\u0001\\u000a\\u001f\\u007f\"");
    CHECK(J::quote(std::string("\0", 1)) == "\"\\u0000\"");
    // Well-formed UTF-8 of 2, 3 and 4 bytes is kept as it is.
    CHECK(J::quote("\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80") == "\"\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
    CHECK(J::quote("\xef\xbf\xbf\xf4\x8f\xbf\xbf") == "\"\xef\xbf\xbf\xf4\x8f\xbf\xbf\"");
    // Every byte that does not start a well-formed sequence becomes U+FFFD.
    CHECK(J::quote("caf\xe9") == "\"caf\\ufffd\"");                  // Latin-1
    CHECK(J::quote("\x80\xbf") == "\"\\ufffd\\ufffd\"");             // stray continuation bytes
    CHECK(J::quote("\xc0\xaf") == "\"\\ufffd\\ufffd\"");             // overlong '/'
    CHECK(J::quote("\xe0\x80\xaf") == "\"\\ufffd\\ufffd\\ufffd\"");  // overlong, 3 bytes
    CHECK(J::quote("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate
    CHECK(J::quote("\xf4\x90\x80\x80") == "\"\\ufffd\\ufffd\\ufffd\\ufffd\"");  // beyond U+10FFFF
    CHECK(J::quote("\xf5") == "\"\\ufffd\"");
    CHECK(J::quote("\xe2\x82") == "\"\\ufffd\\ufffd\"");  // cut at the end
    CHECK(J::quote("\xe2\x82x") == "\"\\ufffd\\ufffdx\"");
    // Keys too.
    CHECK(J().add("k\xff", "v").str() == "{\"k\\ufffd\": \"v\"}");
}

TEST_CASE("cli: info --json is valid JSON for any metadata bytes", "[json][cli]") {
    if (std::system("python3 -c 'import json' 2>/dev/null") != 0) {
        WARN("skipped: python3 is missing");
        return;
    }
    TempDir t;
    Volume v = small_volume(LatticeKind::CC, "2x2x2");
    v.meta["latin1"] = "caf\xe9 \x01\x1b[31m\"quoted\"\\";
    v.meta["bytes"] = std::string("\x80\xff\xc0\xaf\xed\xa0\x80\0end", 11);
    v.meta["name\xe9"] = "utf8 \xc3\xa9";
    write_vdb(v, t / "m.vdb");
    const std::string json = t / "out.json";
    REQUIRE(std::system((std::string(BCCVOL_BINARY) + " info --json '" + (t / "m.vdb") + "' >'" + json + "'").c_str()) == 0);
    const std::string check =
        "python3 -c 'import json,sys; d=json.load(open(sys.argv[1],encoding=\"utf-8\",errors=\"strict\")); "
        "assert d[\"latin1\"]==\"caf\\ufffd \\u0001\\u001b[31m\\\"quoted\\\"\\\\\", d[\"latin1\"]; "
        "assert d[\"bytes\"]==\"\\ufffd\"*7+\"\\u0000end\", d[\"bytes\"]; "
        "assert d[\"name\\ufffd\"]==\"utf8 \\u00e9\"' '" + json + "'";
    CHECK(std::system(check.c_str()) == 0);
}

// ---- the memory budget ----

TEST_CASE("memory budget: sizes parse in binary units and absurd ones are usage errors", "[budget]") {
    CHECK(parse_memory_size("512M") == 512ull << 20);
    CHECK(parse_memory_size("512MiB") == 512ull << 20);
    CHECK(parse_memory_size("4g") == 4ull << 30);
    CHECK(parse_memory_size("3.5G") == 3584ull << 20);
    CHECK(parse_memory_size("2048k") == 2ull << 20);
    CHECK(parse_memory_size("1T") == 1ull << 40);
    CHECK(parse_memory_size("1e9") == 1000000000ull);
    for (const char* bad : {"", "G", "-1G", "0", "1000", "nan", "inf", "1e30", "4X", "4 G", "0.5k"}) {
        INFO(bad);
        CHECK_THROWS_AS(parse_memory_size(bad), UsageError);
        CHECK_THROWS_WITH(parse_memory_size(bad), Catch::Contains("expected a size such as 512M"));
    }
    CHECK(format_bytes(7.5 * (1 << 30)) == "7.5 GiB");
    CHECK(format_bytes(512.0 * (1 << 20)) == "512 MiB");
    CHECK(format_bytes(12) == "12 B");
}

TEST_CASE("memory budget: the default is 80% of the smallest limit, and --max-memory replaces it", "[budget]") {
    const std::uint64_t d = default_memory_budget();
    CHECK(d > 0);
    CHECK(memory_budget() == d);
    CHECK_THAT(memory_budget_text(), Catch::Contains("(the default: 80% of"));
    rlimit r{};
    REQUIRE(::getrlimit(RLIMIT_AS, &r) == 0);
    if (r.rlim_cur != RLIM_INFINITY) CHECK(d <= std::uint64_t(double(r.rlim_cur) * 0.8) + 1);
    const std::uint64_t phys = std::uint64_t(::sysconf(_SC_PHYS_PAGES)) * std::uint64_t(::sysconf(_SC_PAGESIZE));
    CHECK(d <= std::uint64_t(double(phys) * 0.8) + 1);
    {
        const ScopedOptions b(with_budget(std::uint64_t(3) << 30));
        CHECK(memory_budget() == std::uint64_t(3) << 30);
        CHECK(memory_budget_text() == "--max-memory is 3.0 GiB");
        CHECK_NOTHROW(require_memory(3.0 * (1 << 30), "x", "y"));
        CHECK_THROWS_WITH(require_memory(7.8 * (1 << 30), "resample", "two volumes"),
                          "resample: needs 7.8 GiB (two volumes), --max-memory is 3.0 GiB");
        CHECK_THROWS_AS(require_memory(std::nan(""), "x", "y"), Error);
        // Every volume and the prefilter's working copy are held to it.
        CHECK_THROWS_WITH(Volume(parse_lattice_size(LatticeKind::CC, "1000", Box{}, 0, false)),
                          Catch::Contains("cc size 1000x1000x1000: needs 7.5 GiB") &&
                              Catch::Contains("--max-memory is 3.0 GiB"));
        CHECK(max_samples_in_memory() == (std::uint64_t(3) << 30) / 8);
    }
    CHECK(memory_budget() == d);
}

TEST_CASE("memory budget: the cgroup limit is the smallest of the cgroup and its ancestors, v1 and v2", "[budget]") {
    TempDir t;
    auto put = [&](const std::string& rel, const std::string& text) {
        std::filesystem::create_directories(std::filesystem::path(t / rel).parent_path());
        write_bytes(t / rel, text);
    };
    // v2: the process in /a/b, limited at /a; "max" means none.
    put("v2/sys/a/b/memory.max", "max\n");
    put("v2/sys/a/memory.max", "1073741824\n");
    put("v2/cgroup", "0::/a/b\n");
    CHECK(cgroup_memory_limit(t / "v2/cgroup", t / "v2/sys") == 1073741824ull);
    put("v2/sys/a/b/memory.max", "536870912\n");
    CHECK(cgroup_memory_limit(t / "v2/cgroup", t / "v2/sys") == 536870912ull);
    // v1: the memory controller's line among others; the path is missing in this mount
    // namespace, so the mount's own file counts (v1's "no limit" is a huge number).
    put("v1/cgroup", "9:name=systemd:/\n4:memory,foo:/docker/abc\n0::/\n");
    put("v1/sys/memory/memory.limit_in_bytes", "9223372036854771712\n");
    CHECK(cgroup_memory_limit(t / "v1/cgroup", t / "v1/sys") == 9223372036854771712ull);
    put("v1/sys/memory/docker/memory.limit_in_bytes", "2147483648\n");
    CHECK(cgroup_memory_limit(t / "v1/cgroup", t / "v1/sys") == 2147483648ull);
    // Nothing readable: no limit.
    CHECK(cgroup_memory_limit(t / "none", t / "none") == 0);
    // And the real system: the default never exceeds 80% of what the cgroup says.
    const std::uint64_t real = cgroup_memory_limit("/proc/self/cgroup", "/sys/fs/cgroup");
    if (real) CHECK(default_memory_budget() <= std::uint64_t(double(real) * 0.8) + 1);
}

TEST_CASE("cli: --max-memory is one global option, before or after the command", "[budget][cli]") {
    TempDir t;
    using bcc::test::bccvol;
    const bcc::test::Run a = bccvol(t, "--max-memory 1M resample --function ml --lattice cc --size 64 -o " + (t / "a.vdb"));
    CHECK(a.code == 2);
    CHECK_THAT(a.err, Catch::Contains("cc size 64x64x64: needs 2.0 MiB") && Catch::Contains("--max-memory is 1.0 MiB"));
    CHECK(bcc::test::lines(a.err) == 1);
    const bcc::test::Run b = bccvol(t, "resample --function ml --lattice cc --size 64 -o " + (t / "a.vdb") + " --max-memory 1M");
    CHECK(b.err == a.err);
    CHECK(!t.has("a.vdb"));
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 64 -q -o " + (t / "a.vdb") + " --max-memory 16M").code == 0);
    // The prefilter's working copy counts too: 64^3 volume fits in 3 MiB, its double copy
    // does not (12.2 B a sample); the single one (8.2 B) does.
    const bcc::test::Run p = bccvol(t, "prefilter " + (t / "a.vdb") + " --kernel cc-tricubic --precision double -o " +
                                           (t / "p.vdb") + " --max-memory 3M");
    CHECK(p.code == 1);
    CHECK_THAT(p.err, Catch::Contains("prefilter 64x64x64: needs") && Catch::Contains("--max-memory is 3.0 MiB"));
    CHECK(!t.has("p.vdb"));
    // Periodic: the default clamp boundary also holds its extension (84^3 samples).
    CHECK(bccvol(t, "prefilter " + (t / "a.vdb") + " --kernel cc-tricubic --precision single --boundary periodic -q -o " +
                        (t / "p.vdb") + " --max-memory 3M").code == 0);
    for (const char* bad : {"0", "-5G", "nan", "lots", "1e400"}) {
        const bcc::test::Run r = bccvol(t, std::string("info --max-memory ") + bad + " " + (t / "a.vdb"));
        INFO(bad);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains("--max-memory: expected a size such as 512M"));
        CHECK(bcc::test::lines(r.err) == 1);
    }
}
