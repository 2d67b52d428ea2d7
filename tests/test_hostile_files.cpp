// Hostile NRRD and raw inputs (issue 11): every length a file declares is checked against
// the bytes it holds before anything is allocated; inputs and NRRD data files are regular
// files, decided without blocking; a data file stays in its header's folder unless
// --allow-external-data. Each refusal: exit 1 or 2, one line, within 2 s of CPU, under
// 200 MB, nothing left behind (check_refused).
#include "file_helpers.h"
#include "cli_helpers.h"
#include "hostile_helpers.h"
#include "fuzz/nifti_input.h"

#include <bccvol/io/input_file.h>
#include <bccvol/io/nifti.h>
#include <bccvol/io/nrrd.h>
#include <bccvol/io/raw.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/render/transfer_function.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <catch2/catch.hpp>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <sys/stat.h>
#include <unistd.h>

using namespace bcc;
using bcc::test::message_of;
using bcc::test::write_bytes;
using bcc::test::gzip;
using bcc::test::check_refused;
using bcc::test::TempDir;
using bcc::test::Run;
using bcc::test::bccvol;
using bcc::test::lines;

namespace {

const std::string kBigHeader = "NRRD0004\ntype: float\ndimension: 3\nsizes: 1000 1000 2000\nendian: little\n";

// A small valid detached pair: 2x2x2 uchar samples 0..7, header `name`.nhdr.
std::string small_header(const std::string& data_file, const std::string& extra = "") {
    return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n" + extra + "data file: " + data_file +
           "\n";
}

}  // namespace

TEST_CASE("hostile nrrd: sizes the file cannot hold fail before any allocation", "[hostile][io]") {
    TempDir t;
    // The memory bomb: 90 bytes claiming 1000x1000x2000 floats (7.5 GiB) with 4 bytes of data.
    const std::string bomb = kBigHeader + "encoding: raw\n\n" + std::string(4, '\0');
    REQUIRE(bomb.size() < 100);
    write_bytes(t / "bomb.nrrd", bomb);
    check_refused(t, {"info", t / "bomb.nrrd"}, "expected 8000000000 bytes of float32 data, found 4");
    check_refused(t, {"resample", t / "bomb.nrrd", "--lattice", "cc", "--size", "8", "-o", t / "out.vdb"},
                  "expected 8000000000 bytes of float32 data, found 4");
    CHECK_THAT(message_of([&] { read_nrrd_bytes(bomb.data(), bomb.size()); }),
               Catch::Contains("<memory>: expected 8000000000 bytes of float32 data, found 4"));

    // gzip: deflate expands at most 1032 times, so 8e9 bytes need at least 7.75 MB of it.
    write_bytes(t / "bomb-gz.nrrd", kBigHeader + "encoding: gzip\n\n" + gzip(std::string(4096, '\0'), 9));
    check_refused(t, {"info", t / "bomb-gz.nrrd"}, "bytes of gzip data (which hold at most 1032 times as many)");
    // A byte skip counts too, and one too large for 64 bits is no wrap-around.
    write_bytes(t / "skip-gz.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n"
                                    "byte skip: 9000000000000000000\n\n" + gzip(std::string(8, '\1'), 9));
    check_refused(t, {"info", t / "skip-gz.nrrd"}, "after 9000000000000000000 skipped");

    // ascii: every sample takes at least a digit and a separator.
    write_bytes(t / "bomb-txt.nrrd", kBigHeader + "encoding: ascii\n\n1 2 3 4\n");
    check_refused(t, {"info", t / "bomb-txt.nrrd"}, "expected 2000000000 ascii samples, found 4");
    // One endless "number" is refused at 512 characters, whatever the file's size.
    write_bytes(t / "long-txt.nrrd",
                "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n" + std::string(100000, '7'));
    check_refused(t, {"info", t / "long-txt.nrrd"}, "of more than 512 characters (sample 0)");

    // A raw byte skip past the end.
    write_bytes(t / "skip.nrrd",
                "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nbyte skip: 100\n\n" +
                    std::string(8, '\0'));
    check_refused(t, {"info", t / "skip.nrrd"}, "expected 100 bytes to skip ('byte skip'), found 8");
}

