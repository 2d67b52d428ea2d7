// eval --profile (error against distance from the box's faces) and eval --at (the
// reconstruction at given points): the library functions and the CLI as a script uses them.
#include <bccvol/eval/error_stats.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace bcc;

namespace {

struct Shell {
    int code;
    std::string out;
};

// Runs a shell command (the bccvol binary first), stdout captured, stderr merged into it.
Shell sh(const std::string& args) {
    const std::string cmd = std::string(BCCVOL_BINARY) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    Shell r{0, ""};
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
    const int st = pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

struct Folder {
    std::string path;
    Folder() {
        char t[] = "/tmp/bccvol-profile-XXXXXX";
        path = mkdtemp(t);
    }
    ~Folder() { std::system(("rm -rf '" + path + "'").c_str()); }
    std::string operator/(const std::string& f) const { return path + "/" + f; }
};

// The value column of `eval --at` output ("x y z value" lines).
std::vector<double> values(const std::string& out) {
    std::istringstream in(out);
    std::vector<double> v;
    for (double x, y, z, f; in >> x >> y >> z >> f;) v.push_back(f);
    return v;
}

int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("error_profile bins points by distance from the nearest face", "[eval]") {
    EvalPoints p;
    // Distances 0.05 (x face), 0.15 (y face), 0.55, 0.95 (nearly the centre), half-width 1.
    p.x = {{-0.95, 0.0, 0.0}, {0.2, 0.85, -0.1}, {0.45, -0.3, 0.1}, {0.05, 0.0, 0.0}, {-0.98, 0.9, 0.0}};
    p.truth = {1, 1, 1, 1, 1};
    const std::vector<double> recon = {0.9, 1.2, 1.0, 0.99, 0.7};
    const auto bins = error_profile(p, recon, Box{}, 10);
    REQUIRE(bins.size() == 10);
    CHECK(bins[0].distance_lo == 0);
    CHECK(bins[9].distance_hi == Approx(1.0));
    CHECK(bins[3].distance_lo == Approx(0.3));
    CHECK(bins[0].points == 2);  // 0.05 and 0.02
    CHECK(bins[0].l1_mean == Approx((0.1 + 0.3) / 2));
    CHECK(bins[0].l2_mean == Approx((0.01 + 0.09) / 2));
    CHECK(bins[1].points == 1);
    CHECK(bins[1].l1_mean == Approx(0.2));
    CHECK(bins[5].points == 1);  // 0.55: x = 0.45 is 0.55 from the +x face
    CHECK(bins[5].l1_mean == 0);
    CHECK(bins[9].points == 1);
    CHECK(bins[9].l2_mean == Approx(0.0001));
    CHECK(bins[7].points == 0);
    CHECK(bins[7].l1_mean == 0);
    // The half-width is the box's smallest half extent.
    const auto flat = error_profile(p, recon, Box::parse("-1 -1 -0.5 1 1 0.5"), 5);
    CHECK(flat[4].distance_hi == Approx(0.5));
    CHECK_THROWS_WITH(error_profile(p, recon, Box{}, 0), Catch::Contains("expected 1..10000"));
}

TEST_CASE("eval profile: the bins add up to the whole, and pad 0 error sits at the faces", "[eval]") {
    // The cubic B-spline reproduces a ramp, so what error there is comes from the boundary:
    // the periodic prefilter sees a jump where the ramp wraps around.
    const Function& ramp = find_function("ramp");
    const Kernel& k = find_kernel("cc-tricubic");
    EvalOptions o;
    o.samples = 20000;
    o.profile_bins = 10;
    EvalResult r[2];
    for (int pad : {0, 4}) {
        Volume v = resample_function(ramp, parse_lattice_size(LatticeKind::CC, "20", Box{}, pad));
        prefilter(v, k, PrefilterOptions{0, 0, Boundary::Periodic});
        r[pad / 4] = eval_cpu(v, k, ramp, o);
    }
    for (const EvalResult& e : r) {
        REQUIRE(e.profile.size() == 10);
        std::uint64_t n = 0;
        double l1 = 0, l2 = 0;
        for (const ProfileBin& b : e.profile) {
            n += b.points;
            l1 += b.l1_mean * b.points;
            l2 += b.l2_mean * b.points;
        }
        CHECK(n == o.samples);
        CHECK(l1 / n == Approx(e.l1_mean).epsilon(1e-12));
        CHECK(l2 / n == Approx(e.l2_mean).epsilon(1e-12));
    }
    // At pad 0 the wrap-around error sits next to the faces and decays inward (the cubic
    // B-spline's inverse filter shrinks by 0.27 per sample); pad 4 keeps most of it outside.
    CHECK(r[0].profile[0].l2_mean > 100 * r[1].profile[0].l2_mean);
    CHECK(r[0].profile[0].l1_mean > 1000 * r[0].profile[9].l1_mean);
    CHECK(r[0].profile[9].l1_mean < 1e-5);
    const Function& ml = find_function("ml");
    o.profile_bins = 0;
    CHECK(eval_cpu(resample_function(ml, parse_lattice_size(LatticeKind::CC, "8", Box{}, 0)),
                   find_kernel("cc-trilinear"), ml, o).profile.empty());
}

TEST_CASE("cli: eval --profile adds a table and a JSON list", "[eval]") {
    Folder t;
    REQUIRE(sh("resample --function ml --lattice cc --size 12 -q -o " + t / "c.vdb").code == 0);
    Shell r = sh("eval " + t / "c.vdb --function ml --kernel cc-trilinear --samples 3000 --profile 6 --json");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"l2_mean\"") && Catch::Contains("\"profile\": [{\"distance_lo\": 0, "));
    CHECK(count(r.out, "\"distance_hi\"") == 6);
    for (const char* key : {"\"distance_lo\"", "\"points\"", "\"l1_mean\""}) CHECK(count(r.out, key) >= 6);
    r = sh("eval " + t / "c.vdb --function ml --kernel cc-trilinear --samples 3000 --profile 4");
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("nearest face") && Catch::Contains("[ 0.7500,  1.0000)"));
    r = sh("eval " + t / "c.vdb --function ml --kernel cc-trilinear --profile 0 --samples 100");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, !Catch::Contains("nearest face"));
    CHECK(sh("eval " + t / "c.vdb --function ml --kernel cc-trilinear --profile -2").code == 2);
    r = sh("eval " + t / "c.vdb --function ml --kernel cc-trilinear --profile 4 --backend gl");
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains("expected --backend cpu"));
}

