#include <bccvol/io/format.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/nifti.h>
#include <bccvol/io/nrrd.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/util/error.h>
#include <bccvol/util/suggest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace bcc {

namespace {

// The frame travels as file metadata through the guarded reader's child (strings only).
Volume read_vdb_file(const std::string& path, const RawLayout*) {
    Volume v = read_vdb(path);
    try {
        v.frame = take_frame_keys(v.meta);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    return v;
}
std::uint64_t write_vdb_file(const Volume& v, const std::string& path, const WriteOptions& o) { return write_vdb(v, path, o); }
std::uint64_t write_nrrd_file(const Volume& v, const std::string& path, const WriteOptions& o) { return write_nrrd(v, path, o); }
std::uint64_t write_nifti_file(const Volume& v, const std::string& path, const WriteOptions& o) { return write_nifti(v, path, o); }
Volume read_nrrd_file(const std::string& path, const RawLayout*) { return read_nrrd(path); }
Volume read_raw_file(const std::string& path, const RawLayout* layout) { return read_raw(path, *layout); }
Volume read_nifti_file(const std::string& path, const RawLayout*) { return read_nifti(path); }

bool ends_with_nocase(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (std::size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower((unsigned char)s[s.size() - suffix.size() + i]) != suffix[i]) return false;
    return true;
}

std::string join(const std::vector<std::string>& v, const char* sep, const char* last) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? last : sep) + v[i];
    return s;
}

std::string lattice_list(const VolumeFormat& f) {
    std::vector<std::string> names;
    for (LatticeKind k : f.lattices) names.push_back(to_string(k));
    return join(names, ", ", " and ");
}

bool holds_every_lattice(const VolumeFormat& f) { return f.holds(LatticeKind::CC) && f.holds(LatticeKind::BCC); }

}  // namespace

bool VolumeFormat::holds(LatticeKind k) const { return std::find(lattices.begin(), lattices.end(), k) != lattices.end(); }

const std::vector<VolumeFormat>& volume_formats() {
    // OpenVDB writes the int64 magic 0x56444220 ("VDB ") in little-endian order.
    static const std::vector<VolumeFormat> formats = {
        {"VDB", {".vdb"}, std::string("\x20\x42\x44\x56\0\0\0\0", 8), read_vdb_file, write_vdb_file, ".vdb",
         {LatticeKind::CC, LatticeKind::BCC}, false, "", nullptr, false, true, true},
        {"NRRD", {".nrrd", ".nhdr"}, "NRRD000", read_nrrd_file, write_nrrd_file, ".nrrd",
         {LatticeKind::CC, LatticeKind::BCC}, false, "",
         nullptr, false, true, true},
        // Its magic is not at the start. Written by name: .nii.gz compressed, .nii not.
        {"NIfTI", {".nii", ".nii.gz"}, "", read_nifti_file, write_nifti_file, ".nii.gz", {LatticeKind::CC}, false, "",
         looks_like_nifti, true, true, false},
        {"raw", {}, "", read_raw_file, nullptr, "", {LatticeKind::CC}, true, "raw with --dims/--type"},
    };
    return formats;
}

const VolumeFormat* format_by_content(const std::string& path) {
    // A FIFO or a device is refused here, at once: the sniff must never block or read forever.
    InputFile in = open_input_file(path);
    std::string head(64, '\0');
    head.resize(std::fread(&head[0], 1, head.size(), in.file.get()));
    in.file.reset();
    for (const VolumeFormat& v : volume_formats())
        if (!v.magic.empty() && head.compare(0, v.magic.size(), v.magic) == 0) return &v;
    for (const VolumeFormat& v : volume_formats())
        if (v.detect && v.detect(path)) return &v;
    return nullptr;
}

const VolumeFormat* format_by_extension(const std::string& path, bool write) {
    for (const VolumeFormat& f : volume_formats()) {
        if (write) {
            if (f.write && ends_with_nocase(path, f.write_extension)) return &f;
            if (f.write && f.writes_every_extension)
                for (const std::string& e : f.extensions)
                    if (ends_with_nocase(path, e)) return &f;
            continue;
        }
        for (const std::string& e : f.extensions)
            if (ends_with_nocase(path, e)) return &f;
    }
    return nullptr;
}

const VolumeFormat& layout_format() {
    for (const VolumeFormat& f : volume_formats())
        if (f.needs_layout) return f;
    throw std::logic_error("volume_formats(): no format is read with a layout");
}

