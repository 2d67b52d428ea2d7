// Empty-space skipping (lib/render/brick_grid, shaders/brick_grid.glsl; docs/DESIGN.md §render):
// the bound it rests on for every registry kernel, the bricks' bounds against the CPU
// evaluators, the classes, and on GL that skipping changes no image while it does skip.
// GL contexts are made inside the test cases; where none can be made a case WARNs why.
#include "test_helpers.h"

#include <bccvol/functions/function.h>
#include <bccvol/prefilter/prefilter.h>
#include <bccvol/render/brick_grid.h>
#include <bccvol/render/ray_caster_gl.h>
#include <bccvol/resample/resample.h>

#include "cli_helpers.h"
#include "gl_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>

using namespace bcc;
using namespace bcc::test;

namespace {

// The lattice points of k's lattice within L-inf distance r of p (lattice coordinates).
std::vector<Vec3> lattice_points_near(const Kernel& k, const Vec3& p, double r) {
    std::vector<Vec3> pts;
    const int lo[3] = {int(std::floor(p[0] - r)), int(std::floor(p[1] - r)), int(std::floor(p[2] - r))};
    for (int z = lo[2]; z <= p[2] + r; ++z)
        for (int y = lo[1]; y <= p[1] + r; ++y)
            for (int x = lo[0]; x <= p[0] + r; ++x) {
                const bool on = k.lattice == LatticeKind::CC || ((x & 1) == (y & 1) && (y & 1) == (z & 1));
                if (on) pts.push_back({double(x), double(y), double(z)});
            }
    return pts;
}

// A CT-like volume: air (-1000) around a box of soft tissue (40) holding a sphere of bone
// (700), the edges blurred over about a voxel as a scanner blurs them, with Gaussian noise
// (sigma 5); as samples, prefiltered for a kernel that does not interpolate (the prefilter
// overshoots at the edges: coefficients beyond the data's range). At iso 300 most bricks hold
// air or tissue only.
constexpr double kBoneIso = 300;
constexpr double kBoneView = 3.2;  // orbit distance at which the bone fills a good part of the view
Volume ct_like_volume(const Kernel& k) {
    const LatticeSpec spec = k.lattice == LatticeKind::CC ? parse_lattice_size(LatticeKind::CC, "40", Box{}, 2)
                                                          : parse_lattice_size(LatticeKind::BCC, "32x32x64", Box{}, 2);
    Volume v(spec);
    std::mt19937 rng(12);
    std::normal_distribution<float> noise(0.0f, 5.0f);
    auto inside = [](double signed_distance) { return 0.5 * (1 - std::tanh(signed_distance / 0.05)); };
    const std::array<int, 3> n = spec.stored_dims();
    for (int c = 0; c < spec.coset_count(); ++c)
        for (int z = 0; z < n[2]; ++z)
            for (int y = 0; y < n[1]; ++y)
                for (int x = 0; x < n[0]; ++x) {
                    const Vec3 w = spec.sample_world(c, x - spec.pad, y - spec.pad, z - spec.pad);
                    const double bone = std::hypot(w[0] - 0.1, w[1], w[2] - 0.05) - 0.35;
                    const double body = std::max({std::fabs(w[0]) - 0.7, std::fabs(w[1]) - 0.6, std::fabs(w[2]) - 0.8});
                    const double value = -1000 + 1040 * inside(body) + 660 * inside(bone);
                    v.at(c, x - spec.pad, y - spec.pad, z - spec.pad) = float(value) + noise(rng);
                }
    return v;
}

Volume ml_volume(const Kernel& k) {
    const LatticeSpec spec = k.lattice == LatticeKind::CC ? parse_lattice_size(LatticeKind::CC, "32", Box{}, 2)
                                                          : parse_lattice_size(LatticeKind::BCC, "25x25x50", Box{}, 2);
    return resample_function(find_function("ml"), spec);
}

// Zeros with spikes of 1 as coefficients, at iso 1e-3: the surface is a blob around each
// spike as wide as the kernel's support, reaching into bricks that hold only zeros. Without
// the dilation by the support those bricks would be skipped and the blobs cut at their faces.
Volume spikes_volume(const Kernel& k) {
    Volume v(k.lattice == LatticeKind::CC ? parse_lattice_size(LatticeKind::CC, "24", Box{}, 1)
                                          : parse_lattice_size(LatticeKind::BCC, "19x19x38", Box{}, 1));
    std::mt19937 rng(4);
    for (int c = 0; c < v.spec.coset_count(); ++c)
        for (int i = 0; i < 40; ++i) v.coset[c][std::uniform_int_distribution<std::size_t>(0, v.coset[c].size() - 1)(rng)] = 1;
    v.holds = Holds::coefficients(k.name, UnknownMethod{});
    return v;
}


// The variants whose fetches differ: NN in pp-form and, where Table 1 has it, LIN.
std::vector<KernelVariant> fetch_variants(const Kernel& k) {
    std::vector<KernelVariant> v = {{k, Form::PP, Fetch::NN}};
    if (k.fetch_lin > 0) v.push_back({k, Form::PP, Fetch::LIN});
    return v;
}

struct Difference {
    double colour = 0;           // largest |skip - no skip| over R, G, B, A
    double depth = 0;            // largest first-hit depth difference where both hit
    std::size_t hit_mismatch = 0;  // pixels that hit in one image only
    std::size_t hits = 0;
};

Difference compare(const Image& a, const Image& b, bool geometry) {
    Difference d;
    for (const char* c : {"R", "G", "B", "A"})
        for (std::size_t i = 0; i < a.channel(c).size(); ++i)
            d.colour = std::max(d.colour, double(std::fabs(a.channel(c)[i] - b.channel(c)[i])));
    if (geometry)
        for (std::size_t i = 0; i < a.channel("depth").size(); ++i) {
            const float x = a.channel("depth")[i], y = b.channel("depth")[i];
            if (std::isfinite(x) != std::isfinite(y)) ++d.hit_mismatch;
            if (std::isfinite(x) && std::isfinite(y)) {
                ++d.hits;
                d.depth = std::max(d.depth, double(std::fabs(x - y)));
            }
        }
    return d;
}

// Colour (and, for an iso-surface, geometry in the same image) with and without skipping.
struct Pair {
    Image skip, plain;
    SkipStats stats;
    FetchCount skip_count, plain_count;
};
Pair render_both(const Volume& v, const KernelVariant& kv, Scene s, bool count) {
    Pair p;
    for (bool on : {true, false}) {
        s.skip = on;
        GlRayCaster rc(v, kv, s, ShaderLibrary());
        Image img = rc.colour();
        if (!s.transfer)
            for (auto& [name, c] : rc.geometry().channels) img.channels[name] = std::move(c);
        (on ? p.skip : p.plain) = std::move(img);
        if (on) p.stats = rc.skip_stats();
        if (count) (on ? p.skip_count : p.plain_count) = rc.count_fetches();
    }
    return p;
}

}  // namespace

