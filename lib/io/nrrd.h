#pragma once
// NRRD (teem's "nearly raw raster data") for CC scalar 3D volumes: attached .nrrd and
// detached .nhdr headers, raw/gzip/ascii encodings, axis-aligned geometry only.
#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <cstddef>
#include <string>

namespace bcc {

// Samples become floats; box = space origin + [0, size-1] * spacing per axis (an axis with
// a negative direction is flipped so that lo < hi). meta bccvol:source = "nrrd:PATH", plus
// any "bccvol:*" key/value pairs of the header (what write_nrrd stores). Throws bcc::Error
// naming the file, what was expected and what was found.
// Every length the header declares is checked against the bytes the file holds before anything
// is allocated; inputs and data files are regular files only (io/input_file.h), and a data file
// must lie in the header's folder unless LibraryOptions::allow_external_data (--allow-external-data).
Volume read_nrrd(const std::string& path);

// The fuzzing entry point: the same reader over an attached header in memory (`name` in
// messages). A `data file` field is refused once its own checks have passed.
Volume read_nrrd_bytes(const void* data, std::size_t size, const std::string& name = "<memory>");

// CC only: attached header, raw little-endian float, padding stored as ordinary samples
// (the origin moves out by pad steps), Volume::meta as "key:=value" lines. Atomic.
std::uint64_t write_nrrd(const Volume& v, const std::string& path, const WriteOptions& o = {});

}  // namespace bcc