TEST_CASE("hostile nrrd: what fits is still read exactly", "[hostile][io]") {
    // The bounds refuse only what cannot be: data exactly as long as declared read back.
    std::string gz_samples;
    for (int i = 0; i < 8; ++i) gz_samples += char(i * 3);
    const std::string gz = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: 2\n\n" +
                           gzip("XY" + gz_samples, 9);
    const Volume g = read_nrrd_bytes(gz.data(), gz.size());
    for (int i = 0; i < 8; ++i) CHECK(g.coset[0][std::size_t(i)] == float(i * 3));
    const std::string txt = "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n\n0 1 2 3 4 5 6 7";
    const Volume a = read_nrrd_bytes(txt.data(), txt.size());
    for (int i = 0; i < 8; ++i) CHECK(a.coset[0][std::size_t(i)] == float(i));
    const std::string last = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nbyte skip: -1\n\n" +
                             std::string("junk") + gz_samples;
    CHECK(read_nrrd_bytes(last.data(), last.size()).coset[0] == g.coset[0]);
    // In memory there is no folder to find a data file in.
    const std::string det = small_header("a.raw");
    CHECK_THAT(message_of([&] { read_nrrd_bytes(det.data(), det.size()); }),
               Catch::Contains("data file: expected the data after the header"));
}

TEST_CASE("hostile nrrd: data files are regular files in the header's folder", "[hostile][io][cli]") {
    TempDir t;
    std::string samples;
    for (int i = 0; i < 8; ++i) samples += char(i);
    REQUIRE(::mkdir((t / "sub").c_str(), 0755) == 0);
    write_bytes(t / "sub/ok.raw", samples);
    write_bytes(t / "outside.raw", samples);
    write_bytes(t / "sub/ok.nhdr", small_header("ok.raw"));
    CHECK(read_nrrd(t / "sub/ok.nhdr").coset[0][7] == 7.0f);

    // Absolute paths and '..' leave the folder: refused, unless --allow-external-data.
    write_bytes(t / "sub/abs.nhdr", small_header(t / "outside.raw"));
    check_refused(t, {"info", t / "sub/abs.nhdr"}, "an absolute path; use --allow-external-data to read it");
    write_bytes(t / "sub/up.nhdr", small_header("../outside.raw"));
    check_refused(t, {"info", t / "sub/up.nhdr"}, "a path through '..'; use --allow-external-data");
    write_bytes(t / "sub/up2.nhdr", small_header("./x/../../outside.raw"));
    check_refused(t, {"info", t / "sub/up2.nhdr"}, "a path through '..'");
    // A name that merely contains two dots is not '..'.
    write_bytes(t / "sub/..ok.raw", samples);
    write_bytes(t / "sub/dots.nhdr", small_header("..ok.raw"));
    CHECK(read_nrrd(t / "sub/dots.nhdr").coset[0][7] == 7.0f);
    // A symbolic link that leads out is caught once the file is open.
    REQUIRE(::symlink((t / "outside.raw").c_str(), (t / "sub/link.raw").c_str()) == 0);
    write_bytes(t / "sub/link.nhdr", small_header("link.raw"));
    check_refused(t, {"info", t / "sub/link.nhdr"}, "which resolves to '");
    // With the option, all three read.
    for (const char* h : {"sub/abs.nhdr", "sub/up.nhdr", "sub/link.nhdr"}) {
        const auto r = bcc::test::bccvol(t, "info --allow-external-data '" + (t / h) + "'");
        INFO(h << ": " << r.err);
        CHECK(r.code == 0);
        CHECK(r.err.empty());
    }
    {
        LibraryOptions o = options();
        o.allow_external_data = true;
        const ScopedOptions allow(o);
        CHECK(read_nrrd(t / "sub/up.nhdr").coset[0][7] == 7.0f);
    }
    CHECK_THAT(message_of([&] { read_nrrd(t / "sub/up.nhdr"); }), Catch::Contains("--allow-external-data"));

    // Devices, FIFOs and folders are refused without blocking, even where the path is allowed:
    // /dev/zero would be an endless line skip or an endless ascii number, a FIFO a wait forever.
    REQUIRE(::mkfifo((t / "sub/fifo").c_str(), 0644) == 0);
    REQUIRE(::mkdir((t / "sub/folder").c_str(), 0755) == 0);
    write_bytes(t / "sub/fifo.nhdr", small_header("fifo"));
    check_refused(t, {"info", t / "sub/fifo.nhdr"}, "expected a regular file, given a FIFO");
    write_bytes(t / "sub/folder.nhdr", small_header("folder"));
    check_refused(t, {"info", t / "sub/folder.nhdr"}, "expected a regular file, given a directory");
    write_bytes(t / "sub/zero-skip.nhdr", small_header("/dev/zero", "line skip: 1\n"));
    check_refused(t, {"info", "--allow-external-data", t / "sub/zero-skip.nhdr"},
                  "cannot read '/dev/zero': expected a regular file, given a character device");
    write_bytes(t / "sub/zero-txt.nhdr",
                "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\ndata file: /dev/zero\n");
    check_refused(t, {"info", "--allow-external-data", t / "sub/zero-txt.nhdr"}, "given a character device");
    REQUIRE(::symlink("/dev/zero", (t / "sub/zero-link").c_str()) == 0);
    write_bytes(t / "sub/zero-link.nhdr", small_header("zero-link", "line skip: 1\n"));
    check_refused(t, {"info", t / "sub/zero-link.nhdr"}, "given a character device");
    check_refused(t, {"resample", t / "sub/zero-link.nhdr", "--lattice", "cc", "--size", "8", "-o", t / "o.nrrd"},
                  "given a character device");
}

