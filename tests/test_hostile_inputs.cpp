// Hostile inputs, third round (issue 17): inputs that bypassed the checked open (FFTW wisdom,
// eval --at, render --shader-dir), memory asked for before the data are there (a gzip claim,
// a NIfTI extension), echoes that reach the terminal raw, and output that never arrived.
#include "cli_helpers.h"
#include "file_helpers.h"
#include "hostile_helpers.h"

#include <bccvol/gl/shader_library.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/lattice/lattice.h>
#include <bccvol/lattice/volume.h>
#include <bccvol/prefilter/real_grid.h>
#include <bccvol/util/echo.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>
#include <nifti2_io.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace bcc;
using namespace bcc::test;

namespace {

// Sets an environment variable for one scope (the runs measured() starts inherit it).
struct ScopedEnv {
    std::string name, old;
    bool had;
    ScopedEnv(const std::string& n, const std::string& v) : name(n) {
        const char* o = std::getenv(n.c_str());
        had = o != nullptr;
        if (o) old = o;
        ::setenv(n.c_str(), v.c_str(), 1);
    }
    ~ScopedEnv() {
        if (had) ::setenv(name.c_str(), old.c_str(), 1);
        else ::unsetenv(name.c_str());
    }
};

// A NIfTI-1 header of nx x ny x nz uint8 samples at vox_offset, as nifticlib makes it.
std::string nifti1_header(int nx, int ny, int nz, double vox_offset, bool extension) {
    const std::int64_t dims[8] = {3, nx, ny, nz, 1, 1, 1, 1};
    std::unique_ptr<nifti_1_header, void (*)(void*)> h(nifti_make_new_n1_header(dims, DT_UINT8), &std::free);
    REQUIRE(h);
    h->vox_offset = float(vox_offset);
    std::string b(reinterpret_cast<const char*>(h.get()), sizeof(nifti_1_header));
    b += std::string(extension ? "\1\0\0\0" : "\0\0\0\0", 4);
    return b;
}

}  // namespace