TEST_CASE("skip: every registry kernel is nonnegative, zero beyond its support radius, a partition of unity",
          "[skip][kernels]") {
    // So sum |weights| = sum weights = 1: a reconstruction is a convex combination of the
    // coefficients within the support radius, the bound build_brick_grid relies on.
    std::mt19937 rng(5);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        const double r = k.support_radius;
        std::uniform_real_distribution<double> in(-r, r), unit(0, 1), beyond(0, 2);
        double most_negative = 0, largest_outside = 0, worst_abs_sum = 0;
        for (int i = 0; i < 20000; ++i) {
            const Vec3 d = {in(rng), in(rng), in(rng)};
            most_negative = std::min(most_negative, k.value(d));
            Vec3 out = d;  // one axis just beyond r or further (nearest's cell is half-open: 1 at r)
            const int a = i % 3;
            out[a] = (i & 8 ? 1 : -1) * (r * (1 + 1e-12) + (i % 7 == 0 ? 0 : beyond(rng)));
            largest_outside = std::max(largest_outside, std::fabs(k.value(out)));
        }
        for (int i = 0; i < 2000; ++i) {
            const Vec3 p = {8 * unit(rng), 8 * unit(rng), 8 * unit(rng)};
            double sum = 0, abs_sum = 0;
            for (const Vec3& q : lattice_points_near(k, p, r + 1)) {
                const double w = k.value({p[0] - q[0], p[1] - q[1], p[2] - q[2]});
                sum += w;
                abs_sum += std::fabs(w);
            }
            worst_abs_sum = std::max({worst_abs_sum, std::fabs(abs_sum - 1), std::fabs(sum - 1)});
        }
        CHECK(most_negative >= -1e-15);
        CHECK(largest_outside <= 1e-15);
        CHECK(worst_abs_sum <= 1e-12);
    }
}