std::string readable_formats(bool with_layout) {
    std::vector<std::string> names;
    for (const VolumeFormat& f : volume_formats())
        if (!f.needs_layout) names.insert(names.end(), f.extensions.begin(), f.extensions.end());
    std::string s = join(names, ", ", ", ");
    if (with_layout) s += std::string(", or ") + layout_format().layout_help;
    return s;
}

// ".nii/.nii.gz" for a format that writes every name it reads, else its write extension.
std::string written_names(const VolumeFormat& f) {
    return f.writes_every_extension ? join(f.extensions, "/", "/") : f.write_extension;
}

std::string writable_formats() {
    std::vector<std::string> all, limited;
    for (const VolumeFormat& f : volume_formats()) {
        if (!f.write) continue;
        if (holds_every_lattice(f))
            all.push_back(written_names(f));
        else
            limited.push_back(written_names(f) + " for " + lattice_list(f));
    }
    all.insert(all.end(), limited.begin(), limited.end());
    return "(" + join(all, "; ", "; ") + ")";
}

std::string writable_formats_for(LatticeKind kind) {
    std::vector<std::string> names;
    for (const VolumeFormat& f : volume_formats())
        if (f.write && f.holds(kind)) names.push_back(written_names(f));
    return join(names, ", ", " or ");
}

void check_write_options(const std::string& path, const WriteOptions& o) {
    if (!o.type.empty()) check_output_type(o.type);
    const VolumeFormat* f = format_by_extension(path, true);
    if (!f) return;  // check_volume_name says what is wrong with the name
    if (!o.is_float() && !f->typed_output)
        throw UsageError("output '" + path + "': " + f->name + " stores float32 samples; expected --output-type float32, given " +
                         o.type + " (write .nrrd, .nii or .vdb for integer samples)");
    if (o.compress && !f->compress_option)
        throw UsageError("output '" + path + "': --compress is for .nrrd and .vdb outputs; " + f->name +
                         " is compressed by its name (expected a .nii.gz name)");
}

void check_volume_name(const std::string& path, LatticeKind kind) {
    const std::string expected = "expected a " + writable_formats_for(kind) + " file name (the formats that hold " +
                                 to_string(kind) + ")";
    const VolumeFormat* f = format_by_extension(path, true);
    if (!f) {
        // A mistyped extension (".nrd", ".vbd"): the writable one it is closest to.
        const std::size_t slash = path.find_last_of('/'), dot = path.find('.', slash == std::string::npos ? 0 : slash + 1);
        std::vector<std::string> exts;
        for (const VolumeFormat& g : volume_formats())
            if (g.write) exts.push_back(g.write_extension);
        std::string hint = dot == std::string::npos ? "" : did_you_mean(path.substr(dot), exts);
        if (!hint.empty()) hint = ";" + hint.substr(1);
        throw UsageError("output '" + path + "': " + expected + hint);
    }
    if (!f->holds(kind)) {
        std::string how;
        if (kind == LatticeKind::BCC)
            how = " (to make a cc one: bccvol resample IN.vdb --like SCAN -o " + path +
                  ", or --lattice cc --size N -o " + path + ")";
        throw UsageError("output '" + path + "': " + f->name + " cannot hold " + to_string(kind) + "; " + expected + how);
    }
}

const std::vector<ImageFormat>& image_formats() {
    static const std::vector<ImageFormat> formats = {
        {"PNG", ImageKind::Png, {".png"}},
        {"EXR", ImageKind::Exr, {".exr"}},
    };
    return formats;
}

const ImageFormat* image_format_by_extension(const std::string& path) {
    for (const ImageFormat& f : image_formats())
        for (const std::string& e : f.extensions)
            if (path.size() > e.size() && ends_with_nocase(path, e)) return &f;
    return nullptr;
}

namespace {

std::string extensions_of(const std::vector<ImageKind>& kinds) {
    std::vector<std::string> names;
    for (const ImageFormat& f : image_formats())
        if (kinds.empty() || std::find(kinds.begin(), kinds.end(), f.kind) != kinds.end())
            names.insert(names.end(), f.extensions.begin(), f.extensions.end());
    return join(names, ", ", " or ");
}

}  // namespace

std::string image_extensions() { return extensions_of({}); }

ImageKind check_image_name(const std::string& path, const char* option, const std::vector<ImageKind>& allowed) {
    const ImageFormat* f = image_format_by_extension(path);
    if (!f || (!allowed.empty() && std::find(allowed.begin(), allowed.end(), f->kind) == allowed.end()))
        throw UsageError(std::string(option) + " '" + path + "': expected a " + extensions_of(allowed) + " file name");
    return f->kind;
}

}  // namespace bcc
