#include <bccvol/io/vdb_file.h>
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/vdb_transform.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/vdb_guard.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <array>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

namespace bcc {

namespace {

const char* const kLattice = "bccvol:lattice";
const char* const kSize = "bccvol:size";
const char* const kBox = "bccvol:box";
const char* const kPad = "bccvol:pad";

// Written from the spec, so never copied from or into Volume::meta.
bool is_spec_key(const std::string& k) { return k == kLattice || k == kSize || k == kBox || k == kPad; }

void init_openvdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

std::vector<std::string> grid_names(const Volume& v) {
    if (v.spec.kind == LatticeKind::CC) return {"cc"};
    return {"primary", "secondary"};
}

// Coset c's index -> scanner map: the coset's own step and first sample, then the world
// frame (identity: the box). OpenVDB matrices act on row vectors: row a is the image of
// index step a, and the translation is the last row.
openvdb::math::Transform::Ptr coset_transform(const LatticeSpec& s, const WorldFrame& f, int c) {
    const IndexMap m = index_to_scanner(f, s, c);
    const auto& a = m.matrix;
    const Vec3& o = m.origin;
    const openvdb::Mat4d mat(a[0][0], a[1][0], a[2][0], 0.0,  //
                             a[0][1], a[1][1], a[2][1], 0.0,  //
                             a[0][2], a[1][2], a[2][2], 0.0,  //
                             o[0], o[1], o[2], 1.0);
    return openvdb::math::Transform::createLinearTransform(mat);
}

openvdb::CoordBBox coset_bbox(const LatticeSpec& s) {
    const auto d = s.coset_dims();
    const int p = s.pad;
    return openvdb::CoordBBox(openvdb::Coord(-p), openvdb::Coord(d[0] - 1 + p, d[1] - 1 + p, d[2] - 1 + p));
}

// Fills every voxel of bbox as active, leaf by leaf. Not tools::copyFromDense: its
// tolerance test treats NaN as equal to the background, so NaN samples would be stored
// inactive as background and the round trip would not be exact.
openvdb::FloatGrid::Ptr make_grid(const float* data, const openvdb::CoordBBox& bbox) {
    using LeafT = openvdb::FloatTree::LeafNodeType;
    auto grid = openvdb::FloatGrid::create(0.0f);
    auto acc = grid->getAccessor();
    const openvdb::Coord lo = bbox.min(), dim = bbox.dim();
    const std::size_t sx = std::size_t(dim.x()), sxy = sx * std::size_t(dim.y());
    const int L = int(LeafT::DIM);
    auto floor_to_leaf = [L](int v) { return v >= 0 ? v / L * L : -((-v + L - 1) / L) * L; };
    for (int bz = floor_to_leaf(bbox.min().z()); bz <= bbox.max().z(); bz += L)
        for (int by = floor_to_leaf(bbox.min().y()); by <= bbox.max().y(); by += L)
            for (int bx = floor_to_leaf(bbox.min().x()); bx <= bbox.max().x(); bx += L) {
                LeafT* leaf = acc.touchLeaf(openvdb::Coord(bx, by, bz));
                openvdb::CoordBBox part(openvdb::Coord(bx, by, bz), openvdb::Coord(bx + L - 1, by + L - 1, bz + L - 1));
                part.intersect(bbox);
                for (int k = part.min().z(); k <= part.max().z(); ++k)
                    for (int j = part.min().y(); j <= part.max().y(); ++j)
                        for (int i = part.min().x(); i <= part.max().x(); ++i) {
                            const std::size_t src =
                                std::size_t(k - lo.z()) * sxy + std::size_t(j - lo.y()) * sx + std::size_t(i - lo.x());
                            leaf->setValueOn(LeafT::coordToOffset(openvdb::Coord(i, j, k)), data[src]);
                        }
            }
    return grid;
}

openvdb::MetaMap file_metadata(const Volume& v) {
    openvdb::MetaMap meta;
    std::map<std::string, std::string> keys = v.meta;
    put_frame_keys(v.frame, keys);
    put_holds_keys(v.holds, keys);
    for (const auto& [key, value] : keys)
        if (!is_spec_key(key)) meta.insertMeta(key, openvdb::StringMetadata(value));
    meta.insertMeta(kLattice, openvdb::StringMetadata(to_string(v.spec.kind)));
    meta.insertMeta(kSize, openvdb::StringMetadata(v.spec.size_string()));
    meta.insertMeta(kBox, openvdb::StringMetadata(v.spec.box.to_string()));
    meta.insertMeta(kPad, openvdb::Int32Metadata(v.spec.pad));
    return meta;
}

// ---- reading ----

struct FileContents {
    openvdb::MetaMap::Ptr meta;
    openvdb::GridPtrVecPtr grids;
};

// The magic number and format version, checked here so that the commonest damage gets a
// plain message (OpenVDB itself would also log a warning line to stderr first).
void check_header(std::ifstream& in, const std::string& path) {
    unsigned char b[12] = {0};
    in.read(reinterpret_cast<char*>(b), sizeof b);
    const std::size_t n = std::size_t(in.gcount());
    in.clear();
    in.seekg(0);
    const unsigned char magic[8] = {0x20, 0x42, 0x44, 0x56, 0, 0, 0, 0};  // int64 0x56444220, little-endian
    if (n < 8 || std::memcmp(b, magic, 8) != 0)
        throw Error(path + ": expected an OpenVDB file (magic number 'VDB '), found other data");
    const std::uint32_t version = std::uint32_t(b[8]) | std::uint32_t(b[9]) << 8 | std::uint32_t(b[10]) << 16 |
                                  std::uint32_t(b[11]) << 24;
    if (n < 12 || version > openvdb::OPENVDB_FILE_VERSION)
        throw Error(path + ": expected OpenVDB file format version " + std::to_string(openvdb::OPENVDB_FILE_VERSION) +
                    " or earlier, found " + (n < 12 ? std::string("a truncated header") : std::to_string(version)));
}

FileContents load(const std::string& path) {
    init_openvdb();
    check_input_file(path);
    // Read as a stream with exceptions on, not with io::File: OpenVDB does not check
    // every read, so a file cut a few hundred bytes short would otherwise come back with
    // silently wrong values in its last leaves.
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot read '" + path + "': " + std::strerror(errno));
    check_header(in, path);
    try {
        in.exceptions(std::ios::failbit | std::ios::badbit);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        return FileContents{stream.getMetadata(), stream.getGrids()};
    } catch (const openvdb::Exception& e) {
        throw Error(path + ": expected a readable OpenVDB file, found a damaged or foreign one (" + e.what() + ")");
    } catch (const std::bad_alloc&) {
        throw;  // the reader's memory limit, reported as such by the guard
    } catch (const std::exception& e) {
        // Not caught as std::ios_base::failure: with libstdc++'s dual ABI the type thrown
        // by the stream need not match the one this file would name.
        if (in.eof() || in.bad())
            throw Error(path + ": expected a complete OpenVDB file, found one that ends early (truncated or unreadable)");
        throw Error(path + ": expected a readable OpenVDB file, found a damaged one (" + e.what() + ")");
    }
}

std::string describe_grids(const openvdb::GridPtrVec& grids) {
    if (grids.empty()) return "no grids";
    std::string s;
    for (const auto& g : grids) {
        if (!s.empty()) s += ", ";
        s += "'" + g->getName() + "' (" + g->type() + ")";
    }
    return s;
}

// OpenVDB keeps every grid of a name and a lookup by name takes one of them: which one is
// an accident of the file, so a repeated name is refused.
void check_unique_names(const openvdb::GridPtrVec& grids, const std::string& path) {
    std::map<std::string, int> seen;
    for (const auto& g : grids)
        if (++seen[g->getName()] == 2)
            throw Error(path + ": two grids named '" + g->getName() + "'; expected one grid of each name, found " +
                        describe_grids(grids));
}

std::string string_meta(const openvdb::MetaMap& m, const std::string& path, const char* key) {
    auto p = m[key];
    if (!p) throw Error(path + ": expected metadata '" + key + "', found none");
    auto s = openvdb::DynamicPtrCast<const openvdb::StringMetadata>(p);
    if (!s) throw Error(path + ": expected metadata '" + key + "' as a string, found " + p->typeName());
    return s->value();
}

// Parsed and checked, but not against the memory budget: the grids are compared with it
// first, so that a file claiming a size its grids do not have says so.
LatticeSpec spec_from_metadata(const openvdb::MetaMap& m, const std::string& path) {
    LatticeSpec s;
    const std::string lattice = string_meta(m, path, kLattice);
    if (lattice == "cc") s.kind = LatticeKind::CC;
    else if (lattice == "bcc") s.kind = LatticeKind::BCC;
    else throw Error(path + ": bccvol:lattice: expected cc or bcc, found '" + lattice + "'");
    const std::string size = string_meta(m, path, kSize);
    try {
        s = parse_lattice_size(s.kind, size, Box::parse(string_meta(m, path, kBox)), 0, /*check_memory=*/false);
    } catch (const Error& e) {
        throw Error(path + ": unparsable metadata: " + e.what());
    }
    auto pad = openvdb::DynamicPtrCast<const openvdb::Int32Metadata>(m[kPad]);
    if (!pad) throw Error(path + ": expected metadata 'bccvol:pad' as an int32, found " +
                          (m[kPad] ? m[kPad]->typeName() : std::string("none")));
    s.pad = pad->value();
    if (s.pad < 0 || s.pad > 64) throw Error(path + ": bccvol:pad: expected 0..64, found " + std::to_string(s.pad));
    return s;
}

// The active voxels of a tree, tiles included, counted and bounded in 64 bits, serially
// (no TBB in the reader's child). OpenVDB's own evalActiveVoxelBoundingBox and
// CoordBBox::dim() work in int32 and overflow for coordinates near INT_MAX, and a root
// tile's origin in a damaged file need not even be aligned.
struct Extent {
    std::array<std::int64_t, 3> lo{INT64_MAX, INT64_MAX, INT64_MAX}, hi{INT64_MIN, INT64_MIN, INT64_MIN};
    std::uint64_t count = 0;

