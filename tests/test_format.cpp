// The format table (io/format.h): every row's writer and reader agree, the lattices a row
// says it holds are the ones write_volume takes, names match case-insensitively, and the
// text listing formats comes from the rows.
#include "cli_helpers.h"
#include "test_helpers.h"

#include <bccvol/io/format.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <functional>

using namespace bcc;
using bcc::test::TempDir;

namespace {

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper((unsigned char)c));
    return s;
}

Volume sample_volume(LatticeKind k) {
    Volume v = test::random_volume(k, k == LatticeKind::CC ? "5x4x3" : "3x4x6", 1, 7);
    v.holds = Holds::samples();
    return v;
}

}  // namespace

TEST_CASE("format table: each writer's files read back as written, for every lattice it holds", "[io][format]") {
    TempDir t;
    int written = 0;
    for (const VolumeFormat& f : volume_formats()) {
        if (!f.write) continue;
        INFO(f.name);
        REQUIRE(std::find(f.extensions.begin(), f.extensions.end(), f.write_extension) != f.extensions.end());
        for (LatticeKind k : {LatticeKind::CC, LatticeKind::BCC}) {
            const Volume v = sample_volume(k);
            const std::string path = t / (std::string("v-") + to_string(k) + f.write_extension);
            if (!f.holds(k)) {
                CHECK_THROWS_AS(write_volume(v, path), UsageError);
                CHECK_FALSE(t.has(path.substr(t.path.size() + 1)));
                continue;
            }
            write_volume(v, path);
            ++written;
            CHECK(format_by_content(path) == (f.magic.empty() && !f.detect ? nullptr : &f));
            const Volume back = read_volume(path);
            CHECK(back.spec.kind == k);
            CHECK(back.spec.stored_dims() == v.spec.stored_dims());
            for (int c = 0; c < v.spec.coset_count(); ++c) CHECK(back.coset[c] == v.coset[c]);
        }
    }
    CHECK(written >= 4);  // VDB: cc and bcc, NRRD and NIfTI: cc
}

TEST_CASE("format table: names match case-insensitively, on reading and on writing", "[io][format]") {
    TempDir t;
    for (const VolumeFormat& f : volume_formats()) {
        for (const std::string& e : f.extensions) {
            CHECK(format_by_extension("a" + e, false) == &f);
            CHECK(format_by_extension("a" + upper(e), false) == &f);
        }
        if (f.write) CHECK(format_by_extension("DIR/A" + upper(f.write_extension), true) == &f);
    }
    CHECK(format_by_extension("x.nhdr", true) == nullptr);  // read only: the writer attaches its header
    CHECK(format_by_extension("x.png", false) == nullptr);
    const Volume v = sample_volume(LatticeKind::CC);
    write_volume(v, t / "UPPER.NRRD");
    CHECK(read_volume(t / "UPPER.NRRD").coset[0] == v.coset[0]);
    CHECK(format_by_content(t / "UPPER.NRRD") == format_by_extension("x.nrrd", false));
}

TEST_CASE("image formats: a table, names matched case-insensitively", "[io][format][image]") {
    for (const ImageFormat& f : image_formats())
        for (const std::string& e : f.extensions) {
            std::string upper = "x" + e;
            for (char& ch : upper) ch = char(std::toupper((unsigned char)ch));
            INFO(upper);
            REQUIRE(image_format_by_extension("x" + e) == &f);
            CHECK(image_format_by_extension(upper) == &f);
            CHECK(check_image_name(upper, "-o") == f.kind);
            CHECK(image_format_by_extension(e) == nullptr);  // a suffix alone names no file
        }
    CHECK(image_format_by_extension("x.png.tif") == nullptr);
    CHECK_THROWS_WITH(check_image_name("x.tif", "-o"), "-o 'x.tif': expected a .png or .exr file name");
    CHECK_THROWS_WITH(check_image_name("x.EXR", "--output", {ImageKind::Png}),
                      "--output 'x.EXR': expected a .png file name");
}

TEST_CASE("format table: output names are refused with the formats that hold the lattice", "[io][format]") {
    for (LatticeKind k : {LatticeKind::CC, LatticeKind::BCC}) {
        for (const VolumeFormat& f : volume_formats()) {
            if (!f.write) continue;
            INFO(f.name << " " << to_string(k));
            const std::string name = "out" + upper(f.write_extension);
            if (f.holds(k)) {
                CHECK_NOTHROW(check_volume_name(name, k));
                continue;
            }
            const std::string m = message_of([&] { check_volume_name(name, k); });
            CHECK_THAT(m, Catch::Contains(std::string(f.name) + " cannot hold " + to_string(k)));
            CHECK_THAT(m, Catch::Contains(writable_formats_for(k)));
        }
        const std::string m = message_of([&] { check_volume_name("out.png", k); });
        for (const VolumeFormat& f : volume_formats())
            if (f.write && f.holds(k)) CHECK_THAT(m, Catch::Contains(f.write_extension));
    }
    CHECK_THROWS_AS(check_volume_name("x.nhdr", LatticeKind::CC), UsageError);
}

TEST_CASE("format table: help text lists every row", "[io][format]") {
    const std::string in = readable_formats(false), in_raw = readable_formats(true), out = writable_formats();
    for (const VolumeFormat& f : volume_formats()) {
        INFO(f.name);
        for (const std::string& e : f.extensions) CHECK_THAT(in, Catch::Contains(e));
        if (f.needs_layout) {
            CHECK_THAT(in_raw, Catch::Contains(f.layout_help));
            CHECK_THAT(in, !Catch::Contains(f.layout_help));
        }
        if (!f.write) continue;
        CHECK_THAT(out, Catch::Contains(f.write_extension));
        for (LatticeKind k : {LatticeKind::CC, LatticeKind::BCC}) {
            CHECK((writable_formats_for(k).find(f.write_extension) != std::string::npos) == f.holds(k));
            // A format limited to some lattices says which.
            if (!f.holds(LatticeKind::CC) || !f.holds(LatticeKind::BCC))
                CHECK((out.find(f.write_extension + " for " + to_string(k)) != std::string::npos) == f.holds(k));
        }
    }
}

TEST_CASE("format table: raw data is read only through an explicit layout", "[io][format]") {
    TempDir t;
    const VolumeFormat& raw = layout_format();
    CHECK(raw.needs_layout);
    CHECK(raw.write == nullptr);
    CHECK(raw.extensions.empty());
    CHECK(raw.magic.empty());
    std::string bytes(3 * 2 * 2, '\0');
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = char(i);
    std::ofstream(t / "x.vdb", std::ios::binary) << bytes;  // the name does not matter with a layout
    const RawLayout layout = parse_raw_layout("3x2x2", "uint8", "1", "");
    const Volume v = read_volume(t / "x.vdb", &layout);
    CHECK(v.coset[0][5] == 5.0f);
    CHECK_THAT(message_of([&] { read_volume(t / "x.dat"); }), Catch::Contains("cannot read"));
    std::ofstream(t / "x.dat", std::ios::binary) << bytes;
    CHECK_THAT(message_of([&] { read_volume(t / "x.dat"); }),
               Catch::Contains(readable_formats(false)) && Catch::Contains(raw.layout_help));
}
