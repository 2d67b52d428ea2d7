// The single-precision FFT prefilter (docs/DESIGN.md §prefilter): it solves the same problem as the
// double one to within float rounding amplified by the condition number, on both lattices
// and the mirror boundary; the Volume path records its precision; the CLI's --precision
// chooses it, defaults to the registry's trait and refuses anything else in one line.
// (The trait itself is checked against Table 4 in tests/test_kernel_traits.cpp.)
#include "test_helpers.h"

#include <bccvol/io/holds_keys.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include "cli_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>

using namespace bcc;
using namespace bcc::test;

namespace {

// Float samples, so that both precisions start from the same numbers.
template <class T>
std::vector<RealGridT<T>> random_cosets(int count, const std::array<int, 3>& d, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<RealGridT<T>> g;
    for (int c = 0; c < count; ++c) {
        g.emplace_back(d);
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) g[c](i, j, k) = T(u(rng));
    }
    return g;
}

struct Difference {
    double max_rel = 0;  // max |c_single - c_double| / max |c_double|
    double condition = 0;
};

Difference single_vs_double(const Kernel& k, const std::array<int, 3>& d, const PrefilterOptions& o) {
    const int count = k.lattice == LatticeKind::BCC ? 2 : 1;
    std::vector<RealGrid> cd = random_cosets<double>(count, d, 17);
    std::vector<RealGridF> cs = random_cosets<float>(count, d, 17);
    const SpectrumStats st = prefilter(k, cd, o);
    prefilter(k, cs, o);
    double diff = 0, peak = 0;
    for (int c = 0; c < count; ++c)
        for (int kk = 0; kk < d[2]; ++kk)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    diff = std::max(diff, std::fabs(double(cs[c](i, j, kk)) - cd[c](i, j, kk)));
                    peak = std::max(peak, std::fabs(cd[c](i, j, kk)));
                }
    return {diff / peak, st.condition};
}

// Float's unit roundoff. The single path rounds the samples' spectrum (a few ulps per FFT
// stage) and the inverse filter amplifies relative errors by at most the condition number,
// so the stated bound per kernel is 8 u times its condition number; measured: 0.02 to 1.1 u
// times it, i.e. 1.5e-7 to 3.3e-7 relative (the figures the INFO lines print).
const double kU = std::ldexp(1.0, -24);
const double kUlps = 8;

}  // namespace

TEST_CASE("single-precision prefilter == double within 8 u times the condition number, every kernel",
          "[prefilter][precision]") {
    // Odd and even dims: FFTW's half spectrum and the BCC Nyquist rows both ways.
    const std::array<int, 3> dims[] = {{12, 10, 9}, {7, 8, 6}};
    int checked = 0;
    for (const Kernel& k : kernels()) {
        if (k.interpolating) continue;
        checked += int(std::size(dims));  // outside the sections, so that every run counts the whole registry
        DYNAMIC_SECTION(k.name) {
            for (const std::array<int, 3> d : dims) {
                PrefilterOptions o;
                o.boundary = Boundary::Periodic;
                o.epsilon = default_epsilon(k);
                const Difference r = single_vs_double(k, d, o);
                INFO("dims " << d[0] << "x" << d[1] << "x" << d[2] << ": max rel " << r.max_rel << " = "
                             << r.max_rel / (kU * r.condition) << " u x condition " << r.condition);
                CHECK(r.max_rel > 0);  // the float path really ran in float
                CHECK(r.max_rel < kUlps * kU * r.condition);
            }
            if (k.mirror_boundary) {
                PrefilterOptions o;
                o.boundary = Boundary::Periodic;
                o.boundary = Boundary::Mirror;
                const Difference r = single_vs_double(k, {12, 10, 9}, o);
                INFO("mirror: max rel " << r.max_rel << ", condition " << r.condition);
                // The recursions compute in double and store float: one rounding per pass.
                CHECK(r.max_rel < kUlps * kU * r.condition);
            }
        }
    }
    CHECK(checked >= 10);
}