    void add(const openvdb::Coord& a, const openvdb::Coord& b) {  // one active box, inclusive
        std::uint64_t n = 1;
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], std::int64_t(a[k]));
            hi[k] = std::max(hi[k], std::int64_t(b[k]));
            n *= std::uint64_t(std::int64_t(b[k]) - a[k] + 1);
        }
        count = count + n < count ? UINT64_MAX : count + n;
    }
    void add_tile(const openvdb::Coord& o, std::int64_t span) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], std::int64_t(o[k]));
            hi[k] = std::max(hi[k], std::int64_t(o[k]) + span - 1);
        }
        const std::uint64_t n = std::uint64_t(span) * std::uint64_t(span) * std::uint64_t(span);
        count = count + n < count ? UINT64_MAX : count + n;
    }
    std::int64_t dim(int k) const { return hi[k] - lo[k] + 1; }
    long double volume() const { return (long double)dim(0) * dim(1) * dim(2); }
    // OpenVDB's dense copy steps to max + 1 along each axis (and never ends past INT_MAX):
    // the last root tile's span is kept clear at both ends.
    static constexpr std::int64_t kMost = INT32_MAX - 4096, kLeast = std::int64_t(INT32_MIN) + 4096;
    bool in_range() const {
        for (int k = 0; k < 3; ++k)
            if (lo[k] < kLeast || hi[k] > kMost) return false;
        return true;
    }
    openvdb::CoordBBox bbox() const {  // only when in_range()
        return openvdb::CoordBBox(openvdb::Coord(int(lo[0]), int(lo[1]), int(lo[2])),
                                  openvdb::Coord(int(hi[0]), int(hi[1]), int(hi[2])));
    }
    std::string str() const {
        if (!count) return "nothing";
        std::ostringstream o;
        o << "[" << lo[0] << "," << lo[1] << "," << lo[2] << "]..[" << hi[0] << "," << hi[1] << "," << hi[2] << "]";
        return o.str();
    }
};