TEST_CASE("hostile inputs: a FIFO, a device or a folder as the input is refused at once", "[hostile][io][cli]") {
    TempDir t;
    REQUIRE(::mkfifo((t / "in.vdb").c_str(), 0644) == 0);
    REQUIRE(::mkfifo((t / "fifo").c_str(), 0644) == 0);
    check_refused(t, {"info", t / "in.vdb"}, "cannot read '" + (t / "in.vdb") + "': expected a regular file, given a FIFO");
    check_refused(t, {"info", t / "fifo"}, "given a FIFO");
    check_refused(t, {"info", "/dev/zero"}, "cannot read '/dev/zero': expected a regular file, given a character device");
    check_refused(t, {"info", t.path}, "expected a regular file, given a directory");
    check_refused(t, {"resample", "/dev/zero", "--dims", "4x4x4", "--type", "uint8", "--lattice", "cc", "--size", "8",
                      "-o", t / "o.vdb"},
                  "given a character device");
    check_refused(t, {"resample", t / "fifo", "--dims", "4x4x4", "--type", "uint8", "--lattice", "cc", "--size", "8",
                      "-o", t / "o.vdb"},
                  "given a FIFO");
    // The library refuses them the same way, whichever reader is asked.
    CHECK_THAT(message_of([&] { read_volume(t / "fifo"); }), Catch::Contains("given a FIFO"));
    CHECK_THAT(message_of([&] { read_nrrd("/dev/zero"); }), Catch::Contains("given a character device"));
    RawLayout l = parse_raw_layout("4x4x4", "uint8", "", "");
    CHECK_THAT(message_of([&] { read_raw(t / "fifo", l); }), Catch::Contains("given a FIFO"));
    CHECK_THAT(message_of([&] { open_input_file(t / "missing"); }),
               Catch::Contains("cannot read '" + (t / "missing") + "': No such file or directory"));
}

TEST_CASE("hostile raw: the size is checked before anything is allocated", "[hostile][io]") {
    TempDir t;
    write_bytes(t / "small.raw", std::string(64, '\0'));
    check_refused(t, {"resample", t / "small.raw", "--dims", "1000000x1000000x1000000", "--type", "float64",
                      "--lattice", "cc", "--size", "8", "-o", t / "o.vdb"},
                  "expected 8000000000000000000 bytes (1000000x1000000x1000000 float64), found 64");
    RawLayout l = parse_raw_layout("4x4x4", "uint8", "", "");
    const std::string bytes(64, '\5');
    CHECK(read_raw_bytes(bytes.data(), bytes.size(), l).coset[0][63] == 5.0f);
    CHECK_THAT(message_of([&] { read_raw_bytes(bytes.data(), 63, l); }),
               Catch::Contains("<memory>: expected 64 bytes (4x4x4 uint8), found 63"));
    CHECK_THAT(message_of([&] { read_raw_bytes(bytes.data(), 0, l); }), Catch::Contains("found 0"));
    l.byte_skip = ~std::uint64_t(0) - 10;
    CHECK_THAT(message_of([&] { read_raw_bytes(bytes.data(), bytes.size(), l); }),
               Catch::Contains("expected more than 2^64 bytes"));
}

namespace {

const std::string kFuzz = std::string(BCCVOL_SOURCE_DIR) + "/tests/fuzz/";

std::vector<std::string> files_in(const std::string& dir) {
    std::vector<std::string> v;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n != "." && n != ".." && n != "README.md") v.push_back(dir + "/" + n);
        }
        ::closedir(d);
    }
    std::sort(v.begin(), v.end());
    return v;
}