TEST_CASE("cli: eval --at prints the reconstruction at the given points", "[eval]") {
    Folder t;
    // pad 1: bcc-linear reproduces the ramp exactly everywhere in the box (see test_error_stats.cpp).
    REQUIRE(sh("resample --function ramp --lattice bcc --size 8x8x16 --pad 1 -q -o " + t / "r.vdb").code == 0);
    std::ofstream(t / "p.txt") << "# x y z\n0 0 0\n\n 0.5 -0.25 0.125  # a comment\n-1 1 -1\n";
    Shell r = sh("eval " + t / "r.vdb --kernel bcc-linear --at " + t / "p.txt");
    REQUIRE(r.code == 0);
    const std::vector<double> v = values(r.out);
    const std::vector<double> ramp = {0.25, 0.25 + 0.25 + 0.075 + 0.025, 0.25 - 0.5 - 0.3 - 0.2};
    REQUIRE(v.size() == 3);
    for (int j = 0; j < 3; ++j) CHECK(v[j] == Approx(ramp[j]).margin(1e-6));
    CHECK_THAT(r.out, Catch::StartsWith("0 0 0 "));  // the points echoed as given
    // stdin gives the same lines as the file
    const Shell from_stdin = sh("eval " + t / "r.vdb --kernel bcc-linear --at - < " + t / "p.txt");
    CHECK(from_stdin.code == 0);
    CHECK(from_stdin.out == r.out);
    // BCC B-splines on the coset-alternating pattern: a constant (paper §2), the samples as they are.
    REQUIRE(sh("resample --pattern coset-alternating --lattice bcc --size 8x8x16 -q -o " + t / "a.vdb").code == 0);
    r = sh("eval " + t / "a.vdb --kernel bcc-tricubic --force --at " + t / "p.txt");
    CHECK(r.code == 0);
    for (double f : values(r.out)) CHECK(f == Approx(0.5).margin(1e-12));
    CHECK(values(r.out).size() == 3);
    // Errors: a bad line names its number; --at goes without --json.
    std::ofstream(t / "bad.txt") << "0 0 0\n1 2\n";
    r = sh("eval " + t / "r.vdb --kernel bcc-linear --at " + t / "bad.txt");
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains("line 2: expected 'x y z', given '1 2'"));
    r = sh("eval " + t / "r.vdb --kernel bcc-linear --at " + t / "p.txt --json");
    CHECK(r.code == 2);
    CHECK(sh("eval " + t / "r.vdb --kernel bcc-linear --at " + t / "missing.txt").code == 1);
}
