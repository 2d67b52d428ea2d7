#pragma once
// CC and BCC lattice geometry (docs/DESIGN.md §lattices): the one convention everything shares.
//
// CC of n per axis over [a,b]: x_i = a + i (b-a)/(n-1).
// BCC in paper notation nx×ny×nz: a doubled integer grid u = 0..2nx-1, v = 0..2ny-1,
// w = 0..nz-1 (nz even); points have u,v,w all even (primary coset) or all odd
// (secondary). x = a + u (b-a)/(2nx-1), likewise y with 2ny-1 and z with nz-1.
// "Lattice coordinates" below are CC index space or BCC doubled-grid units.
#include <array>
#include <cstdint>
#include <string>

namespace bcc {

enum class LatticeKind { CC, BCC };

const char* to_string(LatticeKind k);
LatticeKind parse_lattice(const std::string& s);  // throws UsageError naming cc|bcc

using Vec3 = std::array<double, 3>;

struct Box {
    Vec3 lo{-1, -1, -1};
    Vec3 hi{1, 1, 1};
    bool operator==(const Box& o) const { return lo == o.lo && hi == o.hi; }
    std::string to_string() const;  // "-1 -1 -1 1 1 1"
    static Box parse(const std::string& s);  // 6 numbers, lo < hi on every axis
};

// The padding resample and plan give a lattice when the user names none, so that what plan
// measures is what resample makes. 0: the prefilter's default clamp boundary keeps the faces
// exact without it (docs/DESIGN.md §prefilter), and padding costs samples a user did not ask for.
constexpr int kDefaultPad = 0;

struct LatticeSpec {
    LatticeKind kind = LatticeKind::CC;
    std::array<int, 3> size{0, 0, 0};  // CC: samples per axis; BCC: paper nx, ny, nz
    Box box;
    int pad = 0;  // extra samples on every side of each coset

    // World distance between neighbouring integer lattice coordinates (doubled grid for BCC).
    Vec3 step() const;
    int coset_count() const { return kind == LatticeKind::BCC ? 2 : 1; }
    // Index extent of one coset without padding: CC size, BCC nx, ny, nz/2.
    std::array<int, 3> coset_dims() const;
    // With padding: coset_dims + 2 pad.
    std::array<int, 3> stored_dims() const;
    std::uint64_t stored_count() const;  // all cosets, padding included
    std::uint64_t sample_count() const;  // inside the box: CC nx ny nz, BCC nx ny nz
    std::string size_string() const;     // "40x40x40", "31x31x62"

    // World position of a (continuous) lattice coordinate and back.
    Vec3 world(const Vec3& lat) const;
    Vec3 to_lattice(const Vec3& x) const;
    // World position of coset c's sample (i,j,k) (i may be negative with padding).
    Vec3 sample_world(int c, int i, int j, int k) const;

    bool operator==(const LatticeSpec& o) const {
        return kind == o.kind && size == o.size && box == o.box && pad == o.pad;
    }
};

// Parses "40" (CC cube), "40x40x40", "31x31x62" (BCC, nz even). Rejects zero, negative,
// odd BCC nz and sizes whose sample count overflows or exceeds `max_samples`.
// check_memory false: the shape only (a file's claim, compared with its grids before the budget).
LatticeSpec parse_lattice_size(LatticeKind kind, const std::string& s, const Box& box, int pad,
                               bool check_memory = true);
// Validation shared by parsing and by files read from disk: validate_shape (sizes, pad,
// box), then the memory budget (util/memory_budget.h).
void validate_spec(const LatticeSpec& spec);
void validate_shape(const LatticeSpec& spec);

// The most samples (all cosets, padding included) one volume may have: the memory budget
// (util/memory_budget.h) at 8 bytes a sample, the samples and the file's copy of them.
std::uint64_t max_samples_in_memory();

}  // namespace bcc
