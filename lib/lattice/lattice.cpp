#include <bccvol/lattice/lattice.h>
#include <bccvol/util/error.h>
#include <bccvol/util/suggest.h>
#include <bccvol/util/memory_budget.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace bcc {

namespace {
// A volume's samples (4 B) and, while it is read or written, the file's copy of them: the
// VDB tree on either side of the reader's pipe, or the tree the writer builds (docs/DESIGN.md §errors-and-outputs).
constexpr unsigned kBytesPerSample = 8;
}  // namespace

const char* to_string(LatticeKind k) { return k == LatticeKind::BCC ? "bcc" : "cc"; }

LatticeKind parse_lattice(const std::string& s) {
    if (s == "cc") return LatticeKind::CC;
    if (s == "bcc") return LatticeKind::BCC;
    throw UsageError("unknown lattice '" + s + "'" + did_you_mean(s, {"cc", "bcc"}) + " (expected cc or bcc)");
}

std::string Box::to_string() const {
    std::ostringstream o;
    o.precision(17);
    o << lo[0] << ' ' << lo[1] << ' ' << lo[2] << ' ' << hi[0] << ' ' << hi[1] << ' ' << hi[2];
    return o.str();
}

Box Box::parse(const std::string& s) {
    std::string t = s;
    for (char& c : t)
        if (c == ',') c = ' ';
    std::istringstream in(t);
    Box b;
    for (double* v : {&b.lo[0], &b.lo[1], &b.lo[2], &b.hi[0], &b.hi[1], &b.hi[2]})
        if (!(in >> *v)) throw UsageError("box '" + s + "': expected 6 numbers 'x0 y0 z0 x1 y1 z1'");
    std::string rest;
    if (in >> rest) throw UsageError("box '" + s + "': expected 6 numbers, given more");
    for (int a = 0; a < 3; ++a)
        if (!(std::isfinite(b.lo[a]) && std::isfinite(b.hi[a]) && b.lo[a] < b.hi[a]))
            throw UsageError("box '" + s + "': expected finite lo < hi on every axis");
    // Past 1e12 a world coordinate leaves too few digits for a sample's place, and a box
    // thinner than 1e-9 of its coordinates has steps below their rounding (issue 17: ±1e300
    // wrote NaN samples).
    for (int a = 0; a < 3; ++a) {
        const double far = std::max(std::fabs(b.lo[a]), std::fabs(b.hi[a]));
        if (far > 1e12) throw UsageError("box '" + s + "': expected coordinates within +-1e12");
        if (b.hi[a] - b.lo[a] < 1e-9 * std::max(1.0, far))
            throw UsageError("box '" + s + "': expected a width of at least 1e-9 of its coordinates on every axis");
    }
    return b;
}

Vec3 LatticeSpec::step() const {
    Vec3 h;
    for (int a = 0; a < 3; ++a) {
        int intervals;
        if (kind == LatticeKind::CC)
            intervals = size[a] - 1;
        else
            intervals = a < 2 ? 2 * size[a] - 1 : size[a] - 1;
        h[a] = intervals > 0 ? (box.hi[a] - box.lo[a]) / intervals : (box.hi[a] - box.lo[a]);
    }
    return h;
}

std::array<int, 3> LatticeSpec::coset_dims() const {
    if (kind == LatticeKind::CC) return size;
    return {size[0], size[1], size[2] / 2};
}

std::array<int, 3> LatticeSpec::stored_dims() const {
    auto d = coset_dims();
    for (int& v : d) v += 2 * pad;
    return d;
}

std::uint64_t LatticeSpec::stored_count() const {
    auto d = stored_dims();
    return std::uint64_t(d[0]) * std::uint64_t(d[1]) * std::uint64_t(d[2]) * coset_count();
}

std::uint64_t LatticeSpec::sample_count() const {
    return std::uint64_t(size[0]) * std::uint64_t(size[1]) * std::uint64_t(size[2]);
}

std::string LatticeSpec::size_string() const {
    return std::to_string(size[0]) + "x" + std::to_string(size[1]) + "x" + std::to_string(size[2]);
}