// What tests/fuzz/fuzz_raw.cpp does with its input: four option lines, then the bytes.
Volume read_raw_input(const std::string& bytes) {
    std::string field[4];
    std::size_t at = 0;
    for (auto& f : field) {
        const std::size_t nl = bytes.find('\n', at);
        if (nl == std::string::npos) throw Error("raw fuzz input: expected four option lines");
        f = bytes.substr(at, nl - at);
        at = nl + 1;
    }
    return read_raw_bytes(bytes.data() + at, bytes.size() - at, parse_raw_layout(field[0], field[1], field[2], field[3]));
}

}  // namespace

TEST_CASE("fuzz seeds: every seed is a valid input of its target", "[hostile][io]") {
    // A seed the reader refuses would start the fuzzer outside the code worth fuzzing.
    const auto nrrd = files_in(kFuzz + "nrrd"), raw = files_in(kFuzz + "raw"), nifti = files_in(kFuzz + "nifti"),
               tf = files_in(kFuzz + "tf");
    CHECK(nrrd.size() >= 5);
    CHECK(raw.size() >= 4);
    CHECK(nifti.size() >= 3);
    CHECK(tf.size() >= 2);
    for (const auto& f : nrrd) {
        INFO(f);
        const std::string b = bcc::test::slurp(f);
        CHECK_NOTHROW(read_nrrd_bytes(b.data(), b.size()));
        CHECK_NOTHROW(read_nrrd(f));
    }
    for (const auto& f : raw) {
        INFO(f);
        CHECK_NOTHROW(read_raw_input(bcc::test::slurp(f)));
    }
    int damaged = 0;
    for (const auto& f : nifti) {
        INFO(f);
        const std::string b = bcc::test::slurp(f);
        const fuzz::NiftiInput in = fuzz::nifti_input(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
        if (in.damage == fuzz::GzDamage::None) {
            CHECK_NOTHROW(read_nifti_bytes(in.bytes.data(), in.bytes.size(), in.gz));
        } else {
            // A damaged stream is one error naming it, never a crash or a volume (issue 17).
            ++damaged;
            CHECK_THROWS_AS(read_nifti_bytes(in.bytes.data(), in.bytes.size(), in.gz), Error);
        }
    }
    CHECK(damaged >= 2);
    for (const auto& f : tf) {
        INFO(f);
        CHECK_NOTHROW(parse_transfer_function(bcc::test::slurp(f), f));
    }
}

// Issue 17 item 5: Mesa told to hide an extension it needs crashed inside eglCreateContext
// (swrast_dri, SIGSEGV) before any check of ours could run; every context attempt is now
// probed in a child, so the crash is one line naming the variable. Only where a GL context
// exists without the override: elsewhere there is nothing to crash.
TEST_CASE("hostile environment: MESA_EXTENSION_OVERRIDE that crashes Mesa is one line", "[hostile][cli][gl]") {
    TempDir t;
    const Run plain = bccvol(t, "info --gl");
    if (plain.code != 0) {
        WARN("skipped: no GL context here: " << plain.err);
        return;
    }
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "v.vdb").code == 0);
    for (const char* ext : {"-GL_ARB_texture_rg", "-GL_ARB_texture_float"}) {
        for (const std::string& args : {std::string("info --gl"), "eval " + t / "v.vdb" + " --kernel cc-trilinear --function ml -n 64 --backend gl",
                                       "render " + t / "v.vdb" + " --kernel cc-trilinear --size 16 -q -o " + t / "r.png"}) {
            INFO(ext << ": " << args);
            const auto start = std::chrono::steady_clock::now();
            const Run r = bccvol(t, args, std::string("MESA_EXTENSION_OVERRIDE=") + ext + " ");
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            INFO(r.err);
            // Either Mesa made a context after all (a Mesa that copes) or it refused in one line.
            if (r.code == 0) continue;
            CHECK(r.code == 1);
            CHECK(lines(r.err) == 1);
            CHECK_THAT(r.err, Catch::StartsWith("bccvol: error: no OpenGL context") &&
                                  Catch::Contains(std::string("MESA_EXTENSION_OVERRIDE=") + ext));
            CHECK(seconds < 4.0);
            CHECK_FALSE(t.has("r.png"));
        }
    }
}

// Issue 17 item 5: log4cplus (loaded with OpenVDB) starts a thread in its static initializer;
// under a low address-space limit that std::system_error aborted before main, two lines.
TEST_CASE("hostile environment: an address-space limit too low to start is one line", "[hostile][cli]") {
    TempDir t;
    for (const char* args : {"--version", "info --gl", "kernels"}) {
        INFO(args);
        const Run r = bccvol(t, args, "prlimit --as=100000000 ");
        INFO(r.err);
        if (r.code == 0) {
            WARN("this build starts under 100 MB of address space: nothing to refuse");
            continue;
        }
        CHECK(r.code == 1);
        CHECK(lines(r.err) == 1);
        CHECK_THAT(r.err, Catch::StartsWith("bccvol: error: ") && Catch::Contains("address-space limit"));
    }
}

