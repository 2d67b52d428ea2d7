// lib/lattice/value_range: the range inside the box and over the stored grid with its
// padding, non-finite values counted and never ranged (bccvol info's value range; render's
// and plan's default iso).
#include <bccvol/lattice/value_range.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace bcc;

namespace {

// BCC 3x3x6 with pad 2: inside, coset c at (i, j, k) holds c*1000 + i + 10 j + 100 k; the
// padding holds 0.5, but for one low and one high value in different cosets.
Volume padded_bcc() {
    Volume v(parse_lattice_size(LatticeKind::BCC, "3x3x6", Box{}, 2));
    const auto d = v.spec.coset_dims();
    const int p = v.spec.pad;
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (int k = -p; k < d[2] + p; ++k)
            for (int j = -p; j < d[1] + p; ++j)
                for (int i = -p; i < d[0] + p; ++i) {
                    const bool inside = i >= 0 && j >= 0 && k >= 0 && i < d[0] && j < d[1] && k < d[2];
                    v.at(c, i, j, k) = inside ? float(c * 1000 + i + 10 * j + 100 * k) : 0.5f;
                }
    v.at(0, -2, 1, 1) = -7;
    v.at(1, 1, d[1] + 1, d[2]) = 5000;
    return v;
}

}  // namespace

TEST_CASE("value range: inside the box and with the padding, of a padded BCC volume", "[lattice][value-range]") {
    Volume v = padded_bcc();
    const auto d = v.spec.coset_dims();
    REQUIRE(v.spec.coset_count() == 2);
    const VolumeRange r = value_range(v);
    CHECK(r.inside.lo == 0);
    CHECK(r.inside.hi == 1000 + (d[0] - 1) + 10 * (d[1] - 1) + 100 * (d[2] - 1));
    CHECK(r.with_pad.lo == -7);
    CHECK(r.with_pad.hi == 5000);
    CHECK(r.inside.nonfinite == 0);
    CHECK(r.with_pad.nonfinite == 0);
    CHECK(!r.inside.empty());
    // Without padding, the two are one.
    Volume bare(parse_lattice_size(LatticeKind::BCC, "3x3x6", Box{}, 0));
    for (int c = 0; c < 2; ++c)
        for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) bare.at(c, i, j, k) = v.at(c, i, j, k);
    const VolumeRange b = value_range(bare);
    CHECK(b.inside.lo == r.inside.lo);
    CHECK(b.inside.hi == r.inside.hi);
    CHECK(b.with_pad.lo == r.inside.lo);
    CHECK(b.with_pad.hi == r.inside.hi);
}

TEST_CASE("value range: NaN and infinities are counted, not ranged, and nothing finite is an empty range",
          "[lattice][value-range]") {
    Volume v = padded_bcc();
    const double inside_hi = value_range(v).inside.hi;
    v.at(1, 0, 0, 0) = std::nanf("");                                 // inside
    v.at(0, 2, 2, 2) = std::numeric_limits<float>::infinity();       // inside: not the maximum
    v.at(0, -1, 0, 0) = -std::numeric_limits<float>::infinity();     // in the padding
    const VolumeRange r = value_range(v);
    CHECK(r.inside.nonfinite == 2);
    CHECK(r.with_pad.nonfinite == 3);
    CHECK(r.inside.lo == 0);
    CHECK(r.inside.hi == inside_hi);
    CHECK(r.with_pad.lo == -7);
    CHECK(r.with_pad.hi == 5000);
    // Nothing finite: lo +inf, hi -inf (info prints that), every value counted.
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (float& x : v.coset[c]) x = std::nanf("");
    const VolumeRange n = value_range(v);
    CHECK(n.with_pad.empty());
    CHECK(n.inside.empty());
    CHECK(n.with_pad.lo == std::numeric_limits<double>::infinity());
    CHECK(n.with_pad.hi == -std::numeric_limits<double>::infinity());
    CHECK(n.with_pad.nonfinite == v.spec.stored_count());
    CHECK(n.inside.nonfinite == v.spec.sample_count());
}
