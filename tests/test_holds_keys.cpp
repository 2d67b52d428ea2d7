// What a volume holds (lattice/holds.h) and its keys in files (io/holds_keys.h): every
// method's state survives a file, a step that changes it leaves nothing of the one before
// (issue 18's case), and the keys older files wrote read back.
#include "cli_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/io/format.h>
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/nrrd.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/prefilter/quasi.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

#include <fstream>

using namespace bcc;
using namespace bcc::test;

namespace {

// The keys only the FFT prefilter records: none may describe anything else.
const char* const kFftOnly[] = {"bccvol:epsilon", "bccvol:lambda", "bccvol:boundary", "bccvol:min_G",
                                "bccvol:max_G", "bccvol:condition", "bccvol:prefilter_precision"};

Volume ml_bcc() {
    return resample_function(find_function("ml"), parse_lattice_size(LatticeKind::BCC, "8x8x16", Box{}, 0));
}

void write_text(const std::string& path, const std::string& s) { std::ofstream(path, std::ios::binary) << s; }

// A 2x2x2 ASCII NRRD with the given key lines, as an older bccvol wrote them.
std::string nrrd_with(const std::string& keys) {
    return "NRRD0005\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n" + keys + "\n1 2 3 4 5 6 7 8\n";
}

}  // namespace

TEST_CASE("every method's state comes back from its keys as it was", "[holds]") {
    FftPrefilter f{Precision::Single, Boundary::Clamp, 0.01, 0.0, 0.2, 1.0, 5.0, 2.98};
    const std::vector<Holds> cases{Holds::samples(), Holds::coefficients("bcc-quintic", f),
                                   Holds::coefficients("bcc-quartic", QuasiPrefilter{"n8", 1.7}),
                                   Holds::coefficients("cc-tricubic", LeastSquaresFit{3.5e-7, 12.0}),
                                   Holds::coefficients("cc-tricubic", UnknownMethod{"someday"}),
                                   Holds::coefficients("cc-tricubic", UnknownMethod{})};
    for (const Holds& h : cases) {
        const std::map<std::string, std::string> keys = holds_keys(h);
        INFO(keys.at("bccvol:coefficients") << " " << h.method.index());
        std::map<std::string, std::string> m = keys;
        m["bccvol:source"] = "function:ml";  // provenance is not the state's and stays
        const Holds back = take_holds_keys(m);
        CHECK(m.size() == 1);
        CHECK(back.kernel == h.kernel);
        CHECK(back.method.index() == (h.is_samples() ? 0 : h.method.index()));
        CHECK(holds_keys(back) == keys);
    }
    const auto fft = holds_keys(Holds::coefficients("bcc-quintic", f));
    CHECK(fft.at("bccvol:epsilon") == "0.01");  // %.17g of what was given, as before the type
    CHECK(fft.at("bccvol:condition") == "5");
    CHECK(fft.at("bccvol:prefilter_method") == "fft");
    CHECK(fft.at("bccvol:prefilter_precision") == "single");  // the option's spelling, as before the type
    CHECK(fft.at("bccvol:boundary") == "clamp");
}

TEST_CASE("a step that changes what a volume holds leaves nothing of the step before", "[holds]") {
    TempDir t;
    Volume v = ml_bcc();
    const Kernel& quintic = find_kernel("bcc-quintic");
    prefilter(v, quintic, PrefilterOptions{});
    REQUIRE(std::holds_alternative<FftPrefilter>(v.holds.method));
    CHECK(std::get<FftPrefilter>(v.holds.method).boundary == Boundary::Reflect);
    write_vdb(v, t / "q.vdb");
    Volume q = read_vdb(t / "q.vdb");
    REQUIRE(q.holds.coefficients_for("bcc-quintic"));
    CHECK(*std::get<FftPrefilter>(q.holds.method).condition > 1);

    SECTION("quasi-interpolation replaces the FFT's state") {
        quasi_prefilter(q, find_kernel("bcc-quartic"), "");
        write_vdb(q, t / "r.vdb");
        const std::map<std::string, std::string> keys = holds_keys(read_vdb(t / "r.vdb").holds);
        for (const char* k : kFftOnly) CHECK(keys.count(k) == 0);
        CHECK(keys.at("bccvol:prefilter_method") == "quasi:n8");
    }
    SECTION("samples again: no method key is written, even one left in the provenance") {
        q.holds = Holds::samples();
        q.meta["bccvol:epsilon"] = "0.01";  // not the state: a writer does not store it
        write_vdb(q, t / "s.vdb");
        const Volume s = read_vdb(t / "s.vdb");
        CHECK(s.holds.is_samples());
        CHECK(holds_keys(s.holds).size() == 1);
        for (const char* k : kFftOnly) CHECK(s.meta.count(k) == 0);
        CHECK(s.meta.count("bccvol:noise_gain") == 0);
    }
}