Extent active_extent(const openvdb::FloatTree& tree) {
    using RootT = openvdb::FloatTree::RootNodeType;
    using Int2 = RootT::ChildNodeType;
    using Int1 = Int2::ChildNodeType;
    using LeafT = Int1::ChildNodeType;
    Extent e;
    const RootT& root = tree.root();
    for (auto t = root.cbeginValueOn(); t; ++t) e.add_tile(t.getCoord(), Int2::DIM);
    for (auto n2 = root.cbeginChildOn(); n2; ++n2) {
        for (auto t = n2->cbeginValueOn(); t; ++t) e.add_tile(t.getCoord(), Int1::DIM);
        for (auto n1 = n2->cbeginChildOn(); n1; ++n1) {
            for (auto t = n1->cbeginValueOn(); t; ++t) e.add_tile(t.getCoord(), LeafT::DIM);
            for (auto leaf = n1->cbeginChildOn(); leaf; ++leaf) {
                if (leaf->isEmpty()) continue;
                if (leaf->isDense()) {  // bccvol's own files: every inner leaf
                    const openvdb::Coord o = leaf->origin();
                    e.add(o, o.offsetBy(LeafT::DIM - 1));
                    continue;
                }
                for (auto v = leaf->getValueMask().beginOn(); v; ++v) {
                    const openvdb::Coord c = leaf->offsetToGlobalCoord(v.pos());
                    e.add(c, c);
                }
            }
        }
    }
    return e;
}

