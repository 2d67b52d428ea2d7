#pragma once
// NIfTI-1 and NIfTI-2 single-file volumes (.nii, .nii.gz), read through Debian's nifticlib
// (libnifti2): scalar 3-D data (or 4-D with one volume) of any real datatype, as a CC volume.
// docs/DESIGN.md §files says what is read, what is refused and why the samples do not go
// through nifticlib's own data reader.
#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <cstddef>
#include <string>

namespace bcc {

// Box = [0, n-1] * |pixdim| per axis, voxel 0 at the origin; an axis with a negative pixdim is
// flipped as the NRRD reader does it. Samples become float32 after scl_slope/scl_inter.
// meta: bccvol:source "nifti:PATH", bccvol:nifti_qform / bccvol:nifti_sform when the file has
// them. An oblique (not diagonal) qform or sform is carried in Volume::frame (docs/DESIGN.md
// §lattices), so nothing is printed; `warn` is no longer read. Throws bcc::Error "PATH: ..." (expected vs given) for everything
// else, before allocating anything the file's size cannot back.
Volume read_nifti(const std::string& path, bool warn = true);

// CC only: NIfTI-1 (.nii, or gzip for a name ending .gz) of the stored samples (padding
// included), sform and qform from the frame in RAS with the frame's codes (both scanner_anat
// when it has none), o.type with o.slope/o.inter as scl_slope/scl_inter. Atomic. Returns the
// samples clamped to the type's range.
std::uint64_t write_nifti(const Volume& v, const std::string& path, const WriteOptions& o);

// The fuzzing entry point: the same reader over bytes in memory. nifticlib opens files by
// name only (and decides on gzip by the name), so the bytes go to a temporary
// bccvol-nifti-XXXXXX.nii (.nii.gz when `gzip`) under $TMPDIR, removed again whatever happens.
// Warnings are not printed. Throws what read_nifti throws.
Volume read_nifti_bytes(const void* data, std::size_t size, bool gzip);

// The format table's content test: the file starts with a NIfTI-1 or NIfTI-2 header
// (any of its magics), plain or gzip-compressed.
bool looks_like_nifti(const std::string& path);

}  // namespace bcc