TEST_CASE("hostile wisdom: a FIFO, a device or a huge file as FFTW wisdom is ignored at once", "[hostile][io][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "in.vdb").code == 0);
    REQUIRE(::mkdir((t / "cache").c_str(), 0755) == 0);
    REQUIRE(::mkdir((t / "cache/bccvol").c_str(), 0755) == 0);
    const std::string dbl = t / "cache/bccvol/fftw-wisdom-double", sgl = t / "cache/bccvol/fftw-wisdom-single";
    ScopedEnv cache("XDG_CACHE_HOME", t / "cache");
    struct Case {
        const char* what;
        std::function<void()> make;
        const char* expect;
    };
    const std::vector<Case> cases{
        {"FIFO", [&] { REQUIRE(::mkfifo(dbl.c_str(), 0644) == 0); REQUIRE(::mkfifo(sgl.c_str(), 0644) == 0); },
         "expected a regular file, given a FIFO"},
        {"/dev/zero", [&] { REQUIRE(::symlink("/dev/zero", dbl.c_str()) == 0); REQUIRE(::symlink("/dev/zero", sgl.c_str()) == 0); },
         "given a character device"},
        {"huge", [&] { for (const auto& p : {dbl, sgl}) { std::ofstream(p) << "x"; REQUIRE(::truncate(p.c_str(), off_t(1) << 30) == 0); } },
         "expected at most 4096 KiB (FFTW wisdom)"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        std::remove(dbl.c_str());
        std::remove(sgl.c_str());
        c.make();
        for (const char* precision : {"double", "single"}) {
            INFO(precision);
            const Measured m = measured(t, {"prefilter", t / "in.vdb", "--kernel", "cc-tricubic", "--precision", precision,
                                            "-q", "-o", t / "out.vdb"});
            INFO(m.err);
            // A cache is an optimisation: the run goes on without it, and says why once.
            CHECK(m.code == 0);
            CHECK(lines(m.err) == 1);
            CHECK_THAT(m.err, Catch::Contains("ignored FFTW wisdom") && Catch::Contains(c.expect));
            CHECK(m.cpu_seconds < 2.0);
            CHECK(m.seconds < 6.0);
            CHECK(m.max_rss_mb < 200);
        }
    }
}

TEST_CASE("hostile eval --at: FIFOs, devices, folders and endless lines are one line at once", "[hostile][io][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "v.vdb").code == 0);
    REQUIRE(::mkfifo((t / "fifo").c_str(), 0644) == 0);
    REQUIRE(::symlink("/dev/zero", (t / "zero").c_str()) == 0);
    REQUIRE(::mkdir((t / "dir").c_str(), 0755) == 0);
    std::ofstream(t / "long.txt") << std::string(1 << 20, '1') << "\n";
    std::ofstream(t / "empty.txt") << "# nothing\n";
    std::ofstream(t / "escape.txt") << "\x1b]0;owned\x07\x1b[2J 1 2\n";
    const std::vector<std::string> eval{"eval", t / "v.vdb", "--kernel", "cc-tricubic", "--at"};
    auto with = [&](const std::string& at) {
        auto a = eval;
        a.push_back(at);
        return a;
    };
    check_refused(t, with(t / "fifo"), "expected a regular file, given a FIFO");
    check_refused(t, with(t / "zero"), "given a character device");
    check_refused(t, with(t / "dir"), "given a directory");
    check_refused(t, with(t / "long.txt"), "line 1: expected lines of at most 4096 bytes");
    check_refused(t, with(t / "empty.txt"), "expected 'x y z' lines, given none");
    // The bad line is quoted escaped and cut: no escape sequence reaches the terminal.
    const Measured m = measured(t, with(t / "escape.txt"));
    CHECK(m.code == 2);
    CHECK(lines(m.err) == 1);
    CHECK(m.err.find('\x1b') == std::string::npos);
    CHECK(m.err.find('\x07') == std::string::npos);
    CHECK_THAT(m.err, Catch::Contains("given '\\x1b]0;owned\\x07\\x1b[2J 1 2'"));
}

TEST_CASE("hostile shaders: --shader-dir files go through the checked open", "[hostile][io]") {
    TempDir t;
    REQUIRE(::mkfifo((t / "fifo.glsl").c_str(), 0644) == 0);
    REQUIRE(::symlink("/dev/zero", (t / "zero.glsl").c_str()) == 0);
    std::ofstream(t / "big.glsl") << "x";
    REQUIRE(::truncate((t / "big.glsl").c_str(), off_t(64) << 20) == 0);
    const ShaderLibrary lib(t.path);
    CHECK_THAT(message_of([&] { lib.text("fifo.glsl"); }), Catch::Contains("given a FIFO") && Catch::Contains("--shader-dir"));
    CHECK_THAT(message_of([&] { lib.text("zero.glsl"); }), Catch::Contains("given a character device"));
    CHECK_THAT(message_of([&] { lib.text("big.glsl"); }), Catch::Contains("expected at most 1024 KiB (a GLSL shader)"));
    std::ofstream(t / "ok.glsl") << "void main() {}\n";
    CHECK(lib.text("ok.glsl") == "void main() {}\n");
}

TEST_CASE("hostile stdout: a report that cannot be written is exit 1 with a line", "[hostile][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "v.vdb").code == 0);
    for (const char* redirect : {">/dev/full", ">&-"}) {
        INFO(redirect);
        const std::string cmd = std::string(BCCVOL_BINARY) + " info --json " + t / "v.vdb" + " " + redirect + " 2>" + t / "err";
        const int st = std::system(cmd.c_str());
        const std::string err = slurp(t / "err");
        INFO(err);
        CHECK((WIFEXITED(st) && WEXITSTATUS(st) == 1));
        CHECK(lines(err) == 1);
        CHECK_THAT(err, Catch::Contains("cannot write to standard output"));
    }
}

TEST_CASE("hostile gzip: a claim far beyond the compressed data allocates nothing", "[hostile][io][cli]") {
    // 100 bytes of data in a gzip member claiming 1000^3 uint8, padded past the 1/1032 check:
    // 3.94 GB were allocated and zeroed before the 100 bytes were found (issue 17).
    TempDir t;
    const std::string pad(1'000'000, '\0');
    const std::string member = gzip(std::string(100, '\7'));
    std::ofstream(t / "claim.nrrd", std::ios::binary)
        << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1000 1000 1000\nencoding: gzip\n\n" << member << pad;
    check_refused(t, {"info", t / "claim.nrrd"}, "expected 1000000000 bytes of uint8 data, found 100 in the gzip data");
    const std::string nii = gzip(nifti1_header(1000, 1000, 1000, 352, false) + std::string(100, '\7'));
    std::ofstream(t / "claim.nii.gz", std::ios::binary) << nii << pad;
    check_refused(t, {"info", t / "claim.nii.gz"}, "expected 1000000000 bytes of uint8 data after vox_offset 352, found 100");
    // What the data do hold is still read.
    std::ofstream(t / "ok.nrrd", std::ios::binary)
        << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 5 6\nencoding: gzip\n\n" << gzip(std::string(120, '\3'));
    CHECK(bccvol(t, "info " + t / "ok.nrrd").code == 0);
}

TEST_CASE("hostile NIfTI: extensions are never read", "[hostile][io][cli]") {
    // A 512 MiB extension (sparse here) before the data: nifticlib read it whole, past --max-memory.
    TempDir t;
    const std::int64_t ext = (std::int64_t(512) << 20) - 352;  // vox_offset 2^29: exact as a float
    const std::string path = t / "ext.nii";
    {
        std::string head = nifti1_header(4, 4, 4, double(352 + ext), true);
        const std::int32_t esize = std::int32_t(ext), ecode = 6;  // NIFTI_ECODE_COMMENT
        head.append(reinterpret_cast<const char*>(&esize), 4).append(reinterpret_cast<const char*>(&ecode), 4);
        std::ofstream(path, std::ios::binary) << head;
        REQUIRE(::truncate(path.c_str(), off_t(352 + ext)) == 0);
        std::ofstream(path, std::ios::binary | std::ios::app) << std::string(64, '\5');
    }
    const Measured m = measured(t, {"info", path});
    INFO(m.err);
    CHECK(m.code == 0);
    CHECK(m.max_rss_mb < 200);
    CHECK(m.cpu_seconds < 2.0);
}

TEST_CASE("hostile echo: control characters are escaped and long echoes cut", "[hostile][io]") {
    CHECK(echo("a\nversion 9.9.9") == "a\\nversion 9.9.9");
    CHECK(echo("\x1b[2J\r\t") == "\\x1b[2J\\r\\t");
    const std::string cut = echo(std::string(1000, 'x'));
    CHECK(cut == std::string(48, 'x') + "... (1000 bytes)");
    CHECK(echo("plain") == "plain");
}

TEST_CASE("hostile metadata: more keys than the VDB reader takes are refused at the first reader", "[hostile][io][cli]") {
    // Issue 17: prefilter of an NRRD with 65,600 bccvol: keys wrote a VDB that info then hung on.
    TempDir t;
    std::string keys;
    for (int i = 0; i < 65600; ++i) keys += "bccvol:k" + std::to_string(i) + ":=v\n";
    std::ofstream(t / "keys.nrrd", std::ios::binary)
        << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n" << keys << "\n" << std::string(8, '\1');
    check_refused(t, {"info", t / "keys.nrrd"}, "expected at most 65536 metadata entries");
    // The lattice, size, pad and box of a volume are never the file's metadata.
    std::ofstream(t / "forged.nrrd", std::ios::binary)
        << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nbccvol:lattice:=bcc\n"
           "bccvol:size:=9x9x9\nbccvol:note:=kept\n\n"
        << std::string(8, '\1');
    const Run r = bccvol(t, "info --json " + t / "forged.nrrd");
    CHECK(r.code == 0);
    CHECK(r.out.find("9x9x9") == std::string::npos);
    CHECK(r.out.find("\"bcc\"") == std::string::npos);
    CHECK_THAT(r.out, Catch::Contains("kept"));
}

TEST_CASE("hostile memory: eval -n and plan --max-samples meet --max-memory before the work", "[hostile][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 8 -q -o " + t / "v.vdb").code == 0);
    check_refused(t, {"--max-memory", "100M", "eval", t / "v.vdb", "--kernel", "cc-tricubic", "--force", "--function", "ml", "-n", "100000000"},
                  "eval -n 100000000: needs");
    check_refused(t, {"plan", "-e", "0.01", "--function", "ml", "--max-samples", "1e308", "--no-frame", "-q"},
                  "plan --max-samples 1e+308: needs");
}