Vec3 LatticeSpec::world(const Vec3& lat) const {
    const Vec3 h = step();
    return {box.lo[0] + lat[0] * h[0], box.lo[1] + lat[1] * h[1], box.lo[2] + lat[2] * h[2]};
}

Vec3 LatticeSpec::to_lattice(const Vec3& x) const {
    const Vec3 h = step();
    return {(x[0] - box.lo[0]) / h[0], (x[1] - box.lo[1]) / h[1], (x[2] - box.lo[2]) / h[2]};
}

Vec3 LatticeSpec::sample_world(int c, int i, int j, int k) const {
    if (kind == LatticeKind::CC) return world({double(i), double(j), double(k)});
    return world({double(2 * i + c), double(2 * j + c), double(2 * k + c)});
}

std::uint64_t max_samples_in_memory() { return memory_budget() / kBytesPerSample; }

void validate_shape(const LatticeSpec& s) {
    const std::string given = "given " + s.size_string();
    for (int a = 0; a < 3; ++a)
        if (s.size[a] < 2)
            throw Error(std::string(to_string(s.kind)) + " size: expected at least 2 samples per axis, " + given);
    for (int a = 0; a < 3; ++a)  // as parse_lattice_size; keeps stored_dims() and its products in range
        if (s.size[a] > 1000000)
            throw Error(std::string(to_string(s.kind)) + " size: expected at most 1000000 samples per axis, " + given);
    if (s.kind == LatticeKind::BCC && s.size[2] % 2 != 0)
        throw Error("bcc size nx x ny x nz: expected an even nz (two cosets of nz/2 slices), " + given);
    if (s.pad < 0 || s.pad > 64) throw Error("pad: expected 0..64, given " + std::to_string(s.pad));
    for (int a = 0; a < 3; ++a)
        if (!(std::isfinite(s.box.lo[a]) && std::isfinite(s.box.hi[a]) && s.box.lo[a] < s.box.hi[a]))
            throw Error("box: expected finite lo < hi on every axis, given " + s.box.to_string());
}

void validate_spec(const LatticeSpec& s) {
    validate_shape(s);
    // Overflow-safe size check before anything is allocated (docs/DESIGN.md §errors-and-outputs).
    long double n = s.coset_count();
    for (int d : s.stored_dims()) n *= (long double)d;
    char how[96];
    std::snprintf(how, sizeof how, "%.4Lg samples, 4 B each and as much again for the file's copy", n);
    require_memory(double(n * kBytesPerSample), std::string(to_string(s.kind)) + " size " + s.size_string(), how);
}

LatticeSpec parse_lattice_size(LatticeKind kind, const std::string& text, const Box& box, int pad, bool check_memory) {
    LatticeSpec s;
    s.kind = kind;
    s.box = box;
    s.pad = pad;
    const std::string form = kind == LatticeKind::BCC ? "nx x ny x nz (e.g. 31x31x62)" : "n or nx x ny x nz (e.g. 40)";
    std::vector<long long> v;
    std::string cur;
    auto flush = [&] {
        if (cur.empty()) throw UsageError(std::string(to_string(kind)) + " size: expected " + form + ", given '" + text + "'");
        std::size_t used = 0;
        long long x = 0;
        try {
            x = std::stoll(cur, &used);
        } catch (...) {
            used = 0;
        }
        if (used != cur.size())
            throw UsageError(std::string(to_string(kind)) + " size: expected " + form + ", given '" + text + "'");
        v.push_back(x);
        cur.clear();
    };
    for (char c : text) {
        if (c == 'x' || c == 'X' || c == ',')
            flush();
        else
            cur += c;
    }
    flush();
    if (v.size() == 1 && kind == LatticeKind::CC) v = {v[0], v[0], v[0]};
    if (v.size() != 3) throw UsageError(std::string(to_string(kind)) + " size: expected " + form + ", given '" + text + "'");
    for (long long x : v)
        if (x < 2 || x > 1000000)
            throw UsageError(std::string(to_string(kind)) + " size: expected 2..1000000 per axis, given '" + text + "'");
    s.size = {int(v[0]), int(v[1]), int(v[2])};
    try {
        if (check_memory) validate_spec(s);
        else validate_shape(s);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw UsageError(e.what());  // a bad flag value, not a bad file
    }
    return s;
}

}  // namespace bcc