std::string extent_string(const openvdb::CoordBBox& b) {
    std::ostringstream o;
    o << "[" << b.min().x() << "," << b.min().y() << "," << b.min().z() << "]..[" << b.max().x() << ","
      << b.max().y() << "," << b.max().z() << "]";
    return o.str();
}

// The grid must be the coset the metadata describe: same index box, all of it active,
// and the transform the spec implies (else an edited file would be silently misplaced).
void check_coset_grid(const openvdb::FloatGrid& g, const LatticeSpec& s, const WorldFrame& f, int c,
                      const std::string& path) {
    const auto want = coset_bbox(s);
    const Extent have = active_extent(g.tree());
    const std::string what = path + ": grid '" + g.getName() + "'";
    bool same = have.count == want.volume();
    for (int k = 0; k < 3; ++k) same = same && have.lo[k] == want.min()[k] && have.hi[k] == want.max()[k];
    if (!same)
        throw Error(what + ": expected " + std::to_string(want.volume()) + " active voxels over " + extent_string(want) +
                    " for " + to_string(s.kind) + " " + s.size_string() + " pad " + std::to_string(s.pad) +
                    ", found " + std::to_string(have.count) + " over " + have.str());
    const Vec3 step = s.step();
    const Vec3 fh = f.apply_linear(step);
    const Vec3 h{std::hypot(fh[0], fh[1], fh[2]), std::hypot(fh[0], fh[1], fh[2]), std::hypot(fh[0], fh[1], fh[2])};
    for (const auto& ijk : {openvdb::Coord(0, 0, 0), openvdb::Coord(1, 1, 1)}) {
        const openvdb::Vec3d w = g.indexToWorld(ijk);
        const Vec3 e = f.apply(s.sample_world(c, ijk.x(), ijk.y(), ijk.z()));
        bool at = true;
        for (int a = 0; a < 3; ++a)  // rounding in the map only, relative to step and position
            at = at && std::abs(w[a] - e[a]) <= 1e-9 * std::abs(h[a]) + 1e-12 * std::abs(e[a]);
        if (!at) {
            char buf[256];
            std::snprintf(buf, sizeof buf, ": expected voxel (%d,%d,%d) at world (%.9g,%.9g,%.9g) as bccvol:box and "
                          "bccvol:size imply, found (%.9g,%.9g,%.9g)",
                          ijk.x(), ijk.y(), ijk.z(), e[0], e[1], e[2], w[0], w[1], w[2]);
            throw Error(what + buf);
        }
    }
}