TEST_CASE("hostile points: far outside the box, eval --at gives the edge's values", "[hostile][cli]") {
    // Issue 17: about 2^31 lattice units out, the kernels' integer indices overflowed
    // (4.95e12 for cc-tricubic at x = 1e9, -3.2e37 for bcc-quintic, -nan at 1e300). Beyond the
    // support every fetch is a clamped edge sample, so a far point equals a nearer one a whole
    // number of lattice periods (2 steps) closer, and every value stays within the samples' range.
    TempDir t;
    for (const char* lattice : {"cc", "bcc"}) {
        INFO(lattice);
        const std::string vol = t / (std::string(lattice) + ".vdb");
        const bool cc = std::string(lattice) == "cc";
        REQUIRE(bccvol(t, std::string("resample --function ml --lattice ") + lattice + (cc ? " --size 8" : " --size 8x8x16") +
                              " -q -o " + vol).code == 0);
        const std::string kernel = cc ? "cc-tricubic" : "bcc-quintic";
        // The box is [-1,1]^3; the step in x 2/7 (cc) or 2/15 (bcc, the doubled grid): points 1e9,
        // 1e300 and 1000 steps out, and one 2 * 100 steps nearer than that.
        const double step = cc ? 2.0 / 7.0 : 2.0 / 15.0;
        std::ofstream(t / "far.txt") << std::setprecision(17) << "1e9 0.1 0.2\n1e300 0.1 0.2\n-1e300 0.1 0.2\n"
                                     << 1 + 1000 * step << " 0.1 0.2\n" << 1 + 800 * step << " 0.1 0.2\n";
        const Run r = bccvol(t, "eval " + vol + " --kernel " + kernel + " --force --at " + t / "far.txt");
        INFO(r.err);
        REQUIRE(r.code == 0);
        std::istringstream in(r.out);
        std::vector<double> values;
        for (double x, y, z, f; in >> x >> y >> z >> f;) values.push_back(f);
        REQUIRE(values.size() == 5);
        for (double f : values) {
            CHECK(std::isfinite(f));
            CHECK(std::fabs(f) < 10);  // the ML function's samples lie in [0, 1]; a kernel's overshoot is small
        }
        CHECK(values[3] == Approx(values[4]).margin(1e-9));
    }
}

