// bccvol.Volume, read, write, from_numpy and the format table (docs/DESIGN.md §python).
// Cosets are numpy views of the Volume's own storage, indexed [i, j, k] (x first, as
// nibabel and the coset index space of docs/DESIGN.md §lattices): Fortran order over memory whose
// x runs fastest, so no copy is made either way.
#include "py_volume.h"

#include <bccvol_version.h>
#include <bccvol/io/format.h>
#include <bccvol/io/holds_keys.h>
#include <bccvol/io/raw.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/error.h>

#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <sstream>

namespace bcc::py {

using namespace pybind11::literals;

std::string shape_string(const pyb::array& a) {
    std::string s = "(";
    for (pyb::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

void stamp_provenance(Volume& v) {
    std::string cmd = "python3";
    pyb::module_ sys = pyb::module_::import("sys");
    for (const pyb::handle& a : sys.attr("argv")) cmd += " " + pyb::str(a).cast<std::string>();
    v.meta["bccvol:command"] = cmd;
    v.meta["bccvol:version"] = BCCVOL_VERSION;
}

namespace {

// Python sees what a volume holds as the file's keys (docs/formats.md), one dict with the
// provenance, as before the state was a type; assigning them parses them as a reader does.
std::map<std::string, std::string> file_meta(const Volume& v) {
    std::map<std::string, std::string> m = v.meta;
    put_holds_keys(v.holds, m);
    return m;
}

void set_meta(Volume& v, std::map<std::string, std::string> m) {
    v.holds = take_holds_keys(m);
    v.meta = std::move(m);
}

pyb::tuple vec3(const Vec3& x) { return pyb::make_tuple(x[0], x[1], x[2]); }

// Three numbers from a number (every axis) or a sequence of three; `what` names the argument.
Vec3 three(const pyb::handle& o, const char* what) {
    if (pyb::isinstance<pyb::float_>(o) || pyb::isinstance<pyb::int_>(o)) {
        const double d = o.cast<double>();
        return {d, d, d};
    }
    std::vector<double> v;
    try {
        v = o.cast<std::vector<double>>();
    } catch (const pyb::cast_error&) {
    }
    if (v.size() != 3)
        throw UsageError(std::string(what) + ": expected one number or three, given '" + pyb::repr(o).cast<std::string>() + "'");
    return {v[0], v[1], v[2]};
}

// The coset array: stored dims [nx, ny, nz] over the Volume's memory, which `self` keeps alive.
pyb::array coset_array(const pyb::object& self, int c) {
    PyVolume& p = self.cast<PyVolume&>();
    if (c < 0 || c >= p.v.spec.coset_count())
        throw pyb::index_error("coset " + std::to_string(c) + ": a " + to_string(p.v.spec.kind) + " volume has " +
                               std::to_string(p.v.spec.coset_count()));
    const auto d = p.v.spec.stored_dims();
    const pyb::ssize_t f = sizeof(float);
    return pyb::array_t<float>({pyb::ssize_t(d[0]), pyb::ssize_t(d[1]), pyb::ssize_t(d[2])},
                               {f, f * d[0], f * d[0] * d[1]}, p.v.coset[c].data(), self);
}

using FArray = pyb::array_t<float, pyb::array::f_style | pyb::array::forcecast>;

// The lattice extent per axis in lattice coordinates (CC index, BCC doubled grid): box = origin + extent * spacing.
Vec3 extent(const LatticeSpec& s) {
    if (s.kind == LatticeKind::CC) return {double(s.size[0] - 1), double(s.size[1] - 1), double(s.size[2] - 1)};
    return {2.0 * s.size[0] - 1, 2.0 * s.size[1] - 1, double(s.size[2] - 1)};
}

VolumePtr from_numpy(const pyb::object& data, const pyb::object& spacing, const pyb::object& origin,
                     const pyb::object& box, int pad, const std::string& coefficients, const pyb::object& meta,
                     bool allow_nonfinite, const std::string& name) {
    std::vector<FArray> cosets;
    if (pyb::isinstance<pyb::list>(data) || pyb::isinstance<pyb::tuple>(data)) {
        for (const pyb::handle& h : data) cosets.push_back(FArray::ensure(h));
        if (cosets.size() != 2)
            throw UsageError("from_numpy: expected one 3-D array (cc) or two coset arrays (bcc), given " +
                             std::to_string(cosets.size()) + " arrays");
    } else {
        cosets.push_back(FArray::ensure(data));
    }
    for (const FArray& a : cosets)
        if (!a || a.ndim() != 3)
            throw UsageError("from_numpy: expected 3-D arrays indexed [x, y, z], given " +
                             (a ? "shape " + shape_string(a) : std::string("something that is not an array")));
    if (cosets.size() == 2 && !(cosets[0].shape(0) == cosets[1].shape(0) && cosets[0].shape(1) == cosets[1].shape(1) &&
                                cosets[0].shape(2) == cosets[1].shape(2)))
        throw UsageError("from_numpy: expected two bcc cosets of one shape, given " + shape_string(cosets[0]) + " and " +
                         shape_string(cosets[1]));
    if (pad < 0) throw UsageError("from_numpy: pad: expected 0 or more, given " + std::to_string(pad));
    LatticeSpec spec;
    spec.kind = cosets.size() == 2 ? LatticeKind::BCC : LatticeKind::CC;
    spec.pad = pad;
    for (int a = 0; a < 3; ++a) {
        const long n = long(cosets[0].shape(a)) - 2L * pad;
        if (n < 1 || n > (1L << 30))
            throw UsageError("from_numpy: shape " + shape_string(cosets[0]) + " with pad " + std::to_string(pad) +
                             ": expected at least one sample inside the padding on every axis");
        spec.size[a] = spec.kind == LatticeKind::BCC && a == 2 ? int(2 * n) : int(n);
    }
    if (!box.is_none()) {
        if (!spacing.is_none() || !origin.is_none())
            throw UsageError("from_numpy: box and spacing/origin both say where the samples are: expected one of them");
        std::vector<double> b;
        if (pyb::len(box) == 2) {
            const Vec3 lo = three(box[pyb::int_(0)], "box lo"), hi = three(box[pyb::int_(1)], "box hi");
            b = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
        } else {
            b = box.cast<std::vector<double>>();
        }
        std::ostringstream s;
        s.precision(17);
        for (double x : b) s << x << ' ';
        spec.box = Box::parse(s.str());
    } else {
        const Vec3 h = spacing.is_none() ? Vec3{1, 1, 1} : three(spacing, "spacing");
        const Vec3 o = origin.is_none() ? Vec3{0, 0, 0} : three(origin, "origin");
        const Vec3 e = extent(spec);
        for (int a = 0; a < 3; ++a) {
            spec.box.lo[a] = o[a];
            spec.box.hi[a] = o[a] + e[a] * h[a];
        }
    }
    auto p = std::make_shared<PyVolume>();
    p->name = name;
    p->v = Volume(spec);  // validate_spec: the shape, the box, the memory budget, as for a file
    for (int c = 0; c < spec.coset_count(); ++c)
        std::memcpy(p->v.coset[c].data(), cosets[c].data(), p->v.coset[c].size() * sizeof(float));
    if (!meta.is_none()) set_meta(p->v, meta.cast<std::map<std::string, std::string>>());
    if (coefficients != p->v.holds.name())  // the argument says what the values are; meta's method would not describe them
        p->v.holds = coefficients == "samples" ? Holds::samples() : Holds::coefficients(coefficients, UnknownMethod{});
    if (!allow_nonfinite) check_finite(p->v, name);
    return p;
}

VolumePtr read(const std::string& path, const std::string& dims, const std::string& type, const std::string& spacing,
               const std::string& endian) {
    std::unique_ptr<RawLayout> raw;
    if (!dims.empty() || !type.empty()) {
        if (dims.empty() || type.empty()) throw UsageError("raw input: expected both --dims and --type");
        raw = std::make_unique<RawLayout>(parse_raw_layout(dims, type, spacing.empty() ? "1" : spacing, endian));
    }
    auto p = std::make_shared<PyVolume>();
    p->v = read_volume(path, raw.get());
    p->name = path;
    return p;
}

pyb::list formats() {
    pyb::list out;
    for (const VolumeFormat& f : volume_formats()) {
        std::vector<std::string> lat;
        for (LatticeKind k : f.lattices) lat.push_back(to_string(k));
        out.append(pyb::dict("name"_a = f.name, "extensions"_a = f.extensions, "write_extension"_a = f.write_extension,
                             "writable"_a = f.write != nullptr, "lattices"_a = lat, "needs_layout"_a = f.needs_layout));
    }
    return out;
}

}  // namespace

void add_volume(pyb::module_& m) {
    pyb::class_<PyVolume, VolumePtr>(m, "Volume", R"doc(
A CC or BCC volume: the library's bcc::Volume (docs/DESIGN.md §lattices).

Its lattice is `kind` ('cc' or 'bcc'), `size` (CC samples per axis; BCC the paper's
nx, ny, nz), `box` (world lo, hi), `steps` (world distance between neighbouring lattice
coordinates: CC index, BCC doubled grid) and `pad`. `coset(c)` is coset c's samples,
padding included, as a float32 numpy array indexed [i, j, k] that shares the volume's
memory (writing to it changes the volume). `meta` is the provenance the file carries
(bccvol:coefficients, bccvol:source, bccvol:command, ...); `coefficients` says what the
samples are: 'samples', or the kernel whose coefficients they are.
)doc")
        .def_property_readonly("kind", [](const PyVolume& p) { return std::string(to_string(p.v.spec.kind)); },
                               "'cc' or 'bcc'")
        .def_property_readonly("size", [](const PyVolume& p) { return pyb::make_tuple(p.v.spec.size[0], p.v.spec.size[1], p.v.spec.size[2]); },
                               "CC: samples per axis; BCC: the paper's nx, ny, nz (nz even)")
        .def_property_readonly("size_string", [](const PyVolume& p) { return p.v.spec.size_string(); },
                               "the size as the CLI prints it: '40x40x40'")
        .def_property_readonly("box", [](const PyVolume& p) { return pyb::make_tuple(vec3(p.v.spec.box.lo), vec3(p.v.spec.box.hi)); },
                               "((x0, y0, z0), (x1, y1, z1)): the world box the samples span (padding outside it)")
        .def_property_readonly("steps", [](const PyVolume& p) { return vec3(p.v.spec.step()); },
                               "world distance between neighbouring lattice coordinates (BCC: the doubled grid)")
        .def_property_readonly("frame", [](const PyVolume& p) {
            const WorldFrame& f = p.v.frame;
            pyb::list rows;
            for (int r = 0; r < 3; ++r)
                rows.append(pyb::make_tuple(f.matrix[r][0], f.matrix[r][1], f.matrix[r][2], f.offset[r]));
            rows.append(pyb::make_tuple(0.0, 0.0, 0.0, 1.0));
            pyb::dict d;
            d["affine"] = rows;
            d["space"] = f.space;
            d["sform_code"] = f.sform_code;
            d["qform_code"] = f.qform_code;
            return d;
        }, "the world frame (DESIGN §lattices): 'affine', 4 rows mapping box coordinates (x, y, z, 1) to the "
           "scanner space the source came from, the NRRD 'space' it is in ('' for none) and the NIfTI "
           "sform/qform codes; the identity for a volume with none (functions, from_numpy)")
        .def_property_readonly("pad", [](const PyVolume& p) { return p.v.spec.pad; }, "samples of padding on every side of each coset")
        .def_property_readonly("coset_count", [](const PyVolume& p) { return p.v.spec.coset_count(); }, "1 (cc) or 2 (bcc)")
        .def_property_readonly("stored_dims", [](const PyVolume& p) { auto d = p.v.spec.stored_dims(); return pyb::make_tuple(d[0], d[1], d[2]); },
                               "shape of each coset array, padding included")
        .def_property_readonly("sample_count", [](const PyVolume& p) { return p.v.spec.sample_count(); },
                               "samples inside the box (CC nx ny nz, BCC nx ny nz)")
        .def_property_readonly("coefficients", [](const PyVolume& p) { return p.v.holds.name(); },
                               "'samples', or the kernel whose coefficients the volume holds")
        .def_property("meta", [](const PyVolume& p) { return file_meta(p.v); },
                      [](PyVolume& p, const std::map<std::string, std::string>& m) { set_meta(p.v, m); },
                      "provenance and coefficient state as the file's keys (a copy; assign a dict to replace it)")
        .def_property_readonly("name", [](const PyVolume& p) { return p.name; }, "the path read, or from_numpy's name: what messages call it")
        // The world frame (h/frame, issue 20) will be exposed here as a property `frame`, next to box and steps.
        .def("coset", &coset_array, "c"_a = 0, "Coset c (0 primary, 1 BCC secondary) as a float32 [i, j, k] view, no copy.")
        .def_property_readonly("cosets", [](const pyb::object& self) {
            pyb::list l;
            for (int c = 0; c < self.cast<PyVolume&>().v.spec.coset_count(); ++c) l.append(coset_array(self, c));
            return l;
        }, "every coset as coset(c) gives it")
        .def("sample_world", [](const PyVolume& p, int c, int i, int j, int k) { return vec3(p.v.spec.sample_world(c, i, j, k)); },
             "c"_a, "i"_a, "j"_a, "k"_a, "World position of coset c's sample (i, j, k); i, j, k from -pad, as coset(c)[i + pad, ...].")
        .def("world_points", [](const PyVolume& p, int c) {
            const auto d = p.v.spec.stored_dims();
            pyb::array_t<double> out({pyb::ssize_t(d[0]), pyb::ssize_t(d[1]), pyb::ssize_t(d[2]), pyb::ssize_t(3)},
                                     {8 * 3, 8 * 3 * d[0], 8 * 3 * d[0] * d[1], 8});
            double* o = out.mutable_data();
            const int pd = p.v.spec.pad;
            for (int k = 0; k < d[2]; ++k)
                for (int j = 0; j < d[1]; ++j)
                    for (int i = 0; i < d[0]; ++i, o += 3) {
                        const Vec3 x = p.v.spec.sample_world(c, i - pd, j - pd, k - pd);
                        o[0] = x[0], o[1] = x[1], o[2] = x[2];
                    }
            return out;
        }, "c"_a = 0, "World positions of coset c's stored samples, shape stored_dims + (3,), indexed like coset(c).")
        .def("copy", [](const PyVolume& p) { return std::make_shared<PyVolume>(p); }, "An independent copy.")
        .def("write", [](PyVolume& p, const std::string& path) {
            stamp_provenance(p.v);
            write_volume(p.v, path);
        }, "path"_a, R"doc(
Writes the volume atomically in the format its extension names (bccvol.formats(): .vdb
for cc and bcc, .nrrd for cc), stamping bccvol:version and bccvol:command (this
interpreter's argv). ValueError when no format writes that name or holds this lattice.
)doc")
        .def("__repr__", [](const PyVolume& p) {
            return "<bccvol.Volume " + std::string(to_string(p.v.spec.kind)) + " " + p.v.spec.size_string() + " pad " +
                   std::to_string(p.v.spec.pad) + ", " + p.v.holds.name() + ", box " + p.v.spec.box.to_string() + ">";
        });

    m.def("read", &read, "path"_a, pyb::kw_only(), "dims"_a = "", "type"_a = "", "spacing"_a = "", "endian"_a = "little",
          R"doc(
Reads a volume in any format the CLI reads (bccvol.formats(): VDB, NRRD, NIfTI, and raw
data with dims='256x256x108', type='int16', spacing='0.9,0.9,1.5', endian='little' as
the CLI's --dims/--type/--spacing/--endian). bccvol.Error, with the CLI's message, when
the file cannot be read or is not one of them.
)doc");
    m.def("from_numpy", &from_numpy, "data"_a, pyb::kw_only(), "spacing"_a = pyb::none(), "origin"_a = pyb::none(),
          "box"_a = pyb::none(), "pad"_a = 0, "coefficients"_a = "samples", "meta"_a = pyb::none(),
          "allow_nonfinite"_a = false, "name"_a = "<numpy>", R"doc(
A Volume from numpy, validated as a file's lattice is (shape, box, memory budget, finite).

data: one 3-D array indexed [x, y, z] for CC, or a pair (primary, secondary) of BCC coset
arrays of one shape [nx, ny, nz/2] (paper size nx x ny x nz); padding included when pad > 0.
Where the samples are: spacing (one number or three: the world distance between
neighbouring lattice coordinates, BCC doubled grid, as Volume.steps) and origin (the
world position of sample (0, 0, 0), default 0), or box ((x0, y0, z0), (x1, y1, z1)).
coefficients: what the values are ('samples', or a kernel's name). The data are copied
(as float32) into the Volume. bccvol.Error for NaN/Inf unless allow_nonfinite.
)doc");
    m.def("formats", &formats, "The volume formats (lib/io's table): name, extensions, writable, lattices.");
}

}  // namespace bcc::py