// Below this fraction of active voxels in their bounding box a grid is not a lattice
// volume (bccvol's own are full); reading it densely would allocate for empty space.
constexpr long double kMinFill = 1.0L / 16;

}  // namespace

struct VdbFile::Impl {
    std::string path;
    FileContents contents;
    LatticeSpec spec;
    WorldFrame frame;
    std::map<std::string, std::string> meta;
    openvdb::FloatGrid::ConstPtr grid[2];
    openvdb::CoordBBox bbox[2];  // the stored index box of each coset

    void open_bccvol();
    void open_foreign(bool densify);
};

void VdbFile::Impl::open_bccvol() {
    spec = spec_from_metadata(*contents.meta, path);
    {
        std::map<std::string, std::string> keys;  // the frame's, to place the grids with
        for (auto it = contents.meta->beginMeta(); it != contents.meta->endMeta(); ++it)
            if (auto str = openvdb::DynamicPtrCast<const openvdb::StringMetadata>(it->second))
                keys[it->first] = str->value();
        try {
            frame = take_frame_keys(keys);
        } catch (const Error& e) {
            throw Error(path + ": " + e.what());
        }
    }
    const std::vector<std::string> names =
        spec.kind == LatticeKind::CC ? std::vector<std::string>{"cc"} : std::vector<std::string>{"primary", "secondary"};
    for (int i = 0; i < int(names.size()); ++i) {
        openvdb::GridBase::Ptr base;
        for (const auto& g : *contents.grids)
            if (g->getName() == names[i]) base = g;
        if (!base)
            throw Error(path + ": expected grid '" + names[i] + "' (FloatGrid) for a " + to_string(spec.kind) +
                        " volume, found " + describe_grids(*contents.grids));
        auto g = openvdb::GridBase::grid<openvdb::FloatGrid>(base);
        if (!g) throw Error(path + ": expected grid '" + names[i] + "' to be a FloatGrid, found " + base->type());
        check_coset_grid(*g, spec, frame, i, path);
        grid[i] = g;
        bbox[i] = coset_bbox(spec);
    }
    for (auto it = contents.meta->beginMeta(); it != contents.meta->endMeta(); ++it) {
        if (is_spec_key(it->first)) continue;
        auto str = openvdb::DynamicPtrCast<const openvdb::StringMetadata>(it->second);
        meta[it->first] = str ? str->value() : it->second->str();
    }
}

