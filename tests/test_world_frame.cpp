// The world frame (lattice/world_frame.h): a sample's scanner position is the same after every
// writer and reader and after resampling onto another lattice. The volumes hold a linear
// function of the scanner position, so a misplaced frame, a flipped axis or a lost coset
// transform shows as a wrong value at a sample, not as a tuned tolerance.
#include "cli_helpers.h"

#include <bccvol/io/format.h>
#include <bccvol/io/nifti.h>
#include <bccvol/io/nrrd.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/world_frame.h>
#include <bccvol/resample/resample.h>
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>
#include <openvdb/openvdb.h>

#include <cmath>

using namespace bcc;
using bcc::test::TempDir;

namespace {

// Rotated about z and y, a flipped x, anisotropic steps, offset: nothing about it is special.
WorldFrame oblique_frame() {
    WorldFrame f;
    const double c = std::cos(0.3), s = std::sin(0.3), c2 = std::cos(-0.2), s2 = std::sin(-0.2);
    const Mat3 rz{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}}, ry{{{c2, 0, s2}, {0, 1, 0}, {-s2, 0, c2}}};
    const Vec3 scale{-1.0, 1.0, 1.0};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double x = 0;
            for (int k = 0; k < 3; ++k) x += rz[i][k] * ry[k][j];
            f.matrix[i][j] = x * scale[j];
        }
    f.offset = {-90.5, -125.25, 71.0};
    f.space = "right-anterior-superior";
    f.sform_code = 2;
    f.qform_code = 1;
    return f;
}

const Vec3 kGradient{0.7, -1.3, 2.1};

double field(const Vec3& scanner) {
    return 10 + kGradient[0] * scanner[0] + kGradient[1] * scanner[1] + kGradient[2] * scanner[2];
}

Volume linear_volume(const LatticeSpec& spec, const WorldFrame& f) {
    Volume v(spec);
    v.frame = f;
    const auto d = spec.coset_dims();
    const int p = spec.pad;
    for (int c = 0; c < spec.coset_count(); ++c)
        for (int k = -p; k < d[2] + p; ++k)
            for (int j = -p; j < d[1] + p; ++j)
                for (int i = -p; i < d[0] + p; ++i) v.at(c, i, j, k) = float(field(f.apply(spec.sample_world(c, i, j, k))));
    return v;
}

// Every sample of v holds the field at its scanner position (float32 rounding of the values);
// `margin` samples from each face are left out (a reconstruction clamps there).
double worst_misplacement(const Volume& v, int margin = 0) {
    double worst = 0;
    const auto d = v.spec.coset_dims();
    const int p = margin > 0 ? -margin : v.spec.pad;
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (int k = -p; k < d[2] + p; ++k)
            for (int j = -p; j < d[1] + p; ++j)
                for (int i = -p; i < d[0] + p; ++i)
                    worst = std::max(worst, std::fabs(v.at(c, i, j, k) - field(v.frame.apply(v.spec.sample_world(c, i, j, k)))));
    return worst;
}

LatticeSpec cc_spec() { return parse_lattice_size(LatticeKind::CC, "9x8x7", Box::parse("0 0 0 8 9.1 7.8"), 0); }

}  // namespace

TEST_CASE("world frame: affine algebra, inverse and RAS/LPS conversion", "[frame]") {
    const WorldFrame f = oblique_frame();
    CHECK(f.oblique());
    CHECK_FALSE(WorldFrame{}.oblique());
    CHECK(WorldFrame{}.is_identity());
    const Vec3 x{1.5, -2.0, 3.25};
    const Vec3 back = f.inverse(f.apply(x));
    for (int a = 0; a < 3; ++a) CHECK(back[a] == Approx(x[a]).margin(1e-12));
    // LPS names the same point with x and y negated.
    const WorldFrame lps = f.in_space("left-posterior-superior");
    const Vec3 r = f.apply(x), l = lps.apply(x);
    CHECK(l[0] == Approx(-r[0]));
    CHECK(l[1] == Approx(-r[1]));
    CHECK(l[2] == Approx(r[2]));
    CHECK(lps.to_ras().affine_string() == f.affine_string());
    const WorldFrame p = WorldFrame::parse_affine(f.affine_string());
    CHECK(p.matrix == f.matrix);
    CHECK(p.offset == f.offset);
    CHECK_THROWS_AS(WorldFrame::parse_affine("1 0 0 0 0 1 0 0 0 2 0 0"), Error);  // singular
    std::map<std::string, std::string> meta{{"bccvol:source", "x"}};
    put_frame_keys(f, meta);
    CHECK(take_frame_keys(meta) == f);
    CHECK(meta.size() == 1);  // only the frame's keys were taken
}

