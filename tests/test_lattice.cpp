#include <bccvol/lattice/volume.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>

using namespace bcc;

TEST_CASE("BCC 31x31x62 over [-1,1]^3 follows DESIGN.md §lattices", "[lattice]") {
    const LatticeSpec s = parse_lattice_size(LatticeKind::BCC, "31x31x62", Box{}, 0);
    const Vec3 h = s.step();
    CHECK(h[0] == Approx(2.0 / 61).epsilon(1e-15));
    CHECK(h[1] == Approx(2.0 / 61).epsilon(1e-15));
    CHECK(h[2] == Approx(2.0 / 61).epsilon(1e-15));
    CHECK(s.coset_dims() == std::array<int, 3>{31, 31, 31});
    CHECK(s.sample_count() == 31ull * 31 * 62);
    // Primary coset starts at -1; the secondary at -1 + 2/61 and ends at +1.
    const Vec3 p0 = s.sample_world(0, 0, 0, 0);
    const Vec3 s0 = s.sample_world(1, 0, 0, 0);
    const Vec3 s1 = s.sample_world(1, 30, 30, 30);
    for (int a = 0; a < 3; ++a) {
        CHECK(p0[a] == -1.0);
        CHECK(s0[a] == Approx(-1.0 + 2.0 / 61));
        CHECK(s1[a] == Approx(1.0).epsilon(1e-14));
    }
    CHECK(s.size_string() == "31x31x62");
}

TEST_CASE("CC lattice spans the box end to end", "[lattice]") {
    const LatticeSpec s = parse_lattice_size(LatticeKind::CC, "40", Box{}, 2);
    CHECK(s.size == std::array<int, 3>{40, 40, 40});
    CHECK(s.step()[0] == Approx(2.0 / 39));
    CHECK(s.sample_world(0, 39, 0, 0)[0] == Approx(1.0));
    CHECK(s.sample_world(0, -2, 0, 0)[0] == Approx(-1.0 - 4.0 / 39));
    CHECK(s.stored_dims() == std::array<int, 3>{44, 44, 44});
    const Vec3 x{0.3, -0.2, 0.9};
    const Vec3 back = s.world(s.to_lattice(x));
    for (int a = 0; a < 3; ++a) CHECK(back[a] == Approx(x[a]).epsilon(1e-14));
}

TEST_CASE("bad sizes are refused with what was expected and given", "[lattice]") {
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::BCC, "31x31x61", Box{}, 0),
                      Catch::Contains("even nz") && Catch::Contains("31x31x61"));
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::CC, "0", Box{}, 0), Catch::Contains("expected 2.."));
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::CC, "abc", Box{}, 0), Catch::Contains("given 'abc'"));
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::BCC, "40", Box{}, 0), Catch::Contains("expected nx x ny x nz"));
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::CC, "-5", Box{}, 0), Catch::Contains("given '-5'"));
    // Products that overflow 32 bits, and sizes beyond memory, fail before allocating.
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::CC, "1000000x1000000x1000000", Box{}, 0),
                      Catch::Contains("--max-memory is"));
    CHECK_THROWS_WITH(parse_lattice_size(LatticeKind::BCC, "100000x100000x2", Box{}, 0),
                      Catch::Contains("--max-memory is"));
    CHECK_THROWS_AS(parse_lattice_size(LatticeKind::CC, "99999999999999999999", Box{}, 0), UsageError);
    CHECK_THROWS_WITH(Box::parse("1 1 1 0 0 0"), Catch::Contains("lo < hi"));
    CHECK_THROWS_WITH(parse_lattice("fcc"), Catch::Contains("expected cc or bcc"));
}

TEST_CASE("coset views clamp to the edge of each coset's own index range", "[lattice]") {
    Volume v(parse_lattice_size(LatticeKind::BCC, "3x3x6", Box{}, 1));
    for (int c = 0; c < 2; ++c)
        for (int k = -1; k < 4; ++k)
            for (int j = -1; j < 4; ++j)
                for (int i = -1; i < 4; ++i) v.at(c, i, j, k) = float(100 * c + 16 * (k + 1) + 4 * (j + 1) + (i + 1));
    // Primary doubled coordinate u = 2i; beyond the pad it clamps to i = -1 or i = 3.
    CHECK(v.bcc(-20, 0, 0) == v.at(0, -1, 0, 0));
    CHECK(v.bcc(40, 2, 4) == v.at(0, 3, 1, 2));
    // Secondary u = 2i + 1: -1 is i = -1, and 7 is i = 3.
    CHECK(v.bcc(-1, 1, 1) == v.at(1, -1, 0, 0));
    CHECK(v.bcc(101, -101, 5) == v.at(1, 3, -1, 2));
}