// A file from another tool: its first FloatGrid, densely over the active bounding box.
// Inactive voxels take the tree's value there (the background, or -background inside a
// level set), as copyToDense gives it.
void VdbFile::Impl::open_foreign(bool densify) {
    openvdb::FloatGrid::Ptr g;
    for (const auto& base : *contents.grids)
        if ((g = openvdb::GridBase::grid<openvdb::FloatGrid>(base))) break;
    if (!g) throw Error(path + ": expected a FloatGrid (or a bccvol file), found " + describe_grids(*contents.grids));
    const std::string what = path + ": grid '" + g->getName() + "'";
    const Extent e = active_extent(g->tree());
    if (!e.count) throw Error(what + ": expected active voxels, found none");
    const auto& xf = g->transform();
    const openvdb::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
    bool axis_aligned = xf.isLinear();
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) axis_aligned = axis_aligned && (r == col ? m(r, col) > 0 : m(r, col) == 0);
    // Any other linear map is the world frame: the box is index times each axis's voxel size,
    // the directions and the translation go to the frame (OpenVDB's row a: index step a's image).
    WorldFrame frame;
    Vec3 voxel{1, 1, 1};
    if (!axis_aligned) {
        const double det = m.getMat3().det();
        if (!xf.isLinear() || !std::isfinite(det) || det == 0)
            throw Error(what + ": expected a linear, invertible transform, found " + xf.mapType() + " " +
                        xf.baseMap()->str());
        for (int a = 0; a < 3; ++a) {
            voxel[a] = std::sqrt(m(a, 0) * m(a, 0) + m(a, 1) * m(a, 1) + m(a, 2) * m(a, 2));
            for (int r = 0; r < 3; ++r) frame.matrix[r][a] = m(a, r) / voxel[a];
            frame.offset[a] = m(3, a);
        }
    }
    const std::string dims = std::to_string(e.dim(0)) + "x" + std::to_string(e.dim(1)) + "x" + std::to_string(e.dim(2));
    const long double fill = (long double)e.count / e.volume();
    if (fill < kMinFill && !densify) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      ": its %llu active voxels fill %.2Lg of their bounding box %s (%s); expected a dense lattice "
                      "volume (at least 1/16 active), or --densify to read the whole box (needs ",
                      (unsigned long long)e.count, fill, e.str().c_str(), dims.c_str());
        throw Error(what + buf + format_bytes(double(8 * e.volume())) + ")");
    }
    for (int k = 0; k < 3; ++k)
        if (e.dim(k) > 1000000)
            throw Error(what + ": expected at most 1000000 voxels per axis, found an active bounding box of " + dims +
                        " over " + e.str());
    if (!e.in_range())
        throw Error(what + ": expected voxel coordinates in [" + std::to_string(Extent::kLeast) + ", " +
                    std::to_string(Extent::kMost) + "], found active voxels over " + e.str());
    LatticeSpec s;
    s.kind = LatticeKind::CC;
    s.size = {int(e.dim(0)), int(e.dim(1)), int(e.dim(2))};
    const openvdb::CoordBBox b = e.bbox();
    if (axis_aligned) {
        const openvdb::Vec3d lo = xf.indexToWorld(b.min()), hi = xf.indexToWorld(b.max());
        s.box.lo = {lo.x(), lo.y(), lo.z()};
        s.box.hi = {hi.x(), hi.y(), hi.z()};
    } else {
        for (int a = 0; a < 3; ++a) {
            s.box.lo[a] = b.min()[a] * voxel[a];
            s.box.hi[a] = b.max()[a] * voxel[a];
        }
    }
    try {
        validate_spec(s);
    } catch (const Error& ex) {
        throw Error(what + ": " + ex.what());
    }
    spec = s;
    grid[0] = g;
    bbox[0] = b;
    meta["bccvol:source"] = "vdb:" + path + ":" + g->getName();
    put_frame_keys(frame, meta);  // to the Volume through the guarded reader's strings
}

VdbFile::VdbFile(const std::string& path, bool densify) : impl_(std::make_unique<Impl>()) {
    Impl& f = *impl_;
    f.path = path;
    f.contents = load(path);
    if (!f.contents.meta || !f.contents.grids) throw Error(path + ": expected an OpenVDB file with grids, found none");
    check_unique_names(*f.contents.grids, path);
    if ((*f.contents.meta)[kLattice]) {
        f.open_bccvol();
        try {
            validate_spec(f.spec);  // the memory budget, now that the grids agree with the size
        } catch (const Error& e) {
            throw Error(path + ": " + e.what());
        }
    } else {
        f.open_foreign(densify);
    }
}

VdbFile::~VdbFile() = default;

const LatticeSpec& VdbFile::spec() const { return impl_->spec; }
const std::map<std::string, std::string>& VdbFile::meta() const { return impl_->meta; }

void VdbFile::copy_slab(int c, int z0, int z1, float* out) const {
    const openvdb::CoordBBox& b = impl_->bbox[c];
    const int depth = b.max().z() - b.min().z() + 1;
    if (c < 0 || c >= impl_->spec.coset_count() || z0 < 0 || z1 > depth || z0 >= z1)
        throw std::logic_error("VdbFile::copy_slab: slices " + std::to_string(z0) + ".." + std::to_string(z1) +
                               " of " + std::to_string(depth));
    const openvdb::CoordBBox slab(openvdb::Coord(b.min().x(), b.min().y(), b.min().z() + z0),
                                  openvdb::Coord(b.max().x(), b.max().y(), b.min().z() + z1 - 1));
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(slab, out);
    openvdb::tools::copyToDense(*impl_->grid[c], dense, /*serial=*/true);
}