TEST_CASE("hostile spacing: denormal spacings are refused with one line", "[hostile][io][cli]") {
    TempDir t;
    std::string h = nifti1_header(4, 4, 4, 352, false);
    const float tiny = 1e-45f;
    std::memcpy(&h[80], &tiny, 4);  // pixdim[1]
    std::ofstream(t / "tiny.nii", std::ios::binary) << h << std::string(64, '\1');
    check_refused(t, {"info", t / "tiny.nii"}, "expected a positive spacing of at least 1e-30 on axis 0, given 1.4013e-45");
}

TEST_CASE("hostile info: a file's keys never override info's own fields, and never forge a line", "[hostile][cli]") {
    TempDir t;
    Volume v(parse_lattice_size(LatticeKind::CC, "4x4x4", Box{}, 0));
    v.meta["lattice"] = "forged";
    v.meta["min"] = "forged";
    v.meta["bccvol:command"] = "x\nversion 9.9.9\x1b]0;title\x07";
    write_vdb(v, t / "v.vdb");
    const Run j = bccvol(t, "info --json " + t / "v.vdb");
    INFO(j.err);
    REQUIRE(j.code == 0);
    CHECK(j.out.find("forged") == std::string::npos);
    CHECK_THAT(j.out, Catch::Contains("\"lattice\": \"cc\"") || Catch::Contains("\"lattice\":\"cc\""));
    const Run r = bccvol(t, "info " + t / "v.vdb");
    REQUIRE(r.code == 0);
    CHECK(r.out.find("\nversion 9.9.9") == std::string::npos);
    CHECK(r.out.find('\x1b') == std::string::npos);
    CHECK_THAT(r.out, Catch::Contains("x\\nversion 9.9.9\\x1b]0;title\\x07"));
}