// Issue 17 item 7: steps OpenVDB calls a nearly singular transform were refused at write
// time, after the work; now before it. 400^3 samples of ml take 5 s and 560 MB here, so a
// refusal within 2 s came before them.
TEST_CASE("hostile vdb: a transform OpenVDB would refuse is refused before the work", "[hostile][cli][vdb]") {
    TempDir t;
    const bcc::test::Measured m = bcc::test::measured(
        t, {"resample", "--function", "ml", "--lattice", "cc", "--size", "400", "--box", "0,0,0,1e-9,1e-9,1e-9", "-q", "-o",
            t / "o.vdb"});
    INFO(m.err);
    CHECK(m.code == 1);
    CHECK(lines(m.err) == 1);
    CHECK_THAT(m.err, Catch::Contains("cannot write '" + (t / "o.vdb") + "': OpenVDB refuses the lattice's steps 2.50627e-12"));
    CHECK(m.seconds < 2.0);
    CHECK(m.max_rss_mb < 200);
    CHECK_FALSE(t.has("o.vdb"));
}

// Issue 17 item 7: a wisdom cache that cannot be written was reported as "No such file or
// directory". A folder without write permission stands in for a read-only mount (EROFS is
// the same path with another errno). Root writes anywhere, so as root bccvol runs as
// nobody through setpriv; without setpriv there is no unwritable folder to test.
TEST_CASE("hostile wisdom: an unwritable cache names its real errno", "[hostile][cli]") {
    TempDir t;
    std::string as_user;
    if (::geteuid() == 0) {
        if (std::system("command -v setpriv >/dev/null 2>&1") != 0) {
            WARN("skipped: running as root, where every folder is writable, and no setpriv to drop it");
            return;
        }
        as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    }
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "v.vdb").code == 0);
    REQUIRE(::chmod(t.path.c_str(), 0755) == 0);
    REQUIRE(::chmod((t / "v.vdb").c_str(), 0644) == 0);
    REQUIRE(::mkdir((t / "out").c_str(), 0777) == 0);
    REQUIRE(::chmod((t / "out").c_str(), 0777) == 0);
    REQUIRE(::mkdir((t / "made").c_str(), 0755) == 0);
    REQUIRE(::mkdir((t / "made/bccvol").c_str(), 0555) == 0);  // the cache folder exists, unwritable
    REQUIRE(::mkdir((t / "bare").c_str(), 0555) == 0);         // the cache folder cannot be made
    const std::string denied = std::strerror(EACCES);
    for (const char* cache : {"made", "bare"}) {
        INFO(cache);
        const Run r = bccvol(t, "prefilter " + t / "v.vdb" + " --kernel cc-tricubic --boundary periodic --fft-plan measure -q -o " +
                                   t / "out/o.vdb",
                             "XDG_CACHE_HOME=" + t / cache + " " + as_user);
        INFO(r.err);
        // Wisdom is an optimisation: the run goes on, and says once why it was not kept.
        CHECK(r.code == 0);
        CHECK(lines(r.err) == 1);
        CHECK_THAT(r.err, Catch::StartsWith("bccvol: warning: FFTW wisdom not saved") && Catch::Contains(denied) &&
                              !Catch::Contains(std::strerror(ENOENT)));
        CHECK(t.has("out/o.vdb"));
        std::remove((t / "out/o.vdb").c_str());
    }
}

// Issue 17 item 7: nifticlib prints its own line for a NIfTI-2 header cut short, whatever
// its debug level; the length is checked before nifticlib reads the header.
TEST_CASE("hostile nifti: a short NIfTI-2 header is bccvol's line alone", "[hostile][io][cli]") {
    TempDir t;
    std::string h(400, '\0');
    const std::int32_t sizeof_hdr = 540;
    std::memcpy(&h[0], &sizeof_hdr, 4);
    std::memcpy(&h[4], "n+2\0\r\n\032\n", 8);
    for (const bool gz : {false, true}) {
        const std::string name = t / (gz ? "short.nii.gz" : "short.nii");
        write_bytes(name, gz ? gzip(h) : h);
        INFO(name);
        check_refused(t, {"info", name}, "expected a NIfTI-2 header of 540 bytes (sizeof_hdr 540), found 400 bytes");
    }
}
