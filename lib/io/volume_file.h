#pragma once
// One entry point for reading and one for writing volumes, whatever the format (the table
// in io/format.h), and the finiteness check every command applies to what it reads.
#include <bccvol/io/raw.h>
#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <cstdint>
#include <string>

namespace bcc {

// Dispatches by content (the formats' magic bytes), then by extension, case-insensitively;
// with `raw` given the file is read as headerless data whatever its name.
// Throws bcc::Error: "cannot read 'x.nrrd': No such file or directory", or an unknown
// format listing the accepted ones.
Volume read_volume(const std::string& path, const RawLayout* raw = nullptr);

// Writes by extension (case-insensitive) in the format that writes it, atomically.
// Throws bcc::UsageError (check_volume_name) when no format writes that name or the
// format cannot hold v's lattice.
// Returns how many samples were clamped to WriteOptions::type's range (0 for float32).
std::uint64_t write_volume(const Volume& v, const std::string& path, const WriteOptions& o = {});

// The hint of a command that accepts non-finite data when asked.
extern const char* const kAllowNonfiniteHint;  // "use --allow-nonfinite to accept"

// Throws bcc::Error "WHAT: 3 non-finite samples (first NaN at coset 0 index (4,5,6));
// expected finite data (HINT)". Indices are coset indices (negative inside the padding).
// The hint is the caller's: it must name what that command offers (an option, or why not).
void check_finite(const Volume& v, const std::string& what, const std::string& hint = kAllowNonfiniteHint);

}  // namespace bcc
