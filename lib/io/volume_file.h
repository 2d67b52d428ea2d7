#pragma once
// One entry point for reading volumes, whatever the format, and the finiteness check
// every command applies to what it reads.
#include <io/raw.h>
#include <lattice/volume.h>

#include <string>

namespace bcc {

// Dispatches by content (the VDB and NRRD magic numbers), then by extension (.vdb, .nrrd,
// .nhdr); with `raw` given the file is read as headerless data whatever its name.
// Throws bcc::Error: "cannot read 'x.nrrd': No such file or directory", or an unknown
// format listing the accepted ones.
Volume read_volume(const std::string& path, const RawLayout* raw = nullptr);

// Throws bcc::Error "WHAT: 3 non-finite samples (first NaN at coset 0 index (4,5,6));
// expected finite data (use --allow-nonfinite to accept)". Indices are coset indices
// (negative inside the padding).
void check_finite(const Volume& v, const std::string& what);

}  // namespace bcc