TEST_CASE("the Volume path prefilters in the precision asked for and records it", "[prefilter][precision]") {
    for (const Kernel& k : kernels()) {
        if (k.interpolating) continue;
        DYNAMIC_SECTION(k.name) {
            const LatticeSpec spec = parse_lattice_size(k.lattice, k.lattice == LatticeKind::BCC ? "8x7x12" : "11", Box{}, 1);
            const Volume f = resample_function(find_function("ml"), spec);
            Volume vd = f, vs = f;
            PrefilterOptions o;
            o.boundary = Boundary::Periodic;
            o.epsilon = default_epsilon(k);
            const SpectrumStats sd = prefilter(vd, k, o);
            o.precision = Precision::Single;
            prefilter(vs, k, o);
            CHECK(holds_keys(vd.holds).at("bccvol:prefilter_precision") == "double");
            CHECK(holds_keys(vs.holds).at("bccvol:prefilter_precision") == "single");
            // Everything else recorded is the same: the precision changes the arithmetic only.
            std::map<std::string, std::string> rest = holds_keys(vs.holds);
            rest["bccvol:prefilter_precision"] = "double";
            CHECK(rest == holds_keys(vd.holds));
            CHECK(vs.meta == vd.meta);
            // The Volume path transforms the volume's own arrays (out of place); the core, padded
            // copies (in place): FFTW may order the arithmetic differently, nothing more.
            std::vector<RealGridF> g = load_cosets<float>(f);
            prefilter(k, g, o);
            Volume core = f;
            store_cosets(g, core);
            double diff = 0, core_diff = 0, peak = 0;
            for (int c = 0; c < spec.coset_count(); ++c)
                for (std::size_t i = 0; i < vs.coset[c].size(); ++i) {
                    diff = std::max(diff, double(std::fabs(vs.coset[c][i] - vd.coset[c][i])));
                    core_diff = std::max(core_diff, double(std::fabs(vs.coset[c][i] - core.coset[c][i])));
                    peak = std::max(peak, double(std::fabs(vd.coset[c][i])));
                }
            CHECK(diff > 0);
            CHECK(diff < kUlps * kU * sd.condition * peak);
            CHECK(core_diff < kUlps * kU * sd.condition * peak);
        }
    }
    CHECK(prefilter_bytes_per_sample(Precision::Single) < prefilter_bytes_per_sample(Precision::Double));
}

TEST_CASE("a grid of external samples transforms them in place of its own rows", "[prefilter][precision]") {
    // forward() reads the caller's unpadded array, inverse() writes it back: the round trip
    // returns size() times the samples, as the in-place grid does, and the two spectra agree.
    const std::array<int, 3> d{7, 6, 5};
    const std::vector<RealGridF> own = random_cosets<float>(1, d, 3);
    std::vector<float> samples(std::size_t(d[0]) * d[1] * d[2]);
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) samples[(std::size_t(k) * d[1] + j) * d[0] + i] = own[0](i, j, k);
    const std::vector<float> original = samples;
    RealGridF ext(d, samples.data()), in_place(d);
    CHECK(ext.external());
    CHECK(!in_place.external());
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) in_place(i, j, k) = own[0](i, j, k);
    ext.forward();
    in_place.forward();
    double spec_diff = 0;
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < ext.half_x(); ++i)
                spec_diff = std::max(spec_diff, double(std::abs(ext.spectrum_row(j, k)[i] - in_place.spectrum_row(j, k)[i])));
    CHECK(spec_diff < 1e-5);
    ext.inverse();
    double worst = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
        worst = std::max(worst, std::fabs(samples[i] / double(ext.size()) - original[i]));
    CHECK(worst < 1e-6);
    PrefilterOptions mirror;
    mirror.boundary = Boundary::Periodic;
    mirror.boundary = Boundary::Mirror;
    std::vector<RealGridF> g;
    g.emplace_back(d, samples.data());
    const Kernel& k = *std::find_if(kernels().begin(), kernels().end(), [](const Kernel& x) { return x.mirror_boundary; });
    CHECK_THROWS_WITH(prefilter(k, g, mirror), Catch::Contains("expected a grid that holds its samples"));
}