TEST_CASE("skip: a brick's bounds hold every reconstruction inside it, spikes just outside included", "[skip]") {
    // Zeros with spikes of either sign (also in the padding, which the clamp repeats): a
    // brick next to a spike holds only zeros, so without the dilation by the support its
    // bound is [0, 0] while the reconstruction near its face is not 0.
    std::mt19937 rng(9);
    for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
        Volume v = k.lattice == LatticeKind::CC ? Volume(parse_lattice_size(LatticeKind::CC, "19x17x15", Box{}, 1))
                                                : Volume(parse_lattice_size(LatticeKind::BCC, "9x8x16", Box{}, 1));
        for (int c = 0; c < v.spec.coset_count(); ++c)
            for (int i = 0; i < 10; ++i)  // sparse: most bricks hold none of their own
                v.coset[c][std::uniform_int_distribution<std::size_t>(0, v.coset[c].size() - 1)(rng)] = i % 2 ? 1.0f : -2.0f;
        for (const int brick_voxels : {2, 3}) {
            const BrickGrid g = build_brick_grid(v, k, brick_voxels);
            CHECK(g.size() == std::size_t(g.dims[0]) * g.dims[1] * g.dims[2]);
            std::array<CosetView, 2> cs = {v.view(0), v.view(v.spec.coset_count() - 1)};
            const std::array<int, 3> cd = v.spec.coset_dims();
            const int m = k.lattice == LatticeKind::BCC ? 2 : 1;
            std::size_t checked = 0, outside = 0, nonzero_in_zero_brick = 0;
            for (int bz = 0; bz < g.dims[2]; ++bz)
                for (int by = 0; by < g.dims[1]; ++by)
                    for (int bx = 0; bx < g.dims[0]; ++bx) {
                        const std::size_t b = g.index(bx, by, bz);
                        const int bi[3] = {bx, by, bz};
                        std::uniform_real_distribution<double> u(0, 1);
                        for (int i = 0; i < 120; ++i) {
                            Vec3 p;
                            for (int a = 0; a < 3; ++a) p[a] = (bi[a] + u(rng)) * g.brick;
                            if (i >= 40) p[i % 3] = (bi[i % 3] + (i % 2)) * g.brick;  // on a face
                            bool in_box = true;
                            for (int a = 0; a < 3; ++a) in_box = in_box && p[a] <= m * cd[a] - 1;
                            if (!in_box) continue;  // rays sample inside the box only
                            for (Form f : {Form::PP, Form::B}) {
                                const double x = evaluator(k, f)(cs.data(), p);
                                ++checked;
                                outside += !(x >= g.lo[b] && x <= g.hi[b]);
                                nonzero_in_zero_brick += g.lo[b] == 0 && g.hi[b] == 0 && x != 0;
                            }
                        }
                    }
            INFO(brick_voxels << "-voxel bricks, " << g.dims[0] << "x" << g.dims[1] << "x" << g.dims[2]);
            CHECK(checked > 3000);
            CHECK(outside == 0);
            CHECK(nonzero_in_zero_brick == 0);
        }
    }
}