TEST_CASE("world frame: a sample keeps its scanner position through NIfTI, NRRD and VDB", "[frame]") {
    TempDir t;
    const Volume v = linear_volume(cc_spec(), oblique_frame());
    REQUIRE(worst_misplacement(v) < 1e-4);
    for (const char* name : {"a.nii", "a.nii.gz", "a.nrrd", "a.vdb"}) {
        INFO(name);
        write_volume(v, t / name);
        const Volume back = read_volume(t / name);
        CHECK(back.spec.size == v.spec.size);
        CHECK_FALSE(back.frame.is_identity());
        CHECK(back.frame.sform_code == 2);
        CHECK(back.frame.qform_code == 1);
        // NIfTI stores the affine in float32: positions to ~1e-5 mm, values to ~1e-4.
        CHECK(worst_misplacement(back) < 2e-3);
    }
    // The same points from an LPS frame (as an LPS NRRD gives them) land at the same RAS
    // position in NIfTI, and an LPS NRRD keeps its space.
    Volume lps = v;
    lps.frame = v.frame.in_space("left-posterior-superior");
    write_volume(lps, t / "lps.nrrd");
    write_volume(lps, t / "lps.nii");
    const Volume n = read_volume(t / "lps.nrrd"), r = read_volume(t / "lps.nii");
    CHECK(n.frame.space == "left-posterior-superior");
    CHECK(r.frame.space == "right-anterior-superior");
    const Vec3 x = v.spec.sample_world(0, 3, 4, 5);
    const Vec3 pn = n.frame.to_ras().apply(n.spec.sample_world(0, 3, 4, 5)), pr = r.frame.apply(r.spec.sample_world(0, 3, 4, 5));
    for (int a = 0; a < 3; ++a) {
        CHECK(pn[a] == Approx(v.frame.apply(x)[a]).margin(1e-9));
        CHECK(pr[a] == Approx(v.frame.apply(x)[a]).margin(1e-4));
    }
}

TEST_CASE("world frame: resampling onto BCC keeps every sample at its scanner position, VDB coset transforms included",
          "[frame]") {
    TempDir t;
    const Volume cc = linear_volume(cc_spec(), oblique_frame());
    // Trilinear reproduces a linear field exactly: any misplacement of the BCC samples shows.
    const LatticeSpec target = parse_lattice_size(LatticeKind::BCC, "6x6x6", cc.spec.box, 0);
    Volume b = resample_volume(cc, find_kernel("cc-trilinear"), target, nullptr);
    CHECK(b.frame == cc.frame);
    CHECK(worst_misplacement(b) < 1e-3);
    write_vdb(b, t / "b.vdb");
    const Volume back = read_vdb_unguarded(t / "b.vdb", false);  // checks each grid's transform against the frame
    CHECK(back.frame == cc.frame);
    CHECK(worst_misplacement(back) < 1e-3);
    const Volume guarded = read_volume(t / "b.vdb");
    CHECK(guarded.frame == cc.frame);
    // The BCC NRRD: both cosets where they were (coset 1 placed by the keys, not by NRRD).
    write_volume(b, t / "b.nrrd");
    const Volume nrrd = read_volume(t / "b.nrrd");
    CHECK(nrrd.frame == cc.frame);
    CHECK(nrrd.spec == b.spec);
    CHECK(worst_misplacement(nrrd) < 1e-3);
    // And back onto the CC grid: the values of the original, where the original had them.
    Volume again = resample_volume(back, find_kernel("bcc-linear"), cc.spec, nullptr);
    CHECK(again.frame == cc.frame);
    CHECK(worst_misplacement(again, 2) < 1e-3);
}

