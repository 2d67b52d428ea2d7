#include <io/vdb_file.h>
#include <io/atomic_file.h>
#include <util/error.h>

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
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

// Coset c's index -> world map: a scale by the coset's own step and a translation to its
// first sample. OpenVDB matrices act on row vectors, so the translation is the last row.
openvdb::math::Transform::Ptr coset_transform(const LatticeSpec& s, int c) {
    const Vec3 h = s.step();
    const double m = s.kind == LatticeKind::BCC ? 2.0 : 1.0;
    const Vec3 o = s.sample_world(c, 0, 0, 0);
    const openvdb::Mat4d mat(m * h[0], 0.0, 0.0, 0.0,  //
                             0.0, m * h[1], 0.0, 0.0,  //
                             0.0, 0.0, m * h[2], 0.0,  //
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
    for (const auto& [key, value] : v.meta)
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
    check_readable(path);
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

std::string string_meta(const openvdb::MetaMap& m, const std::string& path, const char* key) {
    auto p = m[key];
    if (!p) throw Error(path + ": expected metadata '" + key + "', found none");
    auto s = openvdb::DynamicPtrCast<const openvdb::StringMetadata>(p);
    if (!s) throw Error(path + ": expected metadata '" + key + "' as a string, found " + p->typeName());
    return s->value();
}

LatticeSpec spec_from_metadata(const openvdb::MetaMap& m, const std::string& path) {
    LatticeSpec s;
    const std::string lattice = string_meta(m, path, kLattice);
    if (lattice == "cc") s.kind = LatticeKind::CC;
    else if (lattice == "bcc") s.kind = LatticeKind::BCC;
    else throw Error(path + ": bccvol:lattice: expected cc or bcc, found '" + lattice + "'");
    const std::string size = string_meta(m, path, kSize);
    try {
        s = parse_lattice_size(s.kind, size, Box::parse(string_meta(m, path, kBox)), 0);
    } catch (const Error& e) {
        throw Error(path + ": unparsable metadata: " + e.what());
    }
    auto pad = openvdb::DynamicPtrCast<const openvdb::Int32Metadata>(m[kPad]);
    if (!pad) throw Error(path + ": expected metadata 'bccvol:pad' as an int32, found " +
                          (m[kPad] ? m[kPad]->typeName() : std::string("none")));
    s.pad = pad->value();
    try {
        validate_spec(s);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    return s;
}

std::string bbox_string(const openvdb::CoordBBox& b) {
    std::ostringstream o;
    o << "[" << b.min().x() << "," << b.min().y() << "," << b.min().z() << "]..[" << b.max().x() << ","
      << b.max().y() << "," << b.max().z() << "]";
    return o.str();
}

// The grid must be the coset the metadata describe: same index box, all of it active,
// and the transform the spec implies (else an edited file would be silently misplaced).
void check_coset_grid(const openvdb::FloatGrid& g, const LatticeSpec& s, int c, const std::string& path) {
    const auto want = coset_bbox(s);
    const auto have = g.evalActiveVoxelBoundingBox();
    const std::string what = path + ": grid '" + g.getName() + "'";
    if (have != want || g.activeVoxelCount() != want.volume())
        throw Error(what + ": expected " + std::to_string(want.volume()) + " active voxels over " + bbox_string(want) +
                    " for " + to_string(s.kind) + " " + s.size_string() + " pad " + std::to_string(s.pad) +
                    ", found " + std::to_string(g.activeVoxelCount()) + " over " + bbox_string(have));
    const Vec3 h = s.step();
    for (const auto& ijk : {openvdb::Coord(0, 0, 0), openvdb::Coord(1, 1, 1)}) {
        const openvdb::Vec3d w = g.indexToWorld(ijk);
        const Vec3 e = s.sample_world(c, ijk.x(), ijk.y(), ijk.z());
        bool same = true;
        for (int a = 0; a < 3; ++a)  // rounding in the map only, relative to step and position
            same = same && std::abs(w[a] - e[a]) <= 1e-9 * std::abs(h[a]) + 1e-12 * std::abs(e[a]);
        if (!same) {
            char buf[256];
            std::snprintf(buf, sizeof buf, ": expected voxel (%d,%d,%d) at world (%.9g,%.9g,%.9g) as bccvol:box and "
                          "bccvol:size imply, found (%.9g,%.9g,%.9g)",
                          ijk.x(), ijk.y(), ijk.z(), e[0], e[1], e[2], w[0], w[1], w[2]);
            throw Error(what + buf);
        }
    }
}

void copy_to(const openvdb::FloatGrid& g, const openvdb::CoordBBox& bbox, float* data) {
    openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(bbox, data);
    openvdb::tools::copyToDense(g, dense);
}

Volume read_bccvol(const FileContents& c, const std::string& path) {
    Volume v(spec_from_metadata(*c.meta, path));
    const auto names = grid_names(v);
    for (int i = 0; i < int(names.size()); ++i) {
        openvdb::GridBase::Ptr base;
        for (const auto& g : *c.grids)
            if (g->getName() == names[i]) base = g;
        if (!base)
            throw Error(path + ": expected grid '" + names[i] + "' (FloatGrid) for a " + to_string(v.spec.kind) +
                        " volume, found " + describe_grids(*c.grids));
        auto grid = openvdb::GridBase::grid<openvdb::FloatGrid>(base);
        if (!grid)
            throw Error(path + ": expected grid '" + names[i] + "' to be a FloatGrid, found " + base->type());
        check_coset_grid(*grid, v.spec, i, path);
        copy_to(*grid, coset_bbox(v.spec), v.coset[i].data());
    }
    for (auto it = c.meta->beginMeta(); it != c.meta->endMeta(); ++it) {
        if (is_spec_key(it->first)) continue;
        auto s = openvdb::DynamicPtrCast<const openvdb::StringMetadata>(it->second);
        v.meta[it->first] = s ? s->value() : it->second->str();
    }
    return v;
}

// A file from another tool: its first FloatGrid, densely over the active bounding box.
// Inactive voxels take the tree's value there (the background, or -background inside a
// level set), as copyToDense gives it.
Volume read_foreign(const FileContents& c, const std::string& path) {
    openvdb::FloatGrid::Ptr grid;
    for (const auto& g : *c.grids)
        if ((grid = openvdb::GridBase::grid<openvdb::FloatGrid>(g))) break;
    if (!grid)
        throw Error(path + ": expected a FloatGrid (or a bccvol file), found " + describe_grids(*c.grids));
    const std::string what = path + ": grid '" + grid->getName() + "'";
    const auto bbox = grid->evalActiveVoxelBoundingBox();
    if (bbox.empty()) throw Error(what + ": expected active voxels, found none");
    const auto& xf = grid->transform();
    const openvdb::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
    bool axis_aligned = xf.isLinear();
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) axis_aligned = axis_aligned && (r == col ? m(r, col) > 0 : m(r, col) == 0);
    if (!axis_aligned)
        throw Error(what + ": expected an axis-aligned linear transform with positive voxel sizes, found " +
                    xf.mapType() + " " + xf.baseMap()->str());
    LatticeSpec s;
    s.kind = LatticeKind::CC;
    const auto dim = bbox.dim();
    s.size = {dim.x(), dim.y(), dim.z()};
    const openvdb::Vec3d lo = xf.indexToWorld(bbox.min()), hi = xf.indexToWorld(bbox.max());
    s.box.lo = {lo.x(), lo.y(), lo.z()};
    s.box.hi = {hi.x(), hi.y(), hi.z()};
    Volume v;
    try {
        v = Volume(s);
    } catch (const Error& e) {
        throw Error(what + ": " + e.what());
    }
    copy_to(*grid, bbox, v.coset[0].data());
    v.meta["bccvol:source"] = "vdb:" + path + ":" + grid->getName();
    return v;
}

}  // namespace

// io::File::write never checks its stream, so a full disk would leave a short file that
// the rename then publishes. This writes the same seekable format (what io::File writes
// through Archive) into a stream that throws on any failure.
class CheckedWriter : public openvdb::io::Archive {
public:
    void write_file(const std::string& path, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta) const {
        std::ofstream os;
        os.exceptions(std::ios::failbit | std::ios::badbit);
        os.open(path, std::ios::binary | std::ios::trunc);
        Archive::write(os, grids, /*seekable=*/true, meta);
        os.close();
    }
};

void write_vdb(const Volume& v, const std::string& path) {
    init_openvdb();
    validate_spec(v.spec);
    AtomicFile out(path);  // first: a bad path fails before any work
    const auto bbox = coset_bbox(v.spec);
    const auto names = grid_names(v);
    openvdb::GridCPtrVec grids;
    for (int c = 0; c < v.spec.coset_count(); ++c) {
        if (v.coset[c].size() != std::size_t(bbox.volume()))
            throw Error(path + ": coset " + std::to_string(c) + ": expected " + std::to_string(bbox.volume()) +
                        " samples, given " + std::to_string(v.coset[c].size()));
        auto g = make_grid(v.coset[c].data(), bbox);
        g->setName(names[c]);
        g->setTransform(coset_transform(v.spec, c));
        grids.push_back(g);
    }
    try {
        CheckedWriter().write_file(out.path(), grids, file_metadata(v));
    } catch (const std::exception& e) {
        const int err = errno;
        throw Error("cannot write '" + path + "': " + (err ? std::strerror(err) : e.what()));
    }
    out.commit();
}

Volume read_vdb(const std::string& path) {
    const FileContents c = load(path);
    if (!c.meta || !c.grids) throw Error(path + ": expected an OpenVDB file with grids, found none");
    if ((*c.meta)[kLattice]) return read_bccvol(c, path);
    return read_foreign(c, path);
}

}  // namespace bcc