TEST_CASE("cli: prefilter --precision: recorded, shown by info, the trait by default", "[cli][prefilter][precision]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 10x10x20 --pad 2 -q -o " + t / "bcc.vdb").code == 0);
    REQUIRE(bccvol(t, "resample --function ml --lattice cc --size 12 --pad 2 -q -o " + t / "cc.vdb").code == 0);
    // The first prefiltered kernel of each lattice: the default, then the other precision.
    for (LatticeKind lattice : {LatticeKind::CC, LatticeKind::BCC}) {
        const Kernel& k = *std::find_if(kernels().begin(), kernels().end(),
                                        [&](const Kernel& x) { return !x.interpolating && x.lattice == lattice; });
        INFO(k.name);
        const std::string in = t / (std::string(to_string(lattice)) + ".vdb");
        const Precision other = k.prefilter_precision == Precision::Single ? Precision::Double : Precision::Single;
        for (const std::string& arg : {std::string(), std::string(" --precision ") + to_string(other)}) {
            INFO(arg);
            const Precision p = arg.empty() ? k.prefilter_precision : other;
            REQUIRE(bccvol(t, "prefilter " + in + " --kernel " + k.name + arg + " -q -o " + t / "p.vdb").code == 0);
            const Volume v = read_vdb(t / "p.vdb");
            CHECK(holds_keys(v.holds).at("bccvol:prefilter_precision") == to_string(p));
            // The CLI is the library, in that precision.
            Volume lib = read_vdb(in);
            PrefilterOptions o;  // the default boundary, as the CLI's
            o.epsilon = default_epsilon(k);
            o.precision = p;
            prefilter(lib, k, o);
            CHECK(v.spec == lib.spec);
            for (int c = 0; c < v.spec.coset_count(); ++c) CHECK(v.coset[c] == lib.coset[c]);
            CHECK_THAT(bccvol(t, "info " + t / "p.vdb").out,
                       Catch::Contains(std::string("coefficients  ") + k.name + " (fft, " + to_string(p) + " precision)"));
        }
        CHECK_THAT(bccvol(t, "info " + t / "p.vdb --json").out,
                   Catch::Contains(std::string("\"bccvol:prefilter_precision\": \"") + to_string(other) + "\""));
    }
    const Run r = bccvol(t, "prefilter " + t / "bcc.vdb --kernel bcc-quintic --precision single --report --json");
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("\"precision\": \"single\""));
    // Quasi coefficients carry no FFT precision, even when made from a file that had one.
    REQUIRE(bccvol(t, "prefilter " + t / "p.vdb --kernel bcc-quintic --method quasi --force -q -o " + t / "q.vdb").code == 0);
    CHECK(holds_keys(read_vdb(t / "q.vdb").holds).count("bccvol:prefilter_precision") == 0);
}

TEST_CASE("cli: prefilter --precision usage errors: one line, exit 2, nothing written", "[cli][prefilter][precision]") {
    TempDir t;
    REQUIRE(bccvol(t, "resample --function ml --lattice bcc --size 6x6x12 -q -o " + t / "s.vdb").code == 0);
    const std::string s = "prefilter " + t / "s.vdb ", out = " -o " + t / "out.vdb";
    check_usage_errors(t, s, {
        {"--kernel bcc-quintic --precision half", "unknown precision 'half' (expected double or single)"},
        {"--kernel bcc-quintic --precision Single", "unknown precision 'Single' (expected double or single)"},
        {"--kernel bcc-quintic --method quasi --precision single", "--precision goes with --method fft"},
    }, out);
    CHECK(t.files() == std::vector<std::string>{"s.vdb"});
}