TEST_CASE("hostile options: empty values, absurd boxes, colour axes and a gradient step below float's reach", "[hostile][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 4 -q -o " + t / "v.vdb").code == 0);
    // Issue 17: an empty value acted as if the option were absent.
    check_refused(t, {"eval", t / "v.vdb", "--kernel", "cc-tricubic", "--at", ""}, "--at: expected a value, given an empty one");
    check_refused(t, {"eval", t / "v.vdb", "--kernel", "cc-tricubic", "--reference="},
                  "--reference: expected a value, given an empty one");
    check_refused(t, {"render", t / "v.vdb", "--kernel", "cc-tricubic", "--tf", "", "-o", t / "x.png"},
                  "--tf: expected a value, given an empty one");
    check_refused(t, {"resample", "--function", "ml", "--lattice", "cc", "--size", "4", "--box", "-1e300,-1,-1,1e300,1,1",
                      "-o", t / "o.vdb"},
                  "expected coordinates within +-1e12");
    check_refused(t, {"resample", "--function", "ml", "--lattice", "cc", "--size", "4", "--box", "1e6,0,0,1.0000000001e6,1,1",
                      "-o", t / "o.vdb"},
                  "expected a width of at least 1e-9 of its coordinates");
    // Steps OpenVDB calls a nearly singular transform: the file and the steps are named.
    check_refused(t, {"resample", "--function", "ml", "--lattice", "cc", "--size", "8", "--box", "0,0,0,1e-9,1e-9,1e-9",
                      "-q", "-o", t / "o.vdb"},
                  "cannot write '" + (t / "o.vdb") + "': OpenVDB refuses the lattice's steps 1.42857e-10");
    check_refused(t, {"render", t / "v.vdb", "--kernel", "cc-tricubic", "--gradient-step", "1e-7", "-o", t / "x.png"},
                  "--gradient-step");
    std::ofstream(t / "rgb.nrrd", std::ios::binary) << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 4 4\nkinds: RGB-color domain domain\n"
                                                       "encoding: raw\n\n" << std::string(48, '\1');
    check_refused(t, {"info", t / "rgb.nrrd"}, "kinds: expected 3 spatial axes (domain or space), given 'RGB-color' on axis 0");
    std::ofstream(t / "ok.nrrd", std::ios::binary) << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 4 4\nkinds: domain space ???\n"
                                                      "encoding: raw\n\n" << std::string(48, '\1');
    CHECK(bccvol(t, "info " + t / "ok.nrrd").code == 0);
}

TEST_CASE("hostile wisdom: FFTW's export is taken, a flag FFTW would abort on is refused first", "[hostile][io]") {
    // The wisdom fuzzer's find: FFTW asserts (abort) on a flag wider than its bit-field.
    const std::string dir = std::string(BCCVOL_SOURCE_DIR) + "/tests/fuzz/";
    for (const char* seed : {"wisdom/r2c-8x6x5-double", "wisdom/r2c-8x6x5-single"}) {
        INFO(seed);
        const std::string b = slurp(dir + seed);
        REQUIRE(b.size() > 100);
        CHECK(import_fft_wisdom_text(b[0] & 1 ? Precision::Single : Precision::Double, b.substr(1)));
    }
    const std::string bad = slurp(dir + "regressions/wisdom/flag-wider-than-bitfield");
    CHECK_FALSE(import_fft_wisdom_text(Precision::Double, bad.substr(1)));
    CHECK_FALSE(import_fft_wisdom_text(Precision::Double, "(fftw-3.3.10 fftw_wisdom #x1 #x2 #x3 #x4\n  (fftw_x 0 #x1 #x2"));
    CHECK_FALSE(import_fft_wisdom_text(Precision::Double, ""));
}