TEST_CASE("NIfTI output: refused for BCC with the command that makes CC, and integer types round, clamp and count", "[frame]") {
    TempDir t;
    const LatticeSpec b = parse_lattice_size(LatticeKind::BCC, "4x4x4", Box{}, 0);
    Volume bv(b);
    try {
        write_volume(bv, t / "b.nii.gz");
        FAIL("a BCC volume was written as NIfTI");
    } catch (const UsageError& e) {
        CHECK_THAT(e.what(), Catch::Contains("--like SCAN"));
    }
    CHECK_FALSE(t.has("b.nii.gz"));
    Volume v(cc_spec());
    v.coset[0][0] = -3.4f;     // below uint8
    v.coset[0][1] = 300.0f;    // above
    v.coset[0][2] = 41.5f;     // rounds away from zero
    v.coset[0][3] = 7.49f;
    WriteOptions o;
    o.type = "uint8";
    CHECK(write_volume(v, t / "u.nii", o) == 2);
    const Volume u = read_volume(t / "u.nii");
    CHECK(u.stored.type == "uint8");
    CHECK(u.coset[0][0] == 0.0f);
    CHECK(u.coset[0][1] == 255.0f);
    CHECK(u.coset[0][2] == 42.0f);
    CHECK(u.coset[0][3] == 7.0f);
    // scl_slope/scl_inter: stored = (value - inter) / slope, read back as the value.
    o.type = "int16";
    o.slope = 0.5;
    o.inter = -1024;
    v.coset[0][4] = -1000.0f;
    CHECK(write_volume(v, t / "s.nii.gz", o) == 0);
    const Volume s = read_volume(t / "s.nii.gz");
    CHECK(s.coset[0][4] == -1000.0f);
    CHECK(s.stored.slope == 0.5);
    // Compressed NRRD reads back the same, and coefficients refuse an integer type.
    o = WriteOptions{};
    o.compress = true;
    write_volume(v, t / "c.nrrd", o);
    CHECK(read_volume(t / "c.nrrd").coset[0] == v.coset[0]);
    v.holds = Holds::coefficients("cc-tricubic", UnknownMethod{});
    o.type = "int16";
    CHECK_THROWS_AS(write_volume(v, t / "k.nrrd", o), UsageError);
    CHECK_THROWS_AS(write_volume(v, t / "k.vdb", o), UsageError);
    // VDB's float grids hold the rounded, clamped values an integer file would.
    v.holds = Holds::samples();
    o = WriteOptions{};
    o.type = "uint8";
    o.compress = true;
    CHECK(write_volume(v, t / "q.vdb", o) == 3);  // -3.4, 300 and the -1000 above
    const Volume q = read_volume(t / "q.vdb");
    CHECK(q.coset[0][0] == 0.0f);
    CHECK(q.coset[0][1] == 255.0f);
    CHECK(q.coset[0][2] == 42.0f);
}

TEST_CASE("world frame: a foreign VDB grid with a rotated transform is read with that frame, not refused", "[frame][vdb]") {
    TempDir t;
    openvdb::initialize();
    const WorldFrame f = oblique_frame();
    const Vec3 voxel{0.5, 0.8, 1.25};
    openvdb::Mat4d m = openvdb::Mat4d::identity();
    for (int a = 0; a < 3; ++a) {
        for (int r = 0; r < 3; ++r) m(a, r) = f.matrix[r][a] * voxel[a];  // row a: index step a's image
        m(3, a) = f.offset[a];
    }
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName("density");
    g->setTransform(openvdb::math::Transform::createLinearTransform(m));
    auto acc = g->getAccessor();
    for (int k = 2; k < 7; ++k)
        for (int j = 1; j < 5; ++j)
            for (int i = 3; i < 9; ++i) {
                const openvdb::Vec3d w = g->indexToWorld(openvdb::Coord(i, j, k));
                acc.setValueOn(openvdb::Coord(i, j, k), float(field({w.x(), w.y(), w.z()})));
            }
    openvdb::io::File(t / "rot.vdb").write({g});
    const Volume v = read_volume(t / "rot.vdb");
    CHECK(v.spec.size == std::array<int, 3>{6, 4, 5});
    CHECK(v.frame.oblique());
    CHECK(worst_misplacement(v) < 1e-3);
}