TEST_CASE("skip: a non-finite sample makes every brick within reach unbounded, and no other", "[skip]") {
    const Kernel& k = find_kernel("cc-trilinear");  // support radius 1: reach 1.5 lattice units
    Volume v(parse_lattice_size(LatticeKind::CC, "25", Box{}, 0));
    v.at(0, 12, 3, 3) = std::numeric_limits<float>::quiet_NaN();  // within 1.5 of brick (1, 0, 0) only
    const BrickGrid g = build_brick_grid(v, k, 8);
    REQUIRE(g.dims == std::array<int, 3>{4, 4, 4});
    for (int bz = 0; bz < 4; ++bz)
        for (int by = 0; by < 4; ++by)
            for (int bx = 0; bx < 4; ++bx) {
                INFO(bx << "," << by << "," << bz);
                const bool reach = bx == 1 && by == 0 && bz == 0;
                CHECK(std::isinf(g.lo[g.index(bx, by, bz)]) == reach);
                CHECK(std::isinf(g.hi[g.index(bx, by, bz)]) == reach);
            }
    CHECK(classify_iso(g, 0.5)[g.index(1, 0, 0)] == BrickClass::March);
}

TEST_CASE("skip: brick classes for an iso-value and for a transfer function", "[skip]") {
    BrickGrid g;
    g.brick = 8;
    g.dims = {5, 1, 1};
    const float inf = std::numeric_limits<float>::infinity();
    g.lo = {10, 10, 10, 299, -inf};
    g.hi = {90, 101, 299.9f, 400, inf};
    using C = BrickClass;
    CHECK(classify_iso(g, 300) == std::vector<C>{C::Below, C::Below, C::Below, C::March, C::March});
    CHECK(classify_iso(g, 95) == std::vector<C>{C::Below, C::March, C::March, C::Above, C::March});
    CHECK(classify_iso(g, 5) == std::vector<C>{C::Above, C::Above, C::Above, C::Above, C::March});
    // Transparent below 100, opaque from 200: only a range that stays below 100 (by an
    // entry's width, for the blend) is skipped.
    TransferFunction tf;
    tf.points = {{0, {1, 1, 1, 0}}, {100, {1, 1, 1, 0}}, {200, {1, 0, 0, 1}}, {300, {1, 0, 0, 1}}};
    CHECK(classify_transfer(g, tf, 1024) == std::vector<C>{C::Below, C::March, C::March, C::March, C::March});
    g.lo = {-500, 100.5f, 0, 0, 0};
    g.hi = {-400, 150, 0, 0, 0};
    CHECK(classify_transfer(g, tf, 1024)[0] == C::Below);  // clamped to the first entry
    CHECK(classify_transfer(g, tf, 1024)[1] == C::March);
    // Clear at both ends of a range, opaque inside it: sampled.
    TransferFunction band;
    band.points = {{0, {1, 1, 1, 0}}, {100, {1, 1, 1, 0}}, {150, {1, 1, 1, 1}}, {200, {1, 1, 1, 0}}, {300, {1, 1, 1, 0}}};
    g.lo = {50, 10, 210, -inf, 0};
    g.hi = {250, 90, 290, 5, 0};
    CHECK(classify_transfer(g, band, 1024) == std::vector<C>{C::March, C::Below, C::Below, C::March, C::Below});
    CHECK(count_skippable({C::Below, C::March, C::Above}) == 2);
}

TEST_CASE("skip: the skip radius is the L-inf distance to the nearest brick of another class, less one", "[skip]") {
    BrickGrid g;
    g.dims = {23, 9, 14};
    const std::size_t n = std::size_t(g.dims[0]) * g.dims[1] * g.dims[2];
    std::vector<BrickClass> c(n, BrickClass::Below);
    std::mt19937 rng(3);
    for (int i = 0; i < 12; ++i) c[std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)] = BrickClass::March;
    for (int z = 0; z < 4; ++z)  // a slab of Above bricks
        for (int y = 0; y < g.dims[1]; ++y)
            for (int x = 0; x < g.dims[0]; ++x) c[g.index(x, y, z)] = BrickClass::Above;
    const std::vector<int> r = skip_radius(g, c);
    std::size_t large = 0;
    for (int z = 0; z < g.dims[2]; ++z)
        for (int y = 0; y < g.dims[1]; ++y)
            for (int x = 0; x < g.dims[0]; ++x) {
                const std::size_t b = g.index(x, y, z);
                int d = kMaxSkipRadius + 1;  // brute force
                for (int k = 0; k < g.dims[2]; ++k)
                    for (int j = 0; j < g.dims[1]; ++j)
                        for (int i = 0; i < g.dims[0]; ++i)
                            if (c[g.index(i, j, k)] != c[b])
                                d = std::min(d, std::max({std::abs(i - x), std::abs(j - y), std::abs(k - z)}));
                const int expect = c[b] == BrickClass::March ? 0 : std::min(kMaxSkipRadius, d - 1);
                INFO(x << "," << y << "," << z);
                CHECK(r[b] == expect);
                large += r[b] >= 2;
            }
    CHECK(large > n / 10);
}

