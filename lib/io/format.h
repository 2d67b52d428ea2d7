#pragma once
// The volume file formats as data: one row per format says how a file of it is recognised
// (magic bytes, extensions), who reads and writes it, and which lattices it can hold.
// read_volume and write_volume dispatch through this table, and every help string and
// error message that lists formats is generated from it, so adding a format is one row
// here plus its reader/writer file (docs/DESIGN.md, "Adding a format").
#include <bccvol/io/raw.h>
#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <cstdint>
#include <string>
#include <vector>

namespace bcc {

struct VolumeFormat {
    const char* name;                     // in messages: "VDB", "NRRD", "raw"
    std::vector<std::string> extensions;  // read, lower case with the dot; matched case-insensitively
    std::string magic;                    // leading bytes that identify a file; empty: none
    // Reads `path`; `layout` is set only for a format that needs one (needs_layout).
    Volume (*read)(const std::string& path, const RawLayout* layout);
    // nullptr: read only. Returns how many samples were clamped to the type's range.
    std::uint64_t (*write)(const Volume& v, const std::string& path, const WriteOptions& o);
    std::string write_extension;          // what write produces (one of extensions); "" if no writer
    std::vector<LatticeKind> lattices;    // the lattices a file of this format can hold
    // Headerless data: chosen only by an explicit layout (--dims/--type), never by name or content.
    bool needs_layout = false;
    const char* layout_help = "";         // how a user asks for it, when needs_layout
    // Content test for a format whose signature is not its leading bytes (NIfTI-1's magic is
    // at byte 344, and a .nii.gz must be decompressed first); nullptr: `magic` alone decides.
    bool (*detect)(const std::string& path) = nullptr;
    bool writes_every_extension = false;  // writes each name it reads (NIfTI: .nii and .nii.gz)
    bool typed_output = false;  // writes WriteOptions::type other than float32
    bool compress_option = false;  // honours WriteOptions::compress (a .nii.gz is compressed by its name)

    bool holds(LatticeKind k) const;
};

const std::vector<VolumeFormat>& volume_formats();

// By content: the first format whose magic the file starts with or whose detect accepts it;
// nullptr if none. Throws bcc::Error when the file cannot be opened or is not a regular file
// (open_input_file, io/input_file.h), so a FIFO or /dev/zero is refused without blocking.
const VolumeFormat* format_by_content(const std::string& path);
// By name, case-insensitively: the format reading this extension (write: writing it).
const VolumeFormat* format_by_extension(const std::string& path, bool write);
// The one format read with an explicit layout.
const VolumeFormat& layout_format();

// Help and message text from the table:
// readable_formats(false) ".vdb, .nrrd, .nhdr"; (true) adds ", or raw with --dims/--type".
std::string readable_formats(bool with_layout);
// "(.vdb; .nrrd for cc)": every writable extension with the lattices it is limited to.
std::string writable_formats();
// The writable extensions of formats that hold `kind`: ".vdb or .nrrd" / ".vdb".
std::string writable_formats_for(LatticeKind kind);

// Before the work: `path` names a writable format that holds `kind`; else bcc::UsageError
// "output 'x.png': expected a .vdb or .nrrd file name (the formats that hold cc)" or
// "output 'x.nrrd': NRRD cannot hold bcc; expected a .vdb file name (the formats that hold bcc)".
void check_volume_name(const std::string& path, LatticeKind kind);
// And the options: a type or --compress the format cannot write is a bcc::UsageError.
void check_write_options(const std::string& path, const WriteOptions& o);

// The image formats (render and slice output, io/image_file.h), a table as the volumes' is:
// what a name means is decided here, case-insensitively (`-o X.PNG` is a PNG).
enum class ImageKind { Png, Exr };
struct ImageFormat {
    const char* name;                     // in messages: "PNG", "EXR"
    ImageKind kind;
    std::vector<std::string> extensions;  // lower case with the dot
};
const std::vector<ImageFormat>& image_formats();
// The format `path` names, or nullptr.
const ImageFormat* image_format_by_extension(const std::string& path);
// ".png or .exr": every image extension, for help and messages.
std::string image_extensions();
// Before the work: `path` names an image format, one of `allowed` when that is not empty;
// else bcc::UsageError "OPTION 'x.tif': expected a .png or .exr file name".
ImageKind check_image_name(const std::string& path, const char* option, const std::vector<ImageKind>& allowed = {});

}  // namespace bcc