int VdbFile::first_z(int c) const { return impl_->bbox[c].min().z(); }

Volume read_vdb_unguarded(const std::string& path, bool densify) {
    const VdbFile f(path, densify);
    Volume v(f.spec());
    v.meta = f.meta();
    v.frame = take_frame_keys(v.meta);  // parsed once already, by the grids' check
    try {
        v.holds = take_holds_keys(v.meta);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    for (int c = 0; c < v.spec.coset_count(); ++c) f.copy_slab(c, 0, v.spec.stored_dims()[2], v.coset[c].data());
    return v;
}


// io::File::write never checks its stream, so a full disk would leave a short file that
// the rename then publishes. This writes the same seekable format (what io::File writes
// through Archive) into a stream that throws on any failure.
class CheckedWriter : public openvdb::io::Archive {
public:
    // compress: zlib (deflate) and the active mask; else OpenVDB's default (blosc when built with
    // it, which is fast but weaker on float data).
    explicit CheckedWriter(bool compress) {
        if (compress) setCompression(openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK);
    }
    void write_file(const std::string& path, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta) const {
        std::ofstream os;
        os.exceptions(std::ios::failbit | std::ios::badbit);
        os.open(path, std::ios::binary | std::ios::trunc);
        Archive::write(os, grids, /*seekable=*/true, meta);
        os.close();
    }
};

void check_vdb_transform(const LatticeSpec& s, const WorldFrame& f, const std::string& path) {
    init_openvdb();
    for (int c = 0; c < s.coset_count(); ++c) {
        try {
            coset_transform(s, f, c);
        } catch (const openvdb::Exception& e) {
            // OpenVDB's own text ("nearly singular matrix") named no file and no step (issue 17).
            const Vec3 h = s.step();
            char b[96];
            std::snprintf(b, sizeof b, "%g x %g x %g", h[0], h[1], h[2]);
            throw Error("cannot write '" + path + "': OpenVDB refuses the lattice's steps " + b + " (" + e.what() + ")");
        }
    }
}

std::uint64_t write_vdb(const Volume& v, const std::string& path, const WriteOptions& o) {

    init_openvdb();
    validate_spec(v.spec);
    check_metadata_size(v.meta, "cannot write '" + path + "'");  // what read_vdb would refuse
    check_vdb_transform(v.spec, v.frame, path);
    AtomicFile out(path);  // first: a bad path fails before any work
    const auto bbox = coset_bbox(v.spec);
    const auto names = grid_names(v);
    openvdb::GridCPtrVec grids;
    std::uint64_t clamped = 0;
    for (int c = 0; c < v.spec.coset_count(); ++c) {
        if (v.coset[c].size() != std::size_t(bbox.volume()))
            throw Error(path + ": coset " + std::to_string(c) + ": expected " + std::to_string(bbox.volume()) +
                        " samples, given " + std::to_string(v.coset[c].size()));
        const std::vector<float> q = o.is_float() ? std::vector<float>() : quantize_samples(v.coset[c], o, clamped);
        auto g = make_grid(o.is_float() ? v.coset[c].data() : q.data(), bbox);
        g->setName(names[c]);
        g->setTransform(coset_transform(v.spec, v.frame, c));
        grids.push_back(g);
    }
    try {
        CheckedWriter(o.compress).write_file(out.path(), grids, file_metadata(v));
    } catch (const std::exception& e) {
        const int err = errno;
        throw Error("cannot write '" + path + "': " + (err ? std::strerror(err) : e.what()));
    }
    out.commit();
    return clamped;
}

}  // namespace bcc