TEST_CASE("render gl: skipping changes no image, on ML, a CT-like volume and spikes, for every kernel", "[gl][render][skip]") {
    // Each kernel is a section, so each run renders one kernel; the share of renders that
    // skipped something is a property of the registry, so the counts outlive the runs.
    static std::map<std::string, std::pair<int, int>> counts;  // kernel -> renders, skipped
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
            int renders = 0, skipped = 0;
            struct Case {
                const char* name;
                Volume v;
                double iso, distance, azimuth, elevation;
                std::size_t min_hits;
            } cases[] = {{"ML", bcc::test::periodic_coefficients(ml_volume(k), k), 0.5, framing_distance(Box{}, 30), 30, 25, 48 * 48 / 8},
                         {"CT-like", bcc::test::periodic_coefficients(ct_like_volume(k), k), kBoneIso, kBoneView, 30, 25, 48 * 48 / 8},
                         // From two opposite sides: rays in every octant leave bricks on either face.
                         {"spikes", spikes_volume(k), 1e-3, framing_distance(Box{}, 30), 30, 25, 40},
                         {"spikes", spikes_volume(k), 1e-3, framing_distance(Box{}, 30), 210, -25, 40}};
            for (const Case& c : cases) {
                Scene s;
                s.width = s.height = 48;
                s.camera = orbit_camera(c.azimuth, c.elevation, c.distance, 30, box_center(c.v.spec.box));
                s.iso = c.iso;
                const double half_step = 0.5 * world_step(c.v.spec, s.step);
                for (const KernelVariant& kv : fetch_variants(k)) {
                    INFO(to_string(kv) << ", " << c.name << " on " << c.v.spec.size_string() << ", iso " << c.iso
                                       << ", azimuth " << c.azimuth);
                    const Pair p = render_both(c.v, kv, s, false);
                    const Difference d = compare(p.skip, p.plain, true);
                    INFO(p.stats.skippable << " of " << p.stats.bricks << " bricks skippable; " << d.hits
                                           << " hits, worst depth difference " << d.depth << " (half a step "
                                           << half_step << "), colour " << d.colour);
                    CHECK(d.hits > c.min_hits);
                    ++renders;
                    skipped += p.stats.skippable > 0;
                    if (p.stats.skippable == 0) WARN("nothing to skip: the coefficients straddle the iso-value everywhere");
                    CHECK(d.hit_mismatch == 0);
                    CHECK(d.depth <= half_step);
                    CHECK(d.colour <= 1.0 / 255);
                }
            }
            counts[k.name] = {renders, skipped};
        }
        // Not a vacuous comparison: most renders skipped something (once every kernel ran).
        if (counts.size() == kernels().size()) {
            int renders = 0, skipped = 0;
            for (const auto& [name, c] : counts) renders += c.first, skipped += c.second;
            CHECK(skipped * 4 > renders * 3);
        }
    });
}