TEST_CASE("issue 18: a linear copy of quintic coefficients carries none of the quintic's keys", "[holds][cli]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 8x8x16 -q -o " + (t / "s.vdb")).code == 0);
    REQUIRE(bccvol(t, "prefilter " + (t / "s.vdb") + " --kernel bcc-quintic -q -o " + (t / "q.vdb")).code == 0);
    REQUIRE(bccvol(t, "prefilter " + (t / "q.vdb") + " --kernel bcc-linear --force -q -o " + (t / "l.vdb")).code == 0);
    const Run q = bccvol(t, "info --json " + (t / "q.vdb"));
    CHECK_THAT(q.out, Catch::Contains("\"bccvol:epsilon\"") && Catch::Contains("\"bccvol:condition\""));
    const Run l = bccvol(t, "info --json " + (t / "l.vdb"));
    REQUIRE(l.code == 0);
    INFO(l.out);
    CHECK_THAT(l.out, Catch::Contains("\"coefficients\": \"samples\""));
    for (const char* k : {"epsilon", "boundary", "min_G", "max_G", "condition", "noise_gain", "lambda",
                          "prefilter_method", "prefilter_precision"})
        CHECK_THAT(l.out, !Catch::Contains(std::string("\"bccvol:") + k + "\""));
}

TEST_CASE("the keys older files wrote read back", "[holds][io]") {
    TempDir t;
    SECTION("FFT keys without bccvol:prefilter_method: the FFT prefilter") {
        write_text(t / "a.nrrd", nrrd_with("bccvol:coefficients:=cc-tricubic\nbccvol:epsilon:=0\nbccvol:min_G:=0.5\n"));
        const Volume v = read_nrrd(t / "a.nrrd");
        REQUIRE(std::holds_alternative<FftPrefilter>(v.holds.method));
        CHECK(*std::get<FftPrefilter>(v.holds.method).min_g == 0.5);
        CHECK(!std::get<FftPrefilter>(v.holds.method).condition);  // not recorded, not invented
        CHECK(!std::get<FftPrefilter>(v.holds.method).boundary);
        CHECK(holds_keys(v.holds).count("bccvol:boundary") == 0);
        CHECK(v.meta.count("bccvol:epsilon") == 0);
    }
    SECTION("a file stale as issue 18's: samples beside FFT keys read as samples, the keys dropped") {
        write_text(t / "b.nrrd", nrrd_with("bccvol_coefficients:=samples\nbccvol_epsilon:=0.01\nbccvol_condition:=5\n"));
        const Volume v = read_nrrd(t / "b.nrrd");
        CHECK(v.holds.is_samples());
        CHECK(v.meta.count("bccvol:epsilon") == 0);
        CHECK(v.meta.count("bccvol:condition") == 0);
    }
    SECTION("a method this version does not know is written back as read") {
        write_text(t / "c.nrrd", nrrd_with("bccvol_coefficients:=cc-tricubic\nbccvol_prefilter_method:=wavelet\n"));
        const Volume v = read_nrrd(t / "c.nrrd");
        CHECK(holds_keys(v.holds).at("bccvol:prefilter_method") == "wavelet");
    }
    SECTION("no bccvol:coefficients: samples") {
        write_text(t / "d.nrrd", nrrd_with(""));
        CHECK(read_nrrd(t / "d.nrrd").holds.is_samples());
    }
    SECTION("a number that is not one: one line naming the key") {
        write_text(t / "e.nrrd", nrrd_with("bccvol_coefficients:=cc-tricubic\nbccvol_epsilon:=lots\n"));
        CHECK_THROWS_WITH(read_nrrd(t / "e.nrrd"), Catch::Contains("bccvol:epsilon: expected a number, found 'lots'"));
    }
    SECTION("a boundary or precision that is none of the prefilter's: one line naming the key and the choices") {
        write_text(t / "f.nrrd", nrrd_with("bccvol_coefficients:=bcc-quintic\nbccvol_boundary:=sideways\n"));
        bool usage = false;  // a damaged file, not a bad flag: bccvol exits 1, not 2
        try {
            read_nrrd(t / "f.nrrd");
        } catch (const UsageError&) {
            usage = true;
        } catch (const Error&) {
        }
        CHECK_FALSE(usage);
        CHECK_THROWS_WITH(read_nrrd(t / "f.nrrd"),
                          Catch::Contains("bccvol:boundary: unknown boundary 'sideways' (expected reflect, clamp, periodic or mirror)"));
        write_text(t / "g.nrrd", nrrd_with("bccvol_coefficients:=bcc-quintic\nbccvol_prefilter_precision:=quad\n"));
        CHECK_THROWS_WITH(read_nrrd(t / "g.nrrd"),
                          Catch::Contains("bccvol:prefilter_precision: unknown precision 'quad' (expected double or single)"));
    }
}