TEST_CASE("render gl: skipping changes no image with a transfer function, and it does skip", "[gl][render][skip]") {
    TempDir t;
    // Clear air and tissue, a soft shell at the bone's surface, opaque bone.
    std::ofstream(t / "bone.tf") << "-1000 0 0 0 0\n150 0 0 0 0\n300 1 0.9 0.8 0.05\n700 1 1 1 0.6\n";
    const TransferFunction tf = read_transfer_function(t / "bone.tf");
    // As above: per kernel sections, and the registry-wide sums kept across the runs.
    static std::map<std::string, std::pair<double, double>> counts;  // kernel -> skipped, plain reconstructions
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        for (const Kernel& k : kernels()) DYNAMIC_SECTION(k.name) {
            double skipped = 0, plain = 0;
            const Volume v = bcc::test::periodic_coefficients(ct_like_volume(k), k);
            Scene s;
            s.width = s.height = 40;
            s.camera = orbit_camera(30, 25, kBoneView, 30, box_center(v.spec.box));
            for (const bool transfer : {true, false}) {
                if (transfer) s.transfer = tf;
                else {
                    s.transfer.reset();
                    s.iso = kBoneIso;
                }
                const KernelVariant kv{k, Form::PP, Fetch::NN};
                INFO(to_string(kv) << " on " << v.spec.size_string() << (transfer ? ", transfer function" : ", iso"));
                const Pair p = render_both(v, kv, s, true);
                const Difference d = compare(p.skip, p.plain, !transfer);
                double opaque = 0;
                for (float a : p.plain.channel("A")) opaque += a > 0.5f;
                INFO(p.stats.skippable << " of " << p.stats.bricks << " bricks skippable; colour difference "
                                       << d.colour << "; reconstructions " << p.skip_count.reconstructions << " of "
                                       << p.plain_count.reconstructions);
                CHECK(opaque > 40 * 40 / 10);
                CHECK(d.colour <= 1.0 / 255);
                CHECK(d.hit_mismatch == 0);
                // Fewer reconstructions for every kernel; how many fewer depends on how far its
                // prefilter overshoots at the edges (the tricubic ones most).
                CHECK(p.stats.skippable > 0);
                CHECK(p.skip_count.reconstructions > 0);
                CHECK(p.skip_count.reconstructions < p.plain_count.reconstructions);
                skipped += p.skip_count.reconstructions;
                plain += p.plain_count.reconstructions;
                // Per reconstruction the fetches are the kernel's own (Table 1), skipped or not.
                CHECK(p.skip_count.max == p.plain_count.max);
            }
            counts[k.name] = {skipped, plain};
        }
        // Most of the volume is air or tissue: over the registry, well under half of them.
        if (counts.size() == kernels().size()) {
            double skipped = 0, plain = 0;
            for (const auto& [name, c] : counts) skipped += c.first, plain += c.second;
            CHECK(skipped < 0.5 * plain);
        }
    });
}

TEST_CASE("render gl: a step far below a voxel is capped per ray, not overflowed", "[gl][render][skip]") {
    // --step 1e-9 used to overflow the shader's int step count: no ray sampled anything.
    Volume v = resample_function(find_function("sphere"), parse_lattice_size(LatticeKind::CC, "16", Box{}, 2));
    Scene s;
    s.width = s.height = 10;
    s.camera = parse_lookat("0,-3,2,0,0,0", 30);
    s.iso = 0.5;
    with_context(GlBackend::Auto, [&](const GlInfo&) {
        const KernelVariant kv{find_kernel("cc-trilinear"), Form::PP, Fetch::NN};
        const Image normal = GlRayCaster(v, kv, s, ShaderLibrary()).geometry();
        for (const bool skip : {false, true}) {
            Scene tiny = s;
            tiny.step = 1e-9;
            tiny.skip = skip;
            INFO("skip " << skip);
            const Image capped = GlRayCaster(v, kv, tiny, ShaderLibrary()).geometry();
            std::size_t hits = 0, mismatch = 0;
            double worst = 0;
            for (std::size_t i = 0; i < normal.channel("depth").size(); ++i) {
                const float a = normal.channel("depth")[i], b = capped.channel("depth")[i];
                hits += std::isfinite(a);
                mismatch += std::isfinite(a) != std::isfinite(b);
                if (std::isfinite(a) && std::isfinite(b)) worst = std::max(worst, double(std::fabs(a - b)));
            }
            CHECK(hits > 20);
            CHECK(mismatch == 0);
            CHECK(worst <= 0.5 * world_step(v.spec, s.step));
        }
    });
}
